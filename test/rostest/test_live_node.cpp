// Under rostest, the live jobs in this one process (as in one nodelet manager: roscpp
// hands a message to a subscriber in the same process as the publisher's shared
// pointer, which is what nodelets rely on). Zero copy, the LCM bridge over memq:// and
// file://, the faults of a live graph (streams that stop, TF missing, LCM garbage) and the
// image overlay.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PointStamped.h>
#include <sensor_msgs/CameraInfo.h>
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <cmath>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <thread>
#include <mutex>
#include <unistd.h>

#include "sea_target_geolocation/bag/conversions.h"
#include "sea_target_geolocation/io/lcm_codec.h"
#include "sea_target_geolocation/io/lcm_log.h"
#include "sea_target_geolocation/ros/frame_chain_publisher.h"
#include "sea_target_geolocation/ros/image_overlay.h"
#include "sea_target_geolocation/ros/pixel_viewer.h"
#include "sea_target_geolocation/ros/standard_inputs.h"
#include "sea_target_geolocation/ros/lcm_bridge.h"
#include "sea_target_geolocation/ros/live_geolocator.h"
#include "sea_target_geolocation/app/pipeline.h"
#include "sea_target_geolocation/estimation/pose_timeline.h"
#include "sea_target_geolocation/app/simulator.h"
#include "sea_target_geolocation/io/config_yaml.h"
#include "sea_target_geolocation/io/geoid_files.h"

