// Core cost per target for frames of 100 targets, side by side with the floor that docs/benchmarks.md names
// names: one GeographicLib Geocentric::Forward + Reverse. Each case runs in rounds
// interleaved with the floor, and the medians are compared, so the ratios hold on a
// busy machine even when the absolute figures move.
//
//   bench_core                      the table
//   bench_core --write-observations FILE N   an observations CSV of N rows for the
//                                            end-to-end run of `seageo locate`
#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/Geodesic.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "sea_target_geolocation/geometry/geolocator.h"
#include "sea_target_geolocation/core/numbers.h"
#include "sea_target_geolocation/io/observations.h"
#include "sea_target_geolocation/io/geoid_files.h"

using namespace sea_target_geolocation;

namespace {

constexpr int kTargetsPerFrame = 100;
constexpr int kFrames = 200;
constexpr int kRounds = 9;

volatile double g_sink = 0.0;  // keeps the optimiser from deleting the work

struct Frame {
  InsPose ins;
  PodAngles pod;
  std::vector<Pixel> pixels;
};

std::vector<Frame> makeFrames(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0, 1);
  std::vector<Frame> frames(kFrames);
  for (auto& f : frames) {
    f.ins = {38.8 + 0.1 * u01(rng), 121.6 + 0.1 * u01(rng), 150 + 150 * u01(rng), 360 * u01(rng),
             -2 + 4 * u01(rng), -3 + 6 * u01(rng)};
    f.pod = {360 * u01(rng) - 180, -4 - 10 * u01(rng), 25 + 125 * u01(rng)};
    for (int i = 0; i < kTargetsPerFrame; ++i) f.pixels.push_back({640 * u01(rng), 256 + 256 * u01(rng)});
  }
  return frames;
}

/// Median over rounds of the ns per target of @p run (which processes all frames).
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double timeOnce(const std::function<void()>& run) {
  const auto start = std::chrono::steady_clock::now();
  run();
  const auto stop = std::chrono::steady_clock::now();
  return std::chrono::duration<double, std::nano>(stop - start).count() / (kFrames * kTargetsPerFrame);
}

struct Case {
  std::string name;
  std::function<void()> run;
};

int writeObservations(const char* path, long rows) {
  std::ofstream out(path, std::ios::binary);
  if (!out) return 1;
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u01(0, 1);
  std::string line;
  out << "id,ins_lat_deg,ins_lon_deg,ins_height_m,heading_deg,pitch_deg,roll_deg,pan_deg,tilt_deg,focal_mm,u_px,v_px\n";
  for (long i = 0; i < rows; ++i) {
    line.clear();
    line += std::to_string(i);
    const double values[] = {38.8 + 0.1 * u01(rng), 121.6 + 0.1 * u01(rng), 150 + 150 * u01(rng), 360 * u01(rng),
                             -2 + 4 * u01(rng),     -3 + 6 * u01(rng),      360 * u01(rng) - 180, -4 - 10 * u01(rng),
                             25 + 125 * u01(rng),   640 * u01(rng),         256 + 256 * u01(rng)};
    const int decimals[] = {9, 9, 3, 4, 4, 4, 4, 4, 1, 2, 2};
    for (int k = 0; k < 11; ++k) {
      line += ',';
      appendFixed(line, values[k], decimals[k]);
    }
    line += '\n';
    out << line;
  }
  return out ? 0 : 1;
}

/// Runs every case kRounds times beside the floor and prints the medians as ratios.
void runAndPrint(const Case& floor, const std::vector<Case>& cases) {
  std::printf("frames of %d targets, %d frames, median of %d rounds, one thread\n", kTargetsPerFrame, kFrames,
              kRounds);
  std::printf("%-46s %12s %10s\n", "case", "ns/target", "x floor");
  std::vector<double> floor_times;
  std::vector<std::vector<double>> times(cases.size());
  floor.run();  // warm up caches, the CEP table and the geoid grid
  for (const auto& c : cases) c.run();
  for (int round = 0; round < kRounds; ++round) {
    for (std::size_t i = 0; i < cases.size(); ++i) {
      floor_times.push_back(timeOnce(floor.run));
      times[i].push_back(timeOnce(cases[i].run));
    }
  }
  const double floor_ns = median(floor_times);
  std::printf("%-46s %12.1f %10.2f\n", floor.name.c_str(), floor_ns, 1.0);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const double ns = median(times[i]);
    std::printf("%-46s %12.1f %10.2f\n", cases[i].name.c_str(), ns, ns / floor_ns);
  }
}

