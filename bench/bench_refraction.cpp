// Long ranges from a ship's mast (docs/accuracy.md "Long ranges"): the refracted line of
// sight against an independent ray trace, noise-free, from 30 m and 200 m out to 0.9 ×
// the refracted horizon; then, by 1-km bin out to 20 km from 30 m, a Monte Carlo of every
// sensor error of the configuration (a calibrated installation) with the air's k drawn
// from N(0.13, 0.05) for each draw: the error and how often the CEP95 circle holds the
// truth, processed with k = 0.13 ± 0.05, with k = 0 (the straight ray), and with a laser
// range of 1 m σ.
// Usage: bench_refraction [DRAWS_PER_BIN]   (default 2000)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "ray_trace.h"
#include "sea_target_geolocation/geometry/geolocator.h"
#include "sea_target_geolocation/geometry/gimbal.h"
#include "sea_target_geolocation/geometry/refraction.h"
#include "sea_target_geolocation/io/geoid_files.h"

using namespace sea_target_geolocation;

namespace {

constexpr double kLat = 38.90, kLon = 121.70, kAirK = 0.13, kSigmaK = 0.05;

Config shipConfig(double k, double sigma_k) {
  Config c;
  c.surface.model = "ellipsoid";
  c.atmosphere.refraction_k = k;
  c.sigmas.refraction_k = sigma_k;
  c.sigmas.install_deg = 0.01;  // calibrated (seageo calibrate)
  c.sigmas.range_m = 1.0;
  return c;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double at = p / 100.0 * (v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(at);
  return i + 1 < v.size() ? v[i] + (at - i) * (v[i + 1] - v[i]) : v.back();
}

/// The sea point @p ground_m out at @p azimuth_deg from the platform, in ECEF and in the
/// platform's ENU.
Eigen::Vector3d seaPoint(double ground_m, double azimuth_deg, const PoseGeometry& platform, Eigen::Vector3d& enu) {
  double lat, lon;
  geodesicDirect(kLat, kLon, azimuth_deg, ground_m, lat, lon);
  Eigen::Vector3d ecef;
  ecefFromGeodetic(lat, lon, 0.0, ecef);
  enu = platform.ecef_from_enu.transpose() * (ecef - platform.ecef);
  return ecef;
}

/// Noise-free: where the ray traced through air of k = 0.13, leaving along @p d_enu,
/// meets the sea, against where @p locator puts that line of sight; nothing when one of
/// them meets no sea.
std::optional<std::pair<double, double>> againstTrace(const Geolocator& locator, const InsPose& ins,
                                                      const Eigen::Vector3d& d_enu, double max_m) {
  const Config& config = locator.config();
  Observation o;
  o.ins = ins;
  o.pod = podAnglesToward(config, ins, d_enu, 300.0);
  o.pixel = {config.camera.principalU(), config.camera.principalV()};
  const PoseGeometry pose = locator.prepare(o.ins, o.pod);
  const Geolocation r = locator.locate(o);
  test::RayTrace trace(pose.ecef, pose.ecef_from_enu * locator.lineOfSightEnu(pose, o.pixel), kAirK);
  if (!r.ok() || !trace.landOn(0.0, max_m, 10.0)) return std::nullopt;
  return std::make_pair((r.ecef - trace.position()).norm(), (trace.position() - pose.ecef).norm());
}

/// The straight ray's error where the air bends the line of sight (the table before).
void straightRayErrors(const Geolocator& bent) {
  const Config straight_config = shipConfig(0.0, 0.0);
  const Geolocator straight(straight_config, loadGeoidGrids(straight_config));
  std::printf("Noise-free, the same lines of sight located as straight rays (k = 0), error against the trace:\n\n"
              "| height | 2 km | 5 km | 10 km | 15 km | 20 km |\n|---:|---:|---:|---:|---:|---:|\n");
  for (double height : {30.0, 200.0}) {
    const InsPose ins{kLat, kLon, height, 0.0, 0.0, 0.0};
    const PoseGeometry platform = bent.prepare(ins, PodAngles{0.0, 0.0, 300.0});
    std::printf("| %.0f m |", height);
    for (double ground : {2e3, 5e3, 10e3, 15e3, 20e3}) {
      Eigen::Vector3d enu;
      seaPoint(ground, 30.0, platform, enu);
      const auto e = againstTrace(straight, ins, bent.departureEnu(enu), 3.0 * ground);
      if (e) {
        std::printf(" %.1f m (%.2f %%) |", e->first, 100.0 * e->first / e->second);
      } else {
        std::printf(" NO_INTERSECTION |");
      }
    }
    std::printf("\n");
  }
  std::printf("\n");
}

/// Noise-free: where the traced ray meets the sea against where the locator puts it.
void biasAgainstTheTrace() {
  const Config config = shipConfig(kAirK, 0.0);
  const Geolocator locator(config, loadGeoidGrids(config));
  std::printf("## Noise-free bias against an independent ray trace (k = %.2f, the configuration's = the air's)\n\n", kAirK);
  std::printf("| height | refracted horizon | 0.9 × horizon | largest bias | largest bias / range | at |\n|---:|---:|---:|---:|---:|---:|\n");
  for (double height : {30.0, 200.0}) {
    const double horizon = std::sqrt(2.0 * kRefractionEarthRadius_m * height / (1.0 - kAirK));
    const InsPose ins{kLat, kLon, height, 0.0, 0.0, 0.0};
    const PoseGeometry platform = locator.prepare(ins, PodAngles{0.0, 0.0, 300.0});
    double worst = 0.0, worst_rel = 0.0, worst_at = 0.0;
    for (double ground = 500.0; ground <= 0.9 * horizon; ground += 1000.0) {
      Eigen::Vector3d enu;
      seaPoint(ground, 30.0, platform, enu);
      const auto e = againstTrace(locator, ins, locator.departureEnu(enu), 2.0 * horizon);
      if (!e) {
        std::printf("| %.0f m | – | – | not located at %.0f m | | |\n", height, ground);
        continue;
      }
      if (e->first / e->second > worst_rel) worst_rel = e->first / e->second, worst = e->first, worst_at = ground;
    }
    std::printf("| %.0f m | %.1f km | %.1f km | %.3f m | %.1e | %.1f km |\n", height, horizon / 1e3, 0.9 * horizon / 1e3,
                worst, worst_rel, worst_at / 1e3);
  }
  std::printf("\n");
  straightRayErrors(locator);
}

struct Mode {
  const char* name;
  double k, sigma_k;
  bool range;
};

struct BinResult {
  std::vector<double> errors;
  int inside = 0, missed = 0;
  std::vector<double> cep;
};

/// One draw: the air's k, every sensor error, the truth seen through the true air.
void draw(const Mode& mode, double ground_lo, std::mt19937_64& rng, const GeoidGrids& grids, BinResult& out) {
  std::normal_distribution<double> n01;
  std::uniform_real_distribution<double> u01;
  const Config processing = shipConfig(mode.k, mode.sigma_k);
  const SigmaConfig& s = processing.sigmas;
  Config truth_config = processing;
  truth_config.atmosphere.refraction_k = kAirK + kSigmaK * n01(rng);
  truth_config.install.heading_deg += s.install_deg * n01(rng);
  truth_config.install.pitch_deg += s.install_deg * n01(rng);
  truth_config.install.roll_deg += s.install_deg * n01(rng);
  const Geolocator truth(truth_config, grids);
  const InsPose ins{kLat, kLon, 30.0, 360.0 * u01(rng), 0.0, 0.0};
  const PoseGeometry platform = truth.prepare(ins, PodAngles{0.0, 0.0, 300.0});
  Eigen::Vector3d enu;
  const Eigen::Vector3d target = seaPoint(ground_lo + 1000.0 * u01(rng), 360.0 * u01(rng), platform, enu);
  Observation o;
  o.ins = ins;
  o.pod = podAnglesToward(truth_config, ins, truth.departureEnu(enu), 300.0);
  o.pixel = {processing.camera.principalU(), processing.camera.principalV()};
  // The measurements: the truth plus each sensor's error (the INS position's is
  // centimetres: left out).
  o.ins.heading_deg = wrapDeg360(o.ins.heading_deg + s.heading_deg * n01(rng));
  o.ins.pitch_deg += s.pitch_deg * n01(rng);
  o.ins.roll_deg += s.roll_deg * n01(rng);
  o.ins.height_m += s.insHeight() * n01(rng);
  o.pod.pan_deg += s.pan_deg * n01(rng);
  o.pod.tilt_deg += s.tilt_deg * n01(rng);
  o.pixel.u += s.pixel_px * n01(rng);
  o.pixel.v += s.pixel_px * n01(rng);
  o.surface_height_m = s.surface_m * n01(rng);  // the sea is at 0: the surface we assume is off by this
  if (mode.range) o.range_m = (target - platform.ecef).norm() + s.range_m * n01(rng);
  const Geolocation r = Geolocator(processing, grids).locate(o);
  if (!r.ok()) {
    ++out.missed;
    return;
  }
  const double e = geodesicDistance(r.lat_deg, r.lon_deg, geodeticFromEcef(target).lat_deg, geodeticFromEcef(target).lon_deg);
  out.errors.push_back(e);
  out.cep.push_back(r.cep95_m);
  out.inside += e <= r.cep95_m;
}

void monteCarlo(int draws) {
  const GeoidGrids grids = loadGeoidGrids(shipConfig(kAirK, kSigmaK));
  const Mode modes[] = {{"k 0.13 ± 0.05", kAirK, kSigmaK, false},
                        {"k 0 (straight)", 0.0, 0.0, false},
                        {"k 0.13 ± 0.05, 1 m range", kAirK, kSigmaK, true},
                        {"k 0, 1 m range", 0.0, 0.0, true}};
  std::printf("## Monte Carlo from a 30 m mast, the air's k drawn from N(%.2f, %.2f), %d draws per bin\n\n", kAirK, kSigmaK, draws);
  std::printf("Each cell: median error m / CEP95 coverage %% / located %%.\n\n| ground range |");
  for (const Mode& m : modes) std::printf(" %s |", m.name);
  std::printf(" median CEP95 with range m |\n|---|---:|---:|---:|---:|---:|\n");
  std::mt19937_64 rng(2027);
  for (double lo = 0.0; lo < 20000.0; lo += 1000.0) {
    std::printf("| %.0f–%.0f km |", lo / 1e3, lo / 1e3 + 1);
    double ranged_cep = 0.0;
    for (const Mode& m : modes) {
      BinResult b;
      for (int i = 0; i < draws; ++i) draw(m, std::max(lo, 200.0), rng, grids, b);
      const double located = 100.0 * b.errors.size() / draws;
      if (b.errors.empty()) {
        std::printf(" – / – / 0 |");
      } else {
        std::printf(" %.1f / %.1f / %.1f |", percentile(b.errors, 50), 100.0 * b.inside / b.errors.size(), located);
      }
      if (m.range && m.k != 0.0) ranged_cep = percentile(b.cep, 50);
    }
    std::printf(" %.1f |\n", ranged_cep);
    std::fflush(stdout);
  }
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  const int draws = argc > 1 ? std::max(100, std::atoi(argv[1])) : 2000;
  biasAgainstTheTrace();
  monteCarlo(draws);
  return 0;
}