namespace sea_target_geolocation {
namespace {

namespace fs = std::filesystem;

/// A short simulated flight and its configuration written where the jobs read it.
struct Flight {
  Simulation sim;
  std::string config_path;
  explicit Flight(double duration_s = 6.0) {
    Scenario scenario = loadScenario(std::string(SEAGEO_CONFIG_DIR) + "/scenarios/seed_helicopter.yaml");
    scenario.duration_s = duration_s;
    sim = simulate(scenario);
    config_path = (fs::temp_directory_path() / ("seageo_live_" + std::to_string(::getpid()) + ".yaml")).string();
    std::ofstream(config_path) << configToYaml(sim.config);
  }
};

/// Private parameters of a job: the flight's configuration and @p extra.
void configure(const std::string& job, const Flight& flight, const std::map<std::string, double>& extra = {}) {
  ros::param::set(job + "/config_files", std::vector<std::string>{flight.config_path});
  for (const auto& [key, value] : extra) ros::param::set(job + "/" + key, value);
}

template <typename Predicate>
bool waitFor(Predicate done, double timeout_s) {
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout_s);
  while (ros::WallTime::now() < deadline) {
    if (done()) return true;
    ros::WallDuration(0.01).sleep();
  }
  return done();
}

/// Everything published on a namespace's outputs, kept alive (so that no address is
/// reused while the test compares them).
struct Outputs {
  std::mutex mutex;
  std::vector<DetectionArray::ConstPtr> detections;
  std::vector<TargetGeolocationArray::ConstPtr> results;
  std::map<std::string, diagnostic_msgs::DiagnosticStatus> diagnostics;  ///< latest per name
  std::vector<InsSolution::ConstPtr> ins;
  ros::Subscriber s1, s2, s3, s4;
  Outputs(ros::NodeHandle& nh) {
    s1 = nh.subscribe<DetectionArray>("detections", 10000, [this](const DetectionArray::ConstPtr& m) {
      std::lock_guard<std::mutex> lock(mutex);
      detections.push_back(m);
    });
    s2 = nh.subscribe<TargetGeolocationArray>("geolocations", 10000, [this](const TargetGeolocationArray::ConstPtr& m) {
      std::lock_guard<std::mutex> lock(mutex);
      results.push_back(m);
    });
    s3 = nh.subscribe<diagnostic_msgs::DiagnosticArray>("/diagnostics", 100,
                                                        [this](const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
                                                          std::lock_guard<std::mutex> lock(mutex);
                                                          for (const auto& s : m->status) diagnostics[s.name] = s;
                                                        });
    s4 = nh.subscribe<InsSolution>("ins", 10000, [this](const InsSolution::ConstPtr& m) {
      std::lock_guard<std::mutex> lock(mutex);
      ins.push_back(m);
    });
  }
  std::size_t located() {
    std::lock_guard<std::mutex> lock(mutex);
    std::size_t n = 0;
    for (const auto& r : results) n += r->targets.size();
    return n;
  }
  /// The newest diagnostics whose name contains @p part.
  std::optional<diagnostic_msgs::DiagnosticStatus> diagnostic(const std::string& part) {
    std::lock_guard<std::mutex> lock(mutex);
    for (const auto& [name, s] : diagnostics) {
      if (name.find(part) != std::string::npos) return s;
    }
    return std::nullopt;
  }
  void clearDiagnostics() {
    std::lock_guard<std::mutex> lock(mutex);
    diagnostics.clear();
  }
};

std::string value(const diagnostic_msgs::DiagnosticStatus& s, const std::string& key) {
  for (const auto& kv : s.values) {
    if (kv.key == key) return kv.value;
  }
  return "";
}

/// The flight's messages in time order, each handed to one of the three functions.
template <typename OnIns, typename OnPod, typename OnImage>
void replay(const Simulation& sim, OnIns on_ins, OnPod on_pod, OnImage on_image) {
  std::size_t i = 0, p = 0, d = 0;
  while (i < sim.ins.size() || p < sim.pod.size() || d < sim.detections.size()) {
    const double ti = i < sim.ins.size() ? sim.ins[i].stamp : INFINITY;
    const double tp = p < sim.pod.size() ? sim.pod[p].stamp : INFINITY;
    const double td = d < sim.detections.size() ? sim.detections[d].stamp : INFINITY;
    if (ti <= tp && ti <= td) {
      on_ins(sim.ins[i++]);
    } else if (tp <= td) {
      on_pod(sim.pod[p++]);
    } else {
      std::size_t last = d;
      while (last < sim.detections.size() && sim.detections[last].stamp == td) ++last;
      on_image(std::vector<Detection>(sim.detections.begin() + d, sim.detections.begin() + last));
      d = last;
    }
  }
}

DetectionArray::Ptr rosImage(const std::vector<Detection>& image) {
  return detectionArrayMessage(image.front().stamp, image.front().frame, image.data(), image.size());
}

std::vector<std::uint8_t> lcmImage(const std::vector<Detection>& image) {
  return encodeDetections(image.front().stamp, image.front().frame, image.data(), image.size());
}

TEST(ZeroCopy, OneObjectFromTheBridgeThroughTheGeolocatorToItsSubscriber) {
  const Flight flight(2.0);
  ros::NodeHandle nh("zero_copy");
  configure("/zero_copy/frame_chain", flight);
  configure("/zero_copy/geolocator", flight);
  ros::param::set("/zero_copy/bridge/lcm_url", std::string("memq://"));
  Outputs out(nh);
  FrameChainPublisher chain(nh, ros::NodeHandle("/zero_copy/frame_chain"), "frame_chain");
  LiveGeolocator geolocator(nh, ros::NodeHandle("/zero_copy/geolocator"), "geolocator");
  LcmBridge bridge(nh, ros::NodeHandle("/zero_copy/bridge"), "bridge");
  ASSERT_TRUE(waitFor([&] { return out.s1.getNumPublishers() > 0 && geolocator.statusCounts()[0] == 0; }, 5.0));

  std::size_t images = 0, detections = 0;
  replay(flight.sim,
         [&](const InsSample& s) { const auto b = encodeIns(s); bridge.receiver().publish("INS", b.data(), b.size()); },
         [&](const PodSample& s) { const auto b = encodePod(s); bridge.receiver().publish("POD", b.data(), b.size()); },
         [&](const std::vector<Detection>& image) {
           const auto b = lcmImage(image);
           bridge.receiver().publish("DETECTIONS", b.data(), b.size());
           ++images;
           detections += image.size();
           ros::WallDuration(0.002).sleep();
         });
  ASSERT_TRUE(waitFor([&] { return out.located() == detections; }, 20.0))
      << out.located() << " of " << detections << " located";
  std::lock_guard<std::mutex> lock(out.mutex);
  ASSERT_EQ(out.detections.size(), images);
  // The bridge's message is the one this subscriber got and the one the geolocator got.
  EXPECT_EQ(bridge.lastDetectionsAddress(), static_cast<const void*>(out.detections.back().get()));
  EXPECT_EQ(geolocator.lastDetectionsAddress(), static_cast<const void*>(out.detections.back().get()));
  // The geolocator's result is the object its subscriber got.
  EXPECT_EQ(geolocator.lastResultAddress(), static_cast<const void*>(out.results.back().get()));
  EXPECT_EQ(geolocator.statusCounts()[0], detections);  // all OK
}

TEST(LcmBridge, GarbageAndOutOfRangeValuesAreRejectedCountedAndReported) {
  ros::NodeHandle nh("garbage");
  ros::param::set("/garbage/bridge/lcm_url", std::string("memq://"));
  Outputs out(nh);
  LcmBridge bridge(nh, ros::NodeHandle("/garbage/bridge"), "garbage_bridge");
  const std::vector<std::uint8_t> junk{1, 2, 3, 4, 5, 6, 7, 8, 9};
  for (const char* channel : {"INS", "POD", "DETECTIONS"}) {
    for (int k = 0; k < 50; ++k) bridge.receiver().publish(channel, junk.data(), junk.size());
  }
  InsSample bad_ins{1682906400.0, {200.0, 121.6, 100, 0, 0, 0}};  // latitude 200°
  PodSample bad_pod{1682906400.0, {NAN, 0.0, 50.0}};
  auto b = encodeIns(bad_ins);
  bridge.receiver().publish("INS", b.data(), b.size());
  b = encodePod(bad_pod);
  bridge.receiver().publish("POD", b.data(), b.size());
  auto count = lcmImage({Detection{1682906400.0, 1, 7, {100, 100}}});
  count[24] = 0x7f;  // a count that does not fit the message
  bridge.receiver().publish("DETECTIONS", count.data(), count.size());
  // Still bridging afterwards.
  InsSample good{1682906400.5, {38.86, 121.64, 200, 10, 0, 0}};
  b = encodeIns(good);
  bridge.receiver().publish("INS", b.data(), b.size());

  ASSERT_TRUE(waitFor([&] { return bridge.receiver().counts().ins == 1; }, 5.0));
  const LcmCounts c = bridge.receiver().counts();
  EXPECT_EQ(c.rejected_ins, 51u);
  EXPECT_EQ(c.rejected_pod, 51u);
  EXPECT_EQ(c.rejected_images, 51u);
  ASSERT_TRUE(waitFor([&] { return !out.ins.empty(); }, 5.0));
  EXPECT_DOUBLE_EQ(out.ins.front()->lat_deg, 38.86);
  ASSERT_TRUE(waitFor([&] { return out.diagnostic("garbage_bridge") && out.diagnostic("garbage_bridge")->level > 0; }, 5.0));
  const auto d = *out.diagnostic("garbage_bridge");
  EXPECT_GE(d.level, diagnostic_msgs::DiagnosticStatus::WARN) << d.message;
  EXPECT_NE(d.message.find("rejected"), std::string::npos) << d.message;
  EXPECT_EQ(value(d, "INS rejected"), "51");
}

TEST(LcmBridge, ALogPlayedByLcmsFileProviderArrivesWhole) {
  const Flight flight(3.0);
  const std::string log = (fs::temp_directory_path() / ("seageo_live_" + std::to_string(::getpid()) + ".lcmlog")).string();
  writeLcmLog(log, flight.sim.ins, flight.sim.pod, flight.sim.detections);
  ros::NodeHandle nh("file_log");
  ros::param::set("/file_log/bridge/lcm_url", "file://" + log + "?speed=4");
  Outputs out(nh);
  LcmBridge bridge(nh, ros::NodeHandle("/file_log/bridge"), "bridge");
  std::size_t images = 0;
  forEachImage(flight.sim.detections, [&](std::size_t, std::size_t) { ++images; });
  ASSERT_TRUE(waitFor([&] { return bridge.receiver().counts().images == images; }, 20.0));
  ASSERT_TRUE(waitFor([&] { return out.detections.size() == images; }, 5.0));
  const LcmCounts c = bridge.receiver().counts();
  EXPECT_EQ(c.ins, flight.sim.ins.size());
  EXPECT_EQ(c.pod, flight.sim.pod.size());
  EXPECT_EQ(c.detections, flight.sim.detections.size());
  EXPECT_EQ(c.rejected_ins + c.rejected_pod + c.rejected_images, 0u);
  std::lock_guard<std::mutex> lock(out.mutex);
  EXPECT_EQ(out.ins.size(), flight.sim.ins.size());
  EXPECT_EQ(seconds(out.detections.front()->header.stamp), flight.sim.detections.front().stamp);
  fs::remove(log);
}

/// Feeds a flight over ROS at wall speed, withholding INS in [ins_gap) and pod in
/// [pod_gap) (flight seconds from the start); returns the detections published. The
/// detections are stamped detections_shift_s later than they were seen (a detector on
/// another clock).
struct Feeder {
  ros::Publisher ins, pod, detections;
  double detections_shift_s = 0.0;
  explicit Feeder(ros::NodeHandle& nh)
      : ins(nh.advertise<InsSolution>("ins", 1000)),
        pod(nh.advertise<PodState>("pod", 1000)),
        detections(nh.advertise<DetectionArray>("detections", 1000)) {}
  std::size_t run(const Simulation& sim, std::pair<double, double> ins_gap, std::pair<double, double> pod_gap) {
    const double t0 = sim.ins.front().stamp;
    const ros::WallTime start = ros::WallTime::now();
    std::size_t n = 0;
    auto pace = [&](double t) {
      const ros::WallTime due = start + ros::WallDuration(t - t0);
      const ros::WallDuration left = due - ros::WallTime::now();  // one reading: never negative
      if (left > ros::WallDuration(0)) left.sleep();
    };
    auto in = [](double t, std::pair<double, double> gap) { return t >= gap.first && t < gap.second; };
    replay(sim,
           [&](const InsSample& s) {
             pace(s.stamp);
             if (!in(s.stamp - t0, ins_gap)) ins.publish(boost::make_shared<InsSolution>(insMessage(s)));
           },
           [&](const PodSample& s) {
             pace(s.stamp);
             if (!in(s.stamp - t0, pod_gap)) pod.publish(boost::make_shared<PodState>(podMessage(s)));
           },
           [&](std::vector<Detection> image) {
             pace(image.front().stamp);
             for (Detection& d : image) d.stamp += detections_shift_s;
             detections.publish(rosImage(image));
             n += image.size();
           });
    return n;
  }
};

/// Collects the WARN-or-worse messages of a Geolocator's and a FrameChain's diagnostics
/// while a flight runs.
class DiagnosticsWatcher {
 public:
  DiagnosticsWatcher(Outputs& out, std::string geolocator, std::string chain)
      : thread_([this, &out, geolocator, chain] {
          while (running_) {
            if (auto d = out.diagnostic(geolocator)) {
              if (d->level >= diagnostic_msgs::DiagnosticStatus::WARN && (messages.empty() || messages.back() != d->message)) {
                messages.push_back(d->message);
              }
            }
            if (auto d = out.diagnostic(chain)) {
              if (d->level >= diagnostic_msgs::DiagnosticStatus::WARN) chain_messages.push_back(d->message);
            }
            ros::WallDuration(0.05).sleep();
          }
        }) {}
  ~DiagnosticsWatcher() { stop(); }
  void stop() {
    running_ = false;
    if (thread_.joinable()) thread_.join();
  }
  std::vector<std::string> messages, chain_messages;

