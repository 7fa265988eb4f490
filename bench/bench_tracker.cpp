// The tracker's cost per detection (association and track update, no output): ten
// targets drifting 50–100 m apart with one false alarm per image on average, 30 images a
// second for ten minutes, prepared in memory; association by position and by the
// detector's ids, each in rounds interleaved with the floor of bench_core (a GeographicLib
// Geocentric Forward + Reverse per detection), medians compared.
//
// `bench_tracker --once position|detector_id|setup` makes the images and runs one pass of
// one case (or none), no timing: for counting instructions (run_benchmarks.sh), where a
// case's count less the setup's is what the tracker executed.
#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/LocalCartesian.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "sea_target_geolocation/estimation/target_tracker.h"

using namespace sea_target_geolocation;

namespace {

constexpr int kTargets = 10;
constexpr double kImageHz = 30.0;
constexpr int kImages = 600 * 30;
constexpr int kRounds = 7;
volatile double g_sink = 0.0;

std::vector<std::vector<TrackMeasurement>> makeImages() {
  const GeographicLib::LocalCartesian plane(38.86, 121.64, 0.0);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 0.7), common(0.0, 3.0);
  std::uniform_real_distribution<double> across(-300.0, 300.0), u(0.0, 1.0);
  std::poisson_distribution<int> clutter(1.0);
  std::vector<std::vector<TrackMeasurement>> images(kImages);
  for (int k = 0; k < kImages; ++k) {
    const double t = k / kImageHz;
    const double se = common(rng), sn = common(rng);
    std::vector<std::pair<double, double>> at;
    for (int i = 0; i < kTargets; ++i) {
      if (u(rng) < 0.1) continue;
      at.emplace_back(75.0 * (i % 5) + 0.1 * t + se + noise(rng), 80.0 * (i / 5) - 0.05 * t + sn + noise(rng));
    }
    for (int c = clutter(rng); c > 0; --c) at.emplace_back(across(rng), across(rng));
    for (std::size_t j = 0; j < at.size(); ++j) {
      TrackMeasurement m;
      m.stamp = 1.7e9 + t;
      m.target_id = static_cast<std::int64_t>(j);
      plane.Reverse(at[j].first, at[j].second, 0.0, m.position.lat_deg, m.position.lon_deg, m.position.height_m);
      m.correlated_covariance = Eigen::Matrix2d::Identity() * 9.0;
      m.covariance = Eigen::Matrix2d::Identity() * 0.49 + m.correlated_covariance;
      m.image_area_m2 = 640 * 512 * 0.25;
      images[k].push_back(m);
    }
  }
  return images;
}

double perDetection(const std::vector<std::vector<TrackMeasurement>>& images, const std::function<void()>& run) {
  std::size_t n = 0;
  for (const auto& image : images) n += image.size();
  const auto start = std::chrono::steady_clock::now();
  run();
  return std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count() / n;
}

std::function<void()> tracking(const std::vector<std::vector<TrackMeasurement>>& images, Association association) {
  return [&images, association] {
    TrackingConfig c;
    c.association = association;
    TargetTracker tracker(c);
    std::size_t rows = 0;
    for (const auto& image : images) {
      tracker.advanceTo(image.front().stamp, [&rows](const TrackState&) { ++rows; });
      for (const FedTrack& f : tracker.addImage(image)) rows += f.row.has_value();
    }
    g_sink = static_cast<double>(rows + tracker.latest().size());
  };
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const auto images = makeImages();
  if (argc == 3 && std::strcmp(argv[1], "--once") == 0) {
    const std::string which = argv[2];
    if (which == "position") tracking(images, Association::Position)();
    else if (which == "detector_id") tracking(images, Association::DetectorId)();
    else if (which != "setup") return 2;
    std::size_t n = 0;
    for (const auto& image : images) n += image.size();
    std::printf("%zu detections\n", n);
    return 0;
  }
  std::size_t detections = 0;
  for (const auto& image : images) detections += image.size();
  const auto floor = [&images] {
    const auto& earth = GeographicLib::Geocentric::WGS84();
    double sum = 0.0;
    for (const auto& image : images) {
      for (const auto& m : image) {
        double x, y, z, lat, lon, h;
        earth.Forward(m.position.lat_deg, m.position.lon_deg, m.position.height_m, x, y, z);
        earth.Reverse(x, y, z, lat, lon, h);
        sum += lat;
      }
    }
    g_sink = sum;
  };
  const std::function<void()> position = tracking(images, Association::Position);
  const std::function<void()> by_id = tracking(images, Association::DetectorId);
  std::vector<double> f, p, d;
  for (int round = 0; round < kRounds; ++round) {
    f.push_back(perDetection(images, floor));
    p.push_back(perDetection(images, position));
    d.push_back(perDetection(images, by_id));
  }
  std::printf("%d targets, ~1 false alarm per image, %d images, %zu detections; median of %d rounds, one thread\n",
              kTargets, kImages, detections, kRounds);
  std::printf("%-52s %10s %9s\n", "case", "ns/det", "x floor");
  std::printf("%-52s %10.1f %9.2f\n", "floor: Geocentric Forward+Reverse", median(f), 1.0);
  std::printf("%-52s %10.1f %9.2f\n", "association by position + track update", median(p), median(p) / median(f));
  std::printf("%-52s %10.1f %9.2f\n", "association by detector id + track update", median(d), median(d) / median(f));
  return 0;
}
