// Latency of the live graph: FrameChain + Geolocator in this one process, as
// in one nodelet manager, fed in real time by INS and pod at 50 Hz and detections of
// N targets at 30 Hz. Latency = detection message published → its results received.
// The baseline in the same run is an echo job on the same transport that republishes
// each DetectionArray as an empty result at once: the floor the geolocator adds to.
// CPU = process CPU less this feeder's thread, as % of one core.
//
// Usage (with a ROS master running): bench_live SCENARIO.yaml [seconds] [targets]
//        [detector_delay_ms] [markers 0|1]
#include <ros/ros.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <sys/resource.h>
#include <unistd.h>

#include "sea_target_geolocation/bag/conversions.h"
#include "sea_target_geolocation/ros/frame_chain_publisher.h"
#include "sea_target_geolocation/ros/live_geolocator.h"
#include "sea_target_geolocation/app/simulator.h"
#include "sea_target_geolocation/io/config_yaml.h"
#include "live_feed.h"

using namespace sea_target_geolocation;

namespace {

double cpuSeconds(int who) {
  rusage u{};
  getrusage(who, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

struct Latencies {
  std::mutex mutex;
  std::map<ros::Time, ros::WallTime> sent;
  std::vector<double> ms;
  ros::WallTime warm_until;  ///< connections settle during the first second: not counted
  std::size_t warmup = 0;
  void received(const ros::Time& stamp) {
    const ros::WallTime now = ros::WallTime::now();
    std::lock_guard<std::mutex> lock(mutex);
    auto it = sent.find(stamp);
    if (it == sent.end()) return;
    if (it->second < warm_until) {
      ++warmup;
      sent.erase(it);
      return;
    }
    ms.push_back((now - it->second).toSec() * 1e3);
    if (getenv("BENCH_DEBUG") && ms.back() > 10) std::fprintf(stderr, "slow #%zu %.1f ms\n", ms.size(), ms.back());
    sent.erase(it);
  }
  void summary(const char* what, double baseline_p50 = 0) {
    std::lock_guard<std::mutex> lock(mutex);
    std::sort(ms.begin(), ms.end());
    auto pct = [&](double p) { return ms.empty() ? 0.0 : ms[std::min(ms.size() - 1, std::size_t(p / 100 * ms.size()))]; };
    std::printf("%-44s %6zu images  p50 %7.3f ms  p99 %7.3f ms  max %7.3f ms", what, ms.size(), pct(50), pct(99),
                ms.empty() ? 0.0 : ms.back());
    if (baseline_p50 > 0) std::printf("  (p50 %.1f x echo)", pct(50) / baseline_p50);
    std::printf("  lost %zu (first second not counted: %zu)\n", sent.size(), warmup);
  }
};

/// A marker subscriber makes the geolocator build its markers (rviz would).
void ignoreMarkers(const visualization_msgs::MarkerArray::ConstPtr&) {}

/// The publishers the feed goes out on.
struct Outlets {
  ros::Publisher ins, pod, detections, echo;
};

/// Plays the flight's messages at their own pace on the wall clock for @p seconds_run,
/// each image to the geolocator and (first) to the echo.
void play(const Simulation& sim, const bench::Feed& feed, double seconds_run, int targets, Outlets& out,
          Latencies& located, Latencies& echoed, const ros::WallTime& start) {
  const double t0 = feed.events.front().t;
  // Stamps are shifted onto the wall clock so that the streams are live.
  const double shift = start.toSec() - t0;
  for (const bench::Event& e : feed.events) {
    if (e.t - t0 > seconds_run) break;
    const ros::WallTime due = start + ros::WallDuration(e.t - t0);
    // One reading of the clock: a duration that turned negative would sleep ~136 years.
    const ros::WallDuration left = due - ros::WallTime::now();
    if (left > ros::WallDuration(0)) left.sleep();
    if (e.kind == bench::Event::kIns) {
      InsSample s = sim.ins[e.index];
      s.stamp += shift;
      out.ins.publish(boost::make_shared<InsSolution>(insMessage(s)));
    } else if (e.kind == bench::Event::kPod) {
      PodSample s = sim.pod[e.index];
      s.stamp += shift;
      out.pod.publish(boost::make_shared<PodState>(podMessage(s)));
    } else {
      auto m = bench::syntheticImage(feed.image_stamps[e.index] + shift, e.index, targets);
      auto copy = boost::make_shared<DetectionArray>(*m);
      {
        std::lock_guard<std::mutex> a(located.mutex), b(echoed.mutex);
        located.sent[m->header.stamp] = ros::WallTime::now();
        echoed.sent[m->header.stamp] = ros::WallTime::now();
      }
      // The echo first: it then measures the queue and transport alone.
      out.echo.publish(copy);
      out.detections.publish(m);
    }
  }
}

/// The echo's and the Geolocator's latencies (the latter beside the echo's median), the
/// CPU share and the results' statuses.
void printSummary(Latencies& located, Latencies& echoed, const LiveGeolocator& geolocator, int targets, double delay_s,
                  bool markers, double cpu_percent) {
  char what[128];
  std::snprintf(what, sizeof what, "echo (transport floor)");
  echoed.summary(what);
  double echo_p50;
  {
    std::lock_guard<std::mutex> lock(echoed.mutex);
    echo_p50 = echoed.ms.empty() ? 0 : echoed.ms[echoed.ms.size() / 2];
  }
  std::snprintf(what, sizeof what, "geolocator %d targets, detector +%.0f ms%s", targets, delay_s * 1e3,
                markers ? ", markers" : "");
  located.summary(what, echo_p50);
  const auto& counts = geolocator.statusCounts();
  std::printf("%-44s CPU %.1f %% of one core (FrameChain + Geolocator + TF + echo); results OK %llu, NO_POSE %llu\n",
              "", cpu_percent, static_cast<unsigned long long>(counts[0]), static_cast<unsigned long long>(counts[2]));
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "bench_live", ros::init_options::AnonymousName);
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_live SCENARIO.yaml [seconds] [targets] [detector_delay_ms] [markers 0|1]\n");
    return 2;
  }
  const double seconds_run = argc > 2 ? std::atof(argv[2]) : 20.0;
  const int targets = argc > 3 ? std::atoi(argv[3]) : 100;
  const double delay_s = (argc > 4 ? std::atof(argv[4]) : 50.0) / 1e3;
  const bool markers = argc > 5 && std::atoi(argv[5]) != 0;

  Scenario scenario = loadScenario(argv[1]);
  scenario.duration_s = seconds_run + 1.0;
  const Simulation sim = simulate(scenario);
  const std::string config = "/tmp/bench_live_" + std::to_string(::getpid()) + ".yaml";
  std::ofstream(config) << configToYaml(sim.config);
  ros::NodeHandle nh("bench");
  for (const char* job : {"/bench/frame_chain", "/bench/geolocator"}) {
    ros::param::set(std::string(job) + "/config_files", std::vector<std::string>{config});
  }
  ros::AsyncSpinner spinner(1);  // one thread: a nodelet's single-threaded queue
  spinner.start();
  FrameChainPublisher chain(nh, ros::NodeHandle("/bench/frame_chain"), "frame_chain");
  LiveGeolocator geolocator(nh, ros::NodeHandle("/bench/geolocator"), "geolocator");

  // The echo baseline: same transport and queue, no work.
  ros::Publisher echo_out = nh.advertise<TargetGeolocationArray>("echo_results", 100);
  ros::Subscriber echo_in = nh.subscribe<DetectionArray>("echo_detections", 100, [&](const DetectionArray::ConstPtr& m) {
    auto r = boost::make_shared<TargetGeolocationArray>();
    r->header = m->header;
    echo_out.publish(r);
  });
  Latencies located, echoed;
  ros::Subscriber results = nh.subscribe<TargetGeolocationArray>(
      "geolocations", 100, [&](const TargetGeolocationArray::ConstPtr& m) { located.received(m->header.stamp); });
  ros::Subscriber echo_results = nh.subscribe<TargetGeolocationArray>(
      "echo_results", 100, [&](const TargetGeolocationArray::ConstPtr& m) { echoed.received(m->header.stamp); });
  ros::Subscriber marker_sub;
  if (markers) {
    marker_sub = nh.subscribe("markers", 10, &ignoreMarkers);
  }
  Outlets outlets{nh.advertise<InsSolution>("ins", 1000), nh.advertise<PodState>("pod", 1000),
                  nh.advertise<DetectionArray>("detections", 100), nh.advertise<DetectionArray>("echo_detections", 100)};
  ros::WallDuration(1.0).sleep();

  const bench::Feed feed = bench::feedOf(sim, delay_s);
  const ros::WallTime start = ros::WallTime::now();
  located.warm_until = echoed.warm_until = start + ros::WallDuration(1.0);
  const double cpu0 = cpuSeconds(RUSAGE_SELF), feeder0 = cpuSeconds(RUSAGE_THREAD);
  play(sim, feed, seconds_run, targets, outlets, located, echoed, start);
  ros::WallDuration(1.0).sleep();
  const double wall = (ros::WallTime::now() - start).toSec();
  const double cpu = (cpuSeconds(RUSAGE_SELF) - cpu0) - (cpuSeconds(RUSAGE_THREAD) - feeder0);
  printSummary(located, echoed, geolocator, targets, delay_s, markers, 100.0 * cpu / wall);
  std::remove(config.c_str());
  return 0;
}