 private:
  std::atomic<bool> running_{true};
  std::thread thread_;
};

/// A Geolocator of its own in namespace @p ns, configured for @p flight and @p extra, with
/// what it publishes collected; its diagnostics are named NS_geolocator.
struct GeolocatorJob {
  ros::NodeHandle nh;
  Outputs out;
  LiveGeolocator geolocator;
  std::string name;
  GeolocatorJob(const std::string& ns, const Flight& flight, const std::map<std::string, double>& extra = {})
      : nh(ns), out((configure("/" + ns + "/geolocator", flight, extra), nh)),
        geolocator(nh, ros::NodeHandle("/" + ns + "/geolocator"), ns + "_geolocator"), name(ns + "_geolocator") {}
};

/// The results around an INS gap (2–3.5 s) and a pod gap (4.5–5.5 s), per image time.
struct GapCounts {
  std::size_t ok_before = 0, ok_after = 0, no_pose_ins = 0, no_pose_pod = 0, other = 0, gap_images = 0;
};

GapCounts countAroundGaps(const Outputs& out, double t0, double margin) {
  GapCounts n;
  for (const auto& r : out.results) {
    const double t = seconds(r->header.stamp) - t0;
    for (const auto& g : r->targets) {
      EXPECT_TRUE(std::isfinite(g.lat_deg) && std::isfinite(g.lon_deg) && std::isfinite(g.cep95_m));
      const bool in_ins_gap = t > 2.0 + margin && t < 3.5 - margin;
      const bool in_pod_gap = t > 4.5 + margin && t < 5.5 - margin;
      if (in_ins_gap) {
        n.no_pose_ins += g.status == TargetGeolocation::NO_POSE;
      } else if (in_pod_gap) {
        n.no_pose_pod += g.status == TargetGeolocation::NO_POSE;
      } else if (t < 2.0 - 0.01 && g.status == TargetGeolocation::OK) {
        ++n.ok_before;
      } else if (t > 5.5 + margin && g.status == TargetGeolocation::OK) {
        ++n.ok_after;
      } else if (!(t >= 1.99 && t <= 5.5 + margin)) {
        ++n.other;
      }
    }
  }
  for (const auto& r : out.results) {
    const double t = seconds(r->header.stamp) - t0;
    if ((t > 2.0 + margin && t < 3.5 - margin) || (t > 4.5 + margin && t < 5.5 - margin)) n.gap_images += r->targets.size();
  }
  return n;
}

TEST(Faults, InsThenPodStopAndResume) {
  const Flight flight(7.0);
  ros::NodeHandle nh("faults");
  configure("/faults/frame_chain", flight, {{"stale_s", 0.4}});
  configure("/faults/geolocator", flight, {{"wait_s", 0.15}, {"stale_s", 0.4}});
  Outputs out(nh);
  FrameChainPublisher chain(nh, ros::NodeHandle("/faults/frame_chain"), "faults_frame_chain");
  LiveGeolocator geolocator(nh, ros::NodeHandle("/faults/geolocator"), "faults_geolocator");
  Feeder feed(nh);
  // (Subscribers in one process share one subscription: one link per topic.)
  ASSERT_TRUE(waitFor([&] { return feed.detections.getNumSubscribers() >= 1 && feed.ins.getNumSubscribers() >= 1; }, 5.0));

  // Watch the diagnostics while the flight runs: an error naming the stale stream.
  DiagnosticsWatcher watcher(out, "faults_geolocator", "faults_frame_chain");
  const std::size_t published = feed.run(flight.sim, {2.0, 3.5}, {4.5, 5.5});
  ASSERT_TRUE(waitFor([&] { return out.located() == published; }, 10.0)) << out.located() << " of " << published;
  watcher.stop();
  const std::vector<std::string>& messages = watcher.messages;
  const std::vector<std::string>& chain_messages = watcher.chain_messages;

  // Per image: OK before, NO_POSE in each gap (beyond max_gap_s of its edges), OK after.
  const double t0 = flight.sim.ins.front().stamp;
  const double margin = flight.sim.config.time_matching.max_gap_s + 0.05;
  std::lock_guard<std::mutex> lock(out.mutex);
  const GapCounts n = countAroundGaps(out, t0, margin);
  const std::size_t ok_before = n.ok_before, ok_after = n.ok_after, no_pose_ins = n.no_pose_ins,
                    no_pose_pod = n.no_pose_pod, other = n.other;
  EXPECT_GT(ok_before, 100u);
  EXPECT_GT(no_pose_ins, 100u);
  EXPECT_GT(no_pose_pod, 40u);
  EXPECT_GT(ok_after, 100u) << "results resume after the streams do";
  EXPECT_EQ(other, 0u);
  // No detection inside a gap was located: every one in it is NO_POSE.
  const std::size_t gap_images = n.gap_images;
  EXPECT_EQ(no_pose_ins + no_pose_pod, gap_images);
  bool said_stale = false;
  for (const auto& m : messages) said_stale |= m.find("stale") != std::string::npos;
  EXPECT_TRUE(said_stale) << "diagnostics never reported a stale stream";
  bool chain_said = false, said_no_pose = false;
  for (const auto& m : chain_messages) chain_said |= m.find("ins stale") != std::string::npos;
  for (const auto& m : messages) said_no_pose |= m.find("NO_POSE") != std::string::npos;
  EXPECT_TRUE(chain_said) << "the FrameChain's diagnostics never said the INS stopped";
  EXPECT_TRUE(said_no_pose) << "the geolocator's diagnostics never reported detections without a pose";
  for (const auto& m : messages) {
    EXPECT_EQ(m.find("falls within"), std::string::npos) << "an outage taken for another clock: " << m;
  }
}

TEST(Faults, ADetectorOnLocalTimeIsNamedNotTakenForTimeGoingBack) {
  // Detections stamped on local time, 8 h behind the INS's UTC: every image older than
  // the INS history. None may be located, the histories must not be reset by each image
  // (the stream goes on in its own time, it never goes back), and the diagnostics say
  // what the stamps look like.
  const Flight flight(4.0);
  GeolocatorJob job("local_time", flight, {{"wait_s", 0.15}});
  Outputs& out = job.out;
  Feeder feed(job.nh);
  feed.detections_shift_s = -8 * 3600.0;
  ASSERT_TRUE(waitFor([&] { return feed.detections.getNumSubscribers() >= 1 && feed.ins.getNumSubscribers() >= 1; }, 5.0));
  DiagnosticsWatcher watcher(out, "local_time_geolocator", "no_frame_chain");
  const std::size_t published = feed.run(flight.sim, {-1.0, -1.0}, {-1.0, -1.0});
  ASSERT_TRUE(waitFor([&] { return out.located() == published; }, 10.0)) << out.located() << " of " << published;
  ASSERT_TRUE(waitFor([&] { return out.diagnostic("local_time_geolocator").has_value(); }, 3.0));
  watcher.stop();
  {
    std::lock_guard<std::mutex> lock(out.mutex);
    std::size_t no_pose = 0;
    for (const auto& r : out.results) {
      for (const auto& g : r->targets) no_pose += g.status == TargetGeolocation::NO_POSE;
    }
    EXPECT_EQ(no_pose, published) << "a detection 8 h from any pose was located";
  }
  const auto d = out.diagnostic("local_time_geolocator");
  EXPECT_EQ(value(*d, "ROS time jumps back (histories reset)"), "0") << "each image taken for time going back";
  bool named = false;
  for (const auto& m : watcher.messages) named |= m.find("8 h behind: one stream on local time?") != std::string::npos;
  EXPECT_TRUE(named) << "the diagnostics never named the detections' clock";
}

/// The diagnostics a Geolocator publishes once it has counted every INS message of a
/// tight orbit (100 m at 25 m/s: 172° and 15 stretches of 20 m in 12 s) with its
/// headings written by @p written: the first to have judged the whole flight.
diagnostic_msgs::DiagnosticStatus diagnosticsAfterOrbit(const std::string& ns, double (*written)(double)) {
  Scenario scenario = loadScenario(std::string(SEAGEO_CONFIG_DIR) + "/scenarios/seed_helicopter.yaml");
  scenario.duration_s = 12.0;
  scenario.radius_m = 100.0;
  const Simulation sim = simulate(scenario);
  const Flight flight(1.0);
  GeolocatorJob job(ns, flight);
  Feeder feed(job.nh);
  EXPECT_TRUE(waitFor([&] { return feed.ins.getNumSubscribers() >= 1; }, 5.0));
  for (InsSample s : sim.ins) {
    s.pose.heading_deg = written(s.pose.heading_deg);
    feed.ins.publish(boost::make_shared<InsSolution>(insMessage(s)));
    ros::WallDuration(0.001).sleep();  // (within the subscriber's queue)
  }
  const std::string fed = std::to_string(sim.ins.size());
  std::optional<diagnostic_msgs::DiagnosticStatus> d;
  EXPECT_TRUE(waitFor([&] { return (d = job.out.diagnostic(job.name)) && value(*d, "ins count") == fed; }, 6.0));
  return d.value_or(diagnostic_msgs::DiagnosticStatus());
}

TEST(Faults, AnInsHeadingWrittenAsAnEnuYawIsNamed) {
  // An INS driver that fills heading_deg with an ENU yaw (counter-clockwise from east,
  // as ROS REP 103 has it): every detection would be located, wrong by up to twice its
  // ground range. Once the platform has turned enough, the diagnostics name the
  // convention (an ERROR), by the rule of `seageo process`; the true heading of the same
  // flight is not named.
  const auto key = "inputs in a wrong unit or convention";
  const auto yaw = diagnosticsAfterOrbit("enu_yaw", [](double h) { return std::fmod(450.0 - h, 360.0); });
  EXPECT_NE(value(yaw, key).find("turns against the course over ground"), std::string::npos) << value(yaw, key);
  EXPECT_NE(value(yaw, key).find("an ENU yaw"), std::string::npos) << value(yaw, key);
  EXPECT_EQ(yaw.level, diagnostic_msgs::DiagnosticStatus::ERROR);
  EXPECT_NE(yaw.message.find("turns against the course"), std::string::npos) << "named in a value, not raised: " << yaw.message;
  const auto heading = diagnosticsAfterOrbit("true_heading", [](double h) { return h; });
  EXPECT_EQ(value(heading, key), "none seen");
  EXPECT_EQ(heading.message.find("turns against"), std::string::npos) << heading.message;
}

TEST(Faults, PixelsNormalisedToTheImageAreNamed) {
  // A detector writing coordinates in [0, 1]: the diagnostics say so, by process's rule.
  const Flight flight(1.0);
  GeolocatorJob job("normalised", flight, {{"wait_s", 0.05}});
  Outputs& out = job.out;
  ros::Publisher detections = job.nh.advertise<DetectionArray>("detections", 100);
  ASSERT_TRUE(waitFor([&] { return detections.getNumSubscribers() >= 1; }, 5.0));
  for (std::int64_t frame = 1; frame <= 20; ++frame) {
    const Detection d{1682906400.0, frame, 7, {0.3 + 0.01 * static_cast<double>(frame), 0.6}};
    detections.publish(detectionArrayMessage(1682906400.0 + 0.04 * static_cast<double>(frame), frame, &d, 1));
  }
  std::string said;
  EXPECT_TRUE(waitFor([&] {
    const auto d = out.diagnostic("normalised_geolocator");
    return d && (said = value(*d, "inputs in a wrong unit or convention")).find("normalised") != std::string::npos;
  }, 5.0)) << said;
  EXPECT_EQ(said.rfind("/normalised/detections: every pixel", 0), 0u) << "named by its topic: " << said;
}

/// The part of a flight in [from_s, to_s) of its first INS stamp.
Simulation slice(const Simulation& sim, double from_s, double to_s) {
  const double t0 = sim.ins.front().stamp;
  Simulation part;
  part.config = sim.config;
  auto in = [&](double t) { return t - t0 >= from_s && t - t0 < to_s; };
  for (const auto& s : sim.ins) if (in(s.stamp)) part.ins.push_back(s);
  for (const auto& s : sim.pod) if (in(s.stamp)) part.pod.push_back(s);
  for (const auto& d : sim.detections) if (in(d.stamp)) part.detections.push_back(d);
  return part;
}

TEST(Faults, ThePoseIsTheStreamsWhateverTfDoes) {
  // TF's interpolation knows no max_gap_s: a FrameChain that stops (or restarts) would
  // let it reach across the gap. The Geolocator takes the pose from the streams, as
  // `seageo process` does: with the FrameChain stopped half-way, every detection is
  // located exactly as the offline pipeline locates it.
  const Flight flight(4.0);
  ros::NodeHandle nh("stale_tf");
  configure("/stale_tf/frame_chain", flight);
  configure("/stale_tf/geolocator", flight, {{"wait_s", 0.15}});
  Outputs out(nh);
  auto chain = std::make_unique<FrameChainPublisher>(nh, ros::NodeHandle("/stale_tf/frame_chain"), "stale_frame_chain");
  LiveGeolocator geolocator(nh, ros::NodeHandle("/stale_tf/geolocator"), "stale_tf_geolocator");
  Feeder feed(nh);
  ASSERT_TRUE(waitFor([&] { return feed.detections.getNumSubscribers() >= 1 && feed.ins.getNumSubscribers() >= 1; }, 5.0));
  std::size_t published = feed.run(slice(flight.sim, 0.0, 2.0), {-1, -1}, {-1, -1});
  ASSERT_TRUE(waitFor([&] { return out.located() == published; }, 10.0));
  chain.reset();  // the FrameChain stops: TF goes stale while the streams go on
  published += feed.run(slice(flight.sim, 2.0, 4.0), {-1, -1}, {-1, -1});
  ASSERT_TRUE(waitFor([&] { return out.located() == published; }, 10.0)) << out.located() << " of " << published;
  RecordedStreams streams;
  streams.ins = flight.sim.ins;
  streams.pod = flight.sim.pod;
  for (const Detection& d : flight.sim.detections) streams.detections.push_back({d, 0, nullptr});
  std::map<std::pair<double, std::int64_t>, Geolocation> offline;
  Pipeline(flight.sim.config, Model::Iesi).run(streams, nullptr, [&](const DetectionOutcome& o) {
    offline[{o.record->detection.stamp, o.record->detection.target_id}] = o.result;
  });
  std::lock_guard<std::mutex> lock(out.mutex);
  std::size_t compared = 0;
  for (const auto& r : out.results) {
    for (const auto& g : r->targets) {
      const auto expected = offline.find({seconds(r->header.stamp), g.target_id});
      ASSERT_NE(expected, offline.end());
      ASSERT_EQ(g.status, static_cast<std::uint8_t>(expected->second.status)) << g.detail;
      if (!expected->second.ok()) continue;
      // 1e-9 degrees is 0.1 mm: the stamps' microsecond rounding through ROS time.
      EXPECT_NEAR(g.lat_deg, expected->second.lat_deg, 1e-9);
      EXPECT_NEAR(g.lon_deg, expected->second.lon_deg, 1e-9);
      ++compared;
    }
  }
  EXPECT_GT(compared, published * 9 / 10);
}

InsSolution insAt(double stamp, double lat, double lon) {
  InsSolution m;
  m.header.stamp = rosTime(stamp);
  m.lat_deg = lat;
  m.lon_deg = lon;
  m.height_m = 300.0;
  m.heading_deg = 30.0;
  return m;
}

TEST(Restarts, FrameChainRestartedInItsGraphKeepsTheFirstFixDatum) {
  const Flight flight(1.0);
  ros::NodeHandle nh("datum_keep");
  const std::string job = "/datum_keep/frame_chain";
  configure(job, flight);
  ros::param::set(job + "/graph_id", std::string("launch-1"));
  ros::Publisher ins = nh.advertise<InsSolution>("ins", 10);
  auto chain = std::make_unique<FrameChainPublisher>(nh, ros::NodeHandle(job), "keep_frame_chain");
  ASSERT_TRUE(waitFor([&] { return ins.getNumSubscribers() >= 1; }, 5.0));
  ins.publish(insAt(1682906400.0, 38.86, 121.64));
  ASSERT_TRUE(waitFor([&] { return chain->datum().has_value(); }, 5.0));
  EXPECT_DOUBLE_EQ(chain->datum()->lat_deg, 38.86);
  std::vector<double> kept;
  ASSERT_TRUE(ros::param::get(job + "/first_fix_datum", kept));
  EXPECT_EQ(kept, (std::vector<double>{38.86, 121.64, 0.0}));

  // Restarted in the same launch, with the platform 1.7 km on: map stays where it was.
  chain = std::make_unique<FrameChainPublisher>(nh, ros::NodeHandle(job), "keep_frame_chain");
  ASSERT_TRUE(chain->datum().has_value()) << "the datum is known before any message";
  ASSERT_TRUE(waitFor([&] { return ins.getNumSubscribers() >= 1; }, 5.0));
  ins.publish(insAt(1682906401.0, 38.8753, 121.64));
  ros::WallDuration(0.2).sleep();
  EXPECT_DOUBLE_EQ(chain->datum()->lat_deg, 38.86);
  EXPECT_DOUBLE_EQ(chain->datum()->lon_deg, 121.64);

  // A new launch (another graph id): a new first fix.
  ros::param::set(job + "/graph_id", std::string("launch-2"));
  chain = std::make_unique<FrameChainPublisher>(nh, ros::NodeHandle(job), "keep_frame_chain");
  EXPECT_FALSE(chain->datum().has_value());
  ASSERT_TRUE(waitFor([&] { return ins.getNumSubscribers() >= 1; }, 5.0));
  ins.publish(insAt(1682906402.0, 38.8753, 121.64));
  ASSERT_TRUE(waitFor([&] { return chain->datum().has_value(); }, 5.0));
  EXPECT_DOUBLE_EQ(chain->datum()->lat_deg, 38.8753);
}

TEST(Restarts, GeolocatorCountsTheImagesPublishedWhileItWasDown) {
  const Flight flight(1.0);
  ros::NodeHandle nh("frames_keep");
  const std::string job = "/frames_keep/geolocator";
  configure(job, flight, {{"wait_s", 0.05}});
  ros::param::set(job + "/graph_id", std::string("launch-1"));
  ros::Publisher detections = nh.advertise<DetectionArray>("detections", 100);
  const Detection one{1682906400.0, 0, 7, {320, 256}};
  auto image = [&](std::int64_t frame) {
    detections.publish(detectionArrayMessage(1682906400.0 + 0.04 * static_cast<double>(frame), frame, &one, 1));
  };
  auto geolocator = std::make_unique<LiveGeolocator>(nh, ros::NodeHandle(job), "frames_geolocator");
  ASSERT_TRUE(waitFor([&] { return detections.getNumSubscribers() >= 1; }, 5.0));
  for (std::int64_t f : {1, 2, 3, 5, 6}) image(f);  // frame 4 lost
  ASSERT_TRUE(waitFor([&] { return geolocator->frames().images() == 5; }, 5.0));
  EXPECT_EQ(geolocator->frames().skipped(), 1u);

  geolocator.reset();  // the Geolocator restarts ...
  ASSERT_TRUE(waitFor([&] { return detections.getNumSubscribers() == 0; }, 5.0));
  for (std::int64_t f : {7, 8, 9}) image(f);  // ... while the detector goes on
  geolocator = std::make_unique<LiveGeolocator>(nh, ros::NodeHandle(job), "frames_geolocator");
  ASSERT_TRUE(waitFor([&] { return detections.getNumSubscribers() >= 1; }, 5.0));
  image(10);
  image(2);  // and then the detector restarts its numbering
  ASSERT_TRUE(waitFor([&] { return geolocator->frames().images() == 2; }, 5.0));
  EXPECT_EQ(geolocator->skippedWhileRestarting(), 3u) << "frames 7, 8, 9";
  EXPECT_EQ(geolocator->frames().restarts(), 1u);

  // A new launch: nothing carried over.
  geolocator.reset();
  ros::param::set(job + "/graph_id", std::string("launch-2"));
  geolocator = std::make_unique<LiveGeolocator>(nh, ros::NodeHandle(job), "frames_geolocator");
  ASSERT_TRUE(waitFor([&] { return detections.getNumSubscribers() >= 1; }, 5.0));
  image(40);
  ASSERT_TRUE(waitFor([&] { return geolocator->frames().images() == 1; }, 5.0));
  EXPECT_EQ(geolocator->frames().skipped(), 0u);
}

/// locate_pixel answers as the detections were answered (@p expected, at @p stamps),
/// NO_POSE for a stamp the streams have not passed; point_pod's angles, put into the
/// core's locate() at the image centre with the INS sample's pose, give the position back.
void expectServicesAgree(const Flight& flight, const std::string& ns, const std::vector<ros::Time>& stamps,
                         const std::vector<TargetGeolocation>& expected) {
  for (std::size_t i = 0; i < 3; ++i) {
    LocatePixel srv;
    srv.request.stamp = stamps[i];
    srv.request.u_px = expected[i].u_px;
    srv.request.v_px = expected[i].v_px;
    ASSERT_TRUE(ros::service::call(ns + "/locate_pixel", srv));
    EXPECT_EQ(srv.response.result.status, TargetGeolocation::OK) << srv.response.result.detail;
    EXPECT_NEAR(srv.response.result.lat_deg, expected[i].lat_deg, 1e-9);
    EXPECT_NEAR(srv.response.result.lon_deg, expected[i].lon_deg, 1e-9);
  }
  LocatePixel future;
  future.request.stamp = stamps.back() + ros::Duration(60.0);
  ASSERT_TRUE(ros::service::call(ns + "/locate_pixel", future));
  EXPECT_EQ(future.response.result.status, TargetGeolocation::NO_POSE) << "the streams have not passed it: said, not guessed";

  // Pointing: the pan/tilt for a located target's position at an INS sample's stamp,
  // put into the core's locate() at the image centre with that sample's pose, give it back.
  const InsSample& ins = flight.sim.ins[flight.sim.ins.size() / 2];
  PointPod point;
  point.request.stamp = rosTime(ins.stamp);
  point.request.lat_deg = expected[1].lat_deg;
  point.request.lon_deg = expected[1].lon_deg;
  point.request.height_m = std::nan("");
  ASSERT_TRUE(ros::service::call(ns + "/point_pod", point));
  ASSERT_EQ(point.response.status, TargetGeolocation::OK) << point.response.detail;
  const Geolocator core(flight.sim.config, loadGeoidGrids(flight.sim.config));
  const Observation centre{ins.pose,
                           {point.response.pan_deg, point.response.tilt_deg, point.response.focal_mm},
                           {flight.sim.config.camera.principalU(), flight.sim.config.camera.principalV()},
                           std::nullopt, std::nullopt};
  const Geolocation back = core.locate(centre);
  ASSERT_TRUE(back.ok()) << back.detail;
  EXPECT_NEAR(back.lat_deg, expected[1].lat_deg, 1e-8);  // 1e-8° ≈ 1 mm
  EXPECT_NEAR(back.lon_deg, expected[1].lon_deg, 1e-8);
  EXPECT_GT(point.response.slant_range_m, 100.0);
}

TEST(ClickedPixel, APixelAtAnImageStampIsLocatedExactlyAsTheDetectorsDetectionThere) {
  const Flight flight(3.0);
  ros::NodeHandle nh("click");
  configure("/click/geolocator", flight, {{"wait_s", 0.2}, {"pixel_id", 77}});
  Outputs out(nh);
  LiveGeolocator geolocator(nh, ros::NodeHandle("/click/geolocator"), "click_geolocator");
  std::mutex mutex;
  std::vector<TargetGeolocationArray::ConstPtr> clicked;
  ros::Subscriber sub = nh.subscribe<TargetGeolocationArray>("pixel_geolocations", 100,
                                                             [&](const TargetGeolocationArray::ConstPtr& m) {
                                                               std::lock_guard<std::mutex> lock(mutex);
                                                               clicked.push_back(m);
                                                             });
  ros::Publisher pixels = nh.advertise<geometry_msgs::PointStamped>("clicked_pixel", 10);
  Feeder feed(nh);
  ASSERT_TRUE(waitFor([&] { return feed.detections.getNumSubscribers() >= 1 && pixels.getNumSubscribers() >= 1 &&
                                   sub.getNumPublishers() >= 1; }, 5.0));
  const std::size_t published = feed.run(flight.sim, {100, 100}, {100, 100});
  ASSERT_TRUE(waitFor([&] { return out.located() == published; }, 10.0));
  // Click where the detector saw targets, at the stamps of three images.
  std::vector<TargetGeolocation> expected;
  {
    std::lock_guard<std::mutex> lock(out.mutex);
    for (std::size_t i : {std::size_t(5), out.results.size() / 2, out.results.size() - 10}) {
      const TargetGeolocation& g = out.results[i]->targets.front();
      ASSERT_EQ(g.status, TargetGeolocation::OK);
      geometry_msgs::PointStamped click;
      click.header.stamp = out.results[i]->header.stamp;
      click.point.x = g.u_px;
      click.point.y = g.v_px;
      pixels.publish(click);
      expected.push_back(g);
    }
  }
  ASSERT_TRUE(waitFor([&] { std::lock_guard<std::mutex> lock(mutex); return clicked.size() == 3; }, 5.0));
  std::lock_guard<std::mutex> lock(mutex);
  for (std::size_t i = 0; i < 3; ++i) {
    ASSERT_EQ(clicked[i]->targets.size(), 1u);
    const TargetGeolocation& c = clicked[i]->targets[0];
    EXPECT_EQ(c.target_id, 77);
    EXPECT_EQ(c.status, TargetGeolocation::OK) << c.detail;
    // The same pose rule and the same geometry: equal to the last bit but for TF's
    // interpolation order (1e-9° ≈ 0.1 mm).
    EXPECT_NEAR(c.lat_deg, expected[i].lat_deg, 1e-9);
    EXPECT_NEAR(c.lon_deg, expected[i].lon_deg, 1e-9);
    EXPECT_NEAR(c.cep95_m, expected[i].cep95_m, 1e-6);
  }
  EXPECT_EQ(out.located(), published) << "clicks are not mixed into the detector's results";

  std::vector<ros::Time> stamps;
  for (const auto& c : clicked) stamps.push_back(c->header.stamp);
  expectServicesAgree(flight, "/click", stamps, expected);
}

/// Every third image of @p out through the core with the camera of @p k and its focal
/// length (no TF here: the chain of the matched messages, which is the core's own);
/// returns how many located targets were compared.
std::size_t compareWithCameraInfo(const Flight& flight, Outputs& out, const sensor_msgs::CameraInfo& k) {
  const double pitch = flight.sim.config.camera.pixel_pitch_mm[0];
  // The same images through the core with that camera and 70 mm (no TF here: the chain
  // of the matched messages, which is the core's own).
  Config config = flight.sim.config;
  double focal = 0.0;
  config.camera = cameraFromIntrinsics({static_cast<int>(k.width), static_cast<int>(k.height), k.K[0], k.K[4], k.K[2],
                                        k.K[5], {k.D[0], k.D[1], k.D[2], k.D[3], k.D[4]}},
                                       pitch, focal);
  EXPECT_NEAR(focal, 70.0, 1e-9);
  const Geolocator core(config, loadGeoidGrids(config));
  PoseTimeline timeline(config, PoseTimeline::LineOfSight::None);
  for (const InsSample& s : flight.sim.ins) timeline.addIns(s);
  for (const PodSample& s : flight.sim.pod) timeline.addPod(s);
  std::size_t compared = 0;
  std::unique_lock<std::mutex> lock(out.mutex);
  for (std::size_t i = 0; i < out.results.size(); i += 3) {
    ImagePose image = timeline.at(seconds(out.results[i]->header.stamp), true);
    EXPECT_TRUE(image.ok());
    if (!image.ok()) continue;
    image.pod.focal_mm = focal;
    const PoseGeometry pose = poseGeometry(core, image);
    for (const TargetGeolocation& g : out.results[i]->targets) {
      const Geolocation expected = core.locate(pose, {g.u_px, g.v_px});
      EXPECT_EQ(g.status, static_cast<int>(expected.status));
      if (!expected.ok()) continue;
      EXPECT_NEAR(g.lat_deg, expected.lat_deg, 1e-9);
      EXPECT_NEAR(g.lon_deg, expected.lon_deg, 1e-9);
      ++compared;
    }
  }
  return compared;
}

TEST(CameraInfo, ItsKAndDReplaceTheConfiguredCameraAndThePodsFocalLength) {
  const Flight flight(2.0);
  ros::NodeHandle nh("camera_info");
  configure("/camera_info/geolocator", flight, {{"wait_s", 0.2}});
  ros::param::set("/camera_info/geolocator/camera_info", true);
  Outputs out(nh);
  LiveGeolocator geolocator(nh, ros::NodeHandle("/camera_info/geolocator"), "camera_info_geolocator");
  ros::Publisher info = nh.advertise<sensor_msgs::CameraInfo>("camera_info", 1, true);
  Feeder feed(nh);
  ASSERT_TRUE(waitFor([&] { return feed.detections.getNumSubscribers() >= 1 && info.getNumSubscribers() >= 1; }, 5.0));
  // A calibration that disagrees with the configuration: 70 mm (the pod says 35),
  // non-square pixels, an off-centre principal point, distortion.
  const CameraConfig& configured = flight.sim.config.camera;
  const double pitch = configured.pixel_pitch_mm[0];
  sensor_msgs::CameraInfo k;
  k.width = configured.width_px;
  k.height = configured.height_px;
  k.distortion_model = "plumb_bob";
  k.D = {-0.05, 0.01, 0.0005, -0.0003, 0.0};
  k.K = {70.0 / pitch, 0, 300.0, 0, 70.0 / pitch * 1.01, 270.0, 0, 0, 1};
  info.publish(k);
  sensor_msgs::CameraInfo junk = k;  // a driver's "not calibrated": refused, counted
  junk.K = {0, 0, 0, 0, 0, 0, 0, 0, 0};
  ros::WallDuration(0.2).sleep();
  const std::size_t published = feed.run(flight.sim, {100, 100}, {100, 100});
  ASSERT_TRUE(waitFor([&] { return out.located() == published; }, 10.0));
  info.publish(junk);

  const std::size_t compared = compareWithCameraInfo(flight, out, k);
  EXPECT_GT(compared, 50u);
  // The uncalibrated CameraInfo (K all zero) was refused and said.
  ASSERT_TRUE(waitFor([&] {
    const auto d = out.diagnostic("camera_info_geolocator");
    return d && value(*d, "camera_info refused") == "1";
  }, 5.0));
}

TEST(PixelViewer, AClickOnTheShownImageIsPublishedWithItsStampAndTheAnswerDrawnThere) {
  ros::NodeHandle nh("viewer");
  PixelViewer viewer(nh, ros::NodeHandle("~"));
  std::mutex mutex;
  std::vector<geometry_msgs::PointStamped> clicks;
  ros::Subscriber sub = nh.subscribe<geometry_msgs::PointStamped>("clicked_pixel", 10,
                                                                  [&](const geometry_msgs::PointStamped::ConstPtr& m) {
                                                                    std::lock_guard<std::mutex> lock(mutex);
                                                                    clicks.push_back(*m);
                                                                  });
  ros::Publisher images = nh.advertise<sensor_msgs::Image>("image", 2);
  ros::Publisher answers = nh.advertise<TargetGeolocationArray>("pixel_geolocations", 2);
  ASSERT_TRUE(waitFor([&] { return images.getNumSubscribers() > 0 && answers.getNumSubscribers() > 0 &&
                                   sub.getNumPublishers() > 0; }, 5.0));
  EXPECT_FALSE(viewer.click(5, 5)) << "no image shown yet";
  sensor_msgs::Image image;
  image.header.stamp = ros::Time(1682906400, 250000000);
  image.encoding = "mono8";
  image.width = 320;
  image.height = 240;
  image.step = 320;
  image.data.assign(320 * 240, 30);
  images.publish(image);
  ASSERT_TRUE(waitFor([&] { return !viewer.frame().empty(); }, 5.0));
  ASSERT_TRUE(viewer.click(100, 150));
  ASSERT_TRUE(waitFor([&] { std::lock_guard<std::mutex> lock(mutex); return clicks.size() == 1; }, 5.0));
  {
    std::lock_guard<std::mutex> lock(mutex);
    EXPECT_EQ(clicks[0].header.stamp, image.header.stamp) << "the stamp of the image shown";
    EXPECT_EQ(clicks[0].point.x, 100.0);
    EXPECT_EQ(clicks[0].point.y, 150.0);
  }
  TargetGeolocationArray answer;
  answer.header.stamp = image.header.stamp;
  TargetGeolocation g;
  g.status = TargetGeolocation::OK;
  g.u_px = 100;
  g.v_px = 150;
  g.lat_deg = 38.9;
  g.lon_deg = 121.6;
  answer.targets = {g};
  answers.publish(answer);
  ASSERT_TRUE(waitFor([&] { return viewer.answers() == 1; }, 5.0));
  const cv::Mat frame = viewer.frame();
  const cv::Vec3b arm = frame.at<cv::Vec3b>(150, 100 + 6);  // on the cross's horizontal arm
  EXPECT_GT(arm[1], 200) << "a green cross where the located click was (anti-aliased)";
  EXPECT_LT(arm[2], 80);
}

/// An Imu message at @p t whose orientation has REP-103 yaw @p yaw_deg (about up,
/// counter-clockwise from east: 90° faces north, 80° is heading 10°).
sensor_msgs::Imu imuFacing(double t, double yaw_deg) {
  sensor_msgs::Imu m;
  m.header.stamp = ros::Time(t);
  const Eigen::Quaterniond q(Eigen::AngleAxisd(yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()));
  m.orientation.w = q.w();
  m.orientation.x = q.x();
  m.orientation.y = q.y();
  m.orientation.z = q.z();
  return m;
}

/// A NavSatFix with a fix at @p t.
sensor_msgs::NavSatFix fixAt(double t, double lat_deg, double lon_deg, double altitude_m) {
  sensor_msgs::NavSatFix f;
  f.header.stamp = ros::Time(t);
  f.status.status = sensor_msgs::NavSatStatus::STATUS_FIX;
  f.latitude = lat_deg;
  f.longitude = lon_deg;
  f.altitude = altitude_m;
  return f;
}

/// A three-axis turret's joint names and signs, and a fixed focal length, for @p job.
void setTurretJoints(const std::string& job) {
  ros::param::set(job + "/pan_joint", std::string("turret_yaw"));
  ros::param::set(job + "/tilt_joint", std::string("turret_pitch"));
  ros::param::set(job + "/pan_sign", -1.0);
  ros::param::set(job + "/roll_joint", std::string("turret_roll"));  // a three-axis gimbal
  ros::param::set(job + "/roll_sign", -1.0);
  ros::param::set(job + "/focal_mm", 50.0);
}

TEST(StandardInputs, NavSatFixImuAndJointStateBecomeInsSolutionAndPodState) {
  ros::NodeHandle nh("standard");
  const std::string job = "/standard/standard_inputs";
  setTurretJoints(job);
  StandardInputs inputs(nh, ros::NodeHandle(job), "standard_inputs");
  std::mutex mutex;
  std::vector<InsSolution::ConstPtr> ins;
  std::vector<PodState::ConstPtr> pod;
  ros::Subscriber ins_sub = nh.subscribe<InsSolution>("ins", 10, [&](const InsSolution::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex);
    ins.push_back(m);
  });
  ros::Subscriber pod_sub = nh.subscribe<PodState>("pod", 10, [&](const PodState::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex);
    pod.push_back(m);
  });
  ros::Publisher fix = nh.advertise<sensor_msgs::NavSatFix>("fix", 10);
  ros::Publisher imu = nh.advertise<sensor_msgs::Imu>("imu", 10);
  ros::Publisher joints = nh.advertise<sensor_msgs::JointState>("joint_states", 10);
  ASSERT_TRUE(waitFor([&] { return fix.getNumSubscribers() > 0 && imu.getNumSubscribers() > 0 &&
                                   joints.getNumSubscribers() > 0 && ins_sub.getNumPublishers() > 0 &&
                                   pod_sub.getNumPublishers() > 0; }, 5.0));
  auto imuAt = [&](double t, double yaw_deg) { imu.publish(imuFacing(t, yaw_deg)); };
  const sensor_msgs::NavSatFix f = fixAt(1000.010, 38.86, 121.64, 210.5);
  imuAt(1000.000, 90.0);
  fix.publish(f);  // waits for the Imu message after it
  sensor_msgs::NavSatFix lost = f;
  lost.header.stamp = ros::Time(1000.015);
  lost.status.status = sensor_msgs::NavSatStatus::STATUS_NO_FIX;
  fix.publish(lost);
  ros::WallDuration(0.05).sleep();
  {
    std::lock_guard<std::mutex> lock(mutex);
    EXPECT_TRUE(ins.empty()) << "no Imu after the fix yet: nothing is extrapolated";
  }
  imuAt(1000.020, 80.0);
  sensor_msgs::JointState j;
  j.header.stamp = ros::Time(1000.012);
  j.name = {"turret_pitch", "turret_roll", "turret_yaw"};
  j.position = {-0.2, 0.3, 0.1};
  joints.publish(j);
  ASSERT_TRUE(waitFor([&] { std::lock_guard<std::mutex> lock(mutex); return ins.size() == 1 && pod.size() == 1; }, 5.0));
  std::lock_guard<std::mutex> lock(mutex);
  EXPECT_EQ(ins[0]->header.stamp, f.header.stamp);
  EXPECT_DOUBLE_EQ(ins[0]->lat_deg, 38.86);
  EXPECT_DOUBLE_EQ(ins[0]->lon_deg, 121.64);
  EXPECT_DOUBLE_EQ(ins[0]->height_m, 210.5);
  EXPECT_NEAR(ins[0]->heading_deg, 5.0, 1e-6) << "halfway between headings 0° and 10° (slerp)";
  EXPECT_NEAR(ins[0]->pitch_deg, 0.0, 1e-9);
  EXPECT_NEAR(ins[0]->roll_deg, 0.0, 1e-9);
  EXPECT_NEAR(pod[0]->pan_deg, -0.1 * 180.0 / M_PI, 1e-9) << "pan_sign -1";
  EXPECT_NEAR(pod[0]->tilt_deg, -0.2 * 180.0 / M_PI, 1e-9);
  EXPECT_NEAR(pod[0]->roll_deg, -0.3 * 180.0 / M_PI, 1e-9) << "roll_sign -1";
  EXPECT_DOUBLE_EQ(pod[0]->focal_mm, 50.0);
  EXPECT_EQ(pod[0]->header.stamp, j.header.stamp);
}