/// The floor: an ECEF → geodetic → ECEF round trip of each located point.
Case floorCase(const std::vector<Eigen::Vector3d>& points) {
  return {"floor: Geocentric Forward+Reverse", [&points] {
            const auto& earth = GeographicLib::Geocentric::WGS84();
            double sum = 0.0;
            for (const auto& p : points) {
              double lat, lon, h, x, y, z;
              earth.Reverse(p.x(), p.y(), p.z(), lat, lon, h);
              earth.Forward(lat, lon, h, x, y, z);
              sum += x;
            }
            g_sink = sum;
          }};
}

/// Every frame located by @p locator with @p o.
std::function<void()> locateAll(const std::vector<Frame>& frames, const Geolocator& locator, LocateOptions o) {
  return [&frames, &locator, o] {
    double sum = 0.0;
    for (const auto& f : frames) {
      const PoseGeometry pose = locator.prepare(f.ins, f.pod);
      for (const auto& p : f.pixels) sum += locator.locate(pose, p, std::nullopt, o).lat_deg;
    }
    g_sink = sum;
  };
}

LocateOptions options(Model model, bool uncertainty, bool ground_range) {
  LocateOptions o(model);
  o.uncertainty = uncertainty;
  o.ground_range = ground_range;
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 4 && std::strcmp(argv[1], "--write-observations") == 0) {
    return writeObservations(argv[2], std::atol(argv[3]));
  }
  const std::vector<Frame> frames = makeFrames(11);
  Config ellipsoid_config;
  ellipsoid_config.surface.model = "ellipsoid";  // (the default surface is egm96, docs/frames.md)
  Config egm96_config;
  egm96_config.surface.model = "egm96";
  const Geolocator ellipsoid{ellipsoid_config, loadGeoidGrids(ellipsoid_config)}, egm96{egm96_config, loadGeoidGrids(egm96_config)};

  // Targets for the floor: the located points themselves; for the ground-range cases
  // the platform and each target as the locator has them.
  std::vector<Eigen::Vector3d> points;
  std::vector<std::pair<GeodeticEcefPoint, GeodeticEcefPoint>> ends;
  for (const auto& f : frames) {
    const PoseGeometry pose = ellipsoid.prepare(f.ins, f.pod);
    const GeodeticEcefPoint platform{pose.lat_deg, pose.lon_deg, pose.height_m, pose.ecef, pose.ecef_from_enu.col(2)};
    for (const auto& p : f.pixels) {
      const Geolocation r = ellipsoid.locate(pose, p);
      points.push_back(r.ecef);
      ends.push_back({platform, geodeticEcefPoint(r.lat_deg, r.lon_deg, r.height_m)});
    }
  }
  const std::vector<Case> cases{
      {"ground range: GeographicLib Geodesic::Inverse",
       [&ends] {
         double sum = 0.0;
         for (const auto& [from, to] : ends) sum += geodesicDistance(from.lat_deg, from.lon_deg, to.lat_deg, to.lon_deg);
         g_sink = sum;
       }},
      {"ground range: short-line geodesic (ours)",
       [&ends] {
         double sum = 0.0;
         for (const auto& [from, to] : ends) sum += geodesicDistance(from, to);
         g_sink = sum;
       }},
      {"position only (ellipsoid)", locateAll(frames, ellipsoid, options(Model::Iesi, false, false))},
      {"position + uncertainty (ellipsoid)", locateAll(frames, ellipsoid, options(Model::Iesi, true, false))},
      {"full result: + geodesic ground range", locateAll(frames, ellipsoid, options(Model::Iesi, true, true))},
      {"full result, egm96 surface", locateAll(frames, egm96, options(Model::Iesi, true, true))},
      {"full result, aop flat-earth baseline", locateAll(frames, ellipsoid, options(Model::Aop, true, true))},
  };
  runAndPrint(floorCase(points), cases);
  return 0;
}
