// Soak run: FrameChain + Geolocator in this one process (as in one nodelet
// manager) replayed at the highest rate they sustain — the feeder keeps at most 30
// images in flight — with N targets per image, for a long simulated flight. Records
// resident memory every 30 simulated seconds and counts drops (detections published
// without a result) and statuses. Memory must stay flat and drops must be zero.
//
// Usage (with a ROS master running): bench_soak SCENARIO.yaml [simulated_s] [targets]
#include <ros/ros.h>

#include <atomic>
#include <cstdio>
#include <fstream>
#include <unistd.h>

#include "sea_target_geolocation/bag/conversions.h"
#include "sea_target_geolocation/ros/frame_chain_publisher.h"
#include "sea_target_geolocation/ros/live_geolocator.h"
#include "sea_target_geolocation/app/simulator.h"
#include "sea_target_geolocation/io/config_yaml.h"
#include "live_feed.h"

using namespace sea_target_geolocation;

namespace {

double residentMb() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * static_cast<double>(::sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

/// What came back from the geolocator.
struct Returned {
  std::atomic<std::uint64_t> images{0}, detections{0}, nan{0};
};

/// What the feeder sent.
struct Sent {
  std::uint64_t images = 0, detections = 0;
};

/// Publishes the flight's streams in time order as fast as the results come back
/// (never more than 30 images ahead), printing memory every 30 simulated seconds.
Sent play(const Simulation& sim, const bench::Feed& feed, double duration, int targets, ros::NodeHandle& nh,
          const Returned& back, const ros::WallTime& start) {
  ros::Publisher ins = nh.advertise<InsSolution>("ins", 1000);
  ros::Publisher pod = nh.advertise<PodState>("pod", 1000);
  ros::Publisher detections = nh.advertise<DetectionArray>("detections", 1000);
  ros::WallDuration(1.0).sleep();
  const double t0 = feed.events.front().t;
  double next_report = 0.0;
  Sent sent;
  for (const bench::Event& e : feed.events) {
    if (e.t - t0 > duration) break;
    if (e.kind == bench::Event::kIns) {
      ins.publish(boost::make_shared<InsSolution>(insMessage(sim.ins[e.index])));
    } else if (e.kind == bench::Event::kPod) {
      pod.publish(boost::make_shared<PodState>(podMessage(sim.pod[e.index])));
    } else {
      // Flow control: never more than 30 images ahead of the results (no queue drops).
      while (sent.images - back.images > 30) ros::WallDuration(0.0002).sleep();
      detections.publish(bench::syntheticImage(feed.image_stamps[e.index], e.index, targets));
      ++sent.images;
      sent.detections += targets;
    }
    if (e.t - t0 >= next_report) {
      std::printf("%12.0f %10.1f %12llu %12llu %8.1f\n", e.t - t0, (ros::WallTime::now() - start).toSec(),
                  static_cast<unsigned long long>(sent.detections),
                  static_cast<unsigned long long>(back.detections.load()), residentMb());
      std::fflush(stdout);
      next_report += 30.0;
    }
  }
  // The last images wait for INS after their stamp: at the end of the flight that is
  // the wait_s timeout.
  for (int i = 0; i < 100 && back.images < sent.images; ++i) ros::WallDuration(0.05).sleep();
  return sent;
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "bench_soak", ros::init_options::AnonymousName);
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_soak SCENARIO.yaml [simulated_s] [targets]\n");
    return 2;
  }
  const double duration = argc > 2 ? std::atof(argv[2]) : 600.0;
  const int targets = argc > 3 ? std::atoi(argv[3]) : 100;
  Scenario scenario = loadScenario(argv[1]);
  scenario.duration_s = duration + 1.0;
  const Simulation sim = simulate(scenario);
  const std::string config = "/tmp/bench_soak_" + std::to_string(::getpid()) + ".yaml";
  std::ofstream(config) << configToYaml(sim.config);
  ros::NodeHandle nh("soak");
  for (const char* job : {"/soak/frame_chain", "/soak/geolocator"}) {
    ros::param::set(std::string(job) + "/config_files", std::vector<std::string>{config});
  }
  ros::AsyncSpinner spinner(1);
  spinner.start();
  FrameChainPublisher chain(nh, ros::NodeHandle("/soak/frame_chain"), "frame_chain");
  LiveGeolocator geolocator(nh, ros::NodeHandle("/soak/geolocator"), "geolocator");
  Returned back;
  ros::Subscriber results = nh.subscribe<TargetGeolocationArray>(
      "geolocations", 1000, [&](const TargetGeolocationArray::ConstPtr& m) {
        for (const auto& t : m->targets) {
          if (!std::isfinite(t.lat_deg) || !std::isfinite(t.lon_deg) || !std::isfinite(t.cep95_m)) ++back.nan;
        }
        back.detections += m->targets.size();
        ++back.images;
      });
  // An image is published 50 ms (simulated) after its stamp, as a detector would.
  const bench::Feed feed = bench::feedOf(sim, 0.05);
  std::printf("soak: %.0f s simulated, %d targets per image, %zu images\n", duration, targets, feed.image_stamps.size());
  std::printf("%12s %10s %12s %12s %8s\n", "simulated_s", "wall_s", "detections", "results", "RSS_MB");
  const ros::WallTime start = ros::WallTime::now();
  const Sent sent = play(sim, feed, duration, targets, nh, back, start);
  const double wall = (ros::WallTime::now() - start).toSec();
  const auto& c = geolocator.statusCounts();
  std::printf("%12.0f %10.1f %12llu %12llu %8.1f\n", duration, wall, static_cast<unsigned long long>(sent.detections),
              static_cast<unsigned long long>(back.detections.load()), residentMb());
  std::printf("soak: %.0f simulated s in %.1f wall s (%.1f x real time, %.0f detections/s); drops %lld; "
              "%s; NaN in results %llu\n",
              duration, wall, duration / wall, sent.detections / wall,
              static_cast<long long>(sent.detections) - static_cast<long long>(back.detections.load()),
              statusCountsText(c).c_str(), static_cast<unsigned long long>(back.nan.load()));
  std::remove(config.c_str());
  return sent.detections == back.detections && back.nan == 0 ? 0 : 1;
}