TEST(StandardInputs, AnMslConfigurationOrAMissingFocalLengthStopsTheJob) {
  ros::NodeHandle nh("standard_bad");
  const std::string job = "/standard_bad/standard_inputs";
  EXPECT_THROW(StandardInputs(nh, ros::NodeHandle(job), "standard_inputs"), ConfigError) << "focal_mm unset";
  ros::param::set(job + "/focal_mm", 50.0);
  ros::param::set(job + "/pan_sign", 2.0);
  EXPECT_THROW(StandardInputs(nh, ros::NodeHandle(job), "standard_inputs"), ConfigError) << "a sign of 2";
  ros::param::set(job + "/pan_sign", 1.0);
  EXPECT_NO_THROW(StandardInputs(nh, ros::NodeHandle(job), "standard_inputs"));
  const std::string msl = testing::TempDir() + "/standard_inputs_msl.yaml";
  std::ofstream(msl) << "ins:\n  height_reference: msl\n";
  ros::param::set(job + "/config_files", std::vector<std::string>{msl});
  EXPECT_THROW(StandardInputs(nh, ros::NodeHandle(job), "standard_inputs"), ConfigError)
      << "NavSatFix altitudes are ellipsoidal";
}

/// An ImageOverlay in namespace @p ns with what the tests feed it and what it drew.
struct OverlayRig {
  ros::NodeHandle nh;
  ImageOverlay overlay;
  std::mutex mutex;
  std::vector<sensor_msgs::ImageConstPtr> drawn;
  ros::Subscriber sub;
  ros::Publisher images, results;
  /// (The overlay reads wait_s when it is made: set before.)
  static ros::NodeHandle withWait(const std::string& ns, double wait_s) {
    ros::param::set("/" + ns + "/image_overlay/wait_s", wait_s);
    return ros::NodeHandle(ns);
  }
  OverlayRig(const std::string& ns, double wait_s)
      : nh(withWait(ns, wait_s)), overlay(nh, ros::NodeHandle("/" + ns + "/image_overlay"), "image_overlay") {
    sub = nh.subscribe<sensor_msgs::Image>("image_overlay", 10, [this](const sensor_msgs::ImageConstPtr& m) {
      std::lock_guard<std::mutex> lock(mutex);
      drawn.push_back(m);
    });
    images = nh.advertise<sensor_msgs::Image>("image", 10);
    results = nh.advertise<TargetGeolocationArray>("geolocations", 10);
  }
  bool connected() {
    return waitFor([&] { return images.getNumSubscribers() > 0 && results.getNumSubscribers() > 0 &&
                                sub.getNumPublishers() > 0; }, 5.0);
  }
  /// Waits until the overlay has sent exactly @p n images.
  bool drawnExactly(std::size_t n) {
    return waitFor([&] { std::lock_guard<std::mutex> lock(mutex); return drawn.size() == n; }, 5.0);
  }
  /// A black mono IR image of @p width × @p height at @p stamp.
  static boost::shared_ptr<sensor_msgs::Image> blackImage(const ros::Time& stamp, std::uint32_t width,
                                                          std::uint32_t height) {
    auto m = boost::make_shared<sensor_msgs::Image>();
    m->header.stamp = stamp;
    m->encoding = "mono8";
    m->width = width;
    m->height = height;
    m->step = width;
    m->data.assign(static_cast<std::size_t>(width) * height, 0);
    return m;
  }
};

TEST(ImageOverlay, LocatedDetectionsAreBoxedAndImagesWithoutResultsStillGoOut) {
  OverlayRig rig("overlay", 0.2);
  ASSERT_TRUE(rig.connected());

  // A black mono IR image; its results come after it, as they do live.
  const auto image = OverlayRig::blackImage(ros::Time(1682906400, 500000000), 640, 512);
  rig.images.publish(image);
  auto located = boost::make_shared<TargetGeolocationArray>();
  located->header.stamp = image->header.stamp;
  TargetGeolocation ok;
  ok.target_id = 3;
  ok.status = TargetGeolocation::OK;
  ok.u_px = 200;
  ok.v_px = 150;
  ok.lat_deg = 38.86;
  ok.lon_deg = 121.64;
  TargetGeolocation lost;
  lost.target_id = 4;
  lost.status = TargetGeolocation::NO_POSE;
  lost.u_px = 400;
  lost.v_px = 300;
  located->targets = {ok, lost};
  ros::WallDuration(0.05).sleep();
  rig.results.publish(located);
  // A second image nobody located.
  auto orphan = boost::make_shared<sensor_msgs::Image>(*image);
  orphan->header.stamp = ros::Time(1682906401, 0);
  rig.images.publish(orphan);

  ASSERT_TRUE(rig.drawnExactly(2));
  std::lock_guard<std::mutex> lock(rig.mutex);
  const sensor_msgs::Image& a = *rig.drawn[0];
  ASSERT_EQ(a.encoding, "bgr8");
  ASSERT_EQ(a.header.stamp, image->header.stamp);
  auto at = [&](const sensor_msgs::Image& m, int u, int v) { return &m.data[v * m.step + 3 * u]; };
  const int half = 12;  // box_px 24
  const std::uint8_t* green_edge = at(a, 200, 150 - half);
  EXPECT_EQ(green_edge[1], 255) << "OK target boxed in green";
  EXPECT_EQ(green_edge[2], 0);
  const std::uint8_t* red_edge = at(a, 400 - half, 300);
  EXPECT_EQ(red_edge[2], 255) << "NO_POSE target boxed in red";
  const std::uint8_t* centre = at(a, 200, 150);
  EXPECT_EQ(centre[0] + centre[1] + centre[2], 0) << "the box leaves the target itself visible";
  EXPECT_EQ(rig.drawn[1]->header.stamp, orphan->header.stamp);
  EXPECT_EQ(rig.overlay.drawn(), 1u);
  EXPECT_EQ(rig.overlay.unmatched(), 1u);
}

TEST(ImageOverlay, ResultsStampedByAnotherClockMeetTheirImageWithinHalfAFrame) {
  OverlayRig rig("overlay_tolerance", 0.3);
  ASSERT_TRUE(rig.connected());
  auto image = [&](std::uint32_t sec, std::uint32_t nsec) {
    rig.images.publish(OverlayRig::blackImage(ros::Time(sec, nsec), 64, 48));
  };
  auto located = [&](std::uint32_t sec, std::uint32_t nsec) {
    auto m = boost::make_shared<TargetGeolocationArray>();
    m->header.stamp = ros::Time(sec, nsec);
    TargetGeolocation t;
    t.status = TargetGeolocation::OK;
    t.u_px = 30;
    t.v_px = 20;
    m->targets = {t};
    rig.results.publish(m);
  };
  // A camera stamp in nanoseconds; the detector's LCM stamp 4.2 ms later (µs clock).
  image(1682906402, 123456789);
  ros::WallDuration(0.03).sleep();
  located(1682906402, 127656000);
  // 25 ms apart: more than half a frame (16.7 ms at 30 Hz), another image's results.
  image(1682906403, 0);
  ros::WallDuration(0.03).sleep();
  located(1682906403, 25000000);
  ASSERT_TRUE(rig.drawnExactly(2));
  EXPECT_EQ(rig.overlay.drawn(), 1u) << "the 4.2 ms pair is one image";
  EXPECT_EQ(rig.overlay.unmatched(), 1u) << "the 25 ms pair is not";
  std::lock_guard<std::mutex> lock(rig.mutex);
  const sensor_msgs::Image& a = *rig.drawn[0];
  EXPECT_EQ(a.data[(20 - 12) * a.step + 3 * 30 + 1], 255) << "the 4.2 ms result is boxed on its image";
}

}  // namespace
}  // namespace sea_target_geolocation

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_live_node");
  ros::NodeHandle keep_alive;
  ros::AsyncSpinner spinner(1);  // one thread, like a nodelet's queue
  spinner.start();
  return RUN_ALL_TESTS();
}
