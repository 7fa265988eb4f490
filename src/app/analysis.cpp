#include "sea_target_geolocation/app/analysis.h"


#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "sea_target_geolocation/geometry/gimbal.h"
#include "sea_target_geolocation/geometry/refraction.h"
#include "sea_target_geolocation/app/pipeline.h"
#include "sea_target_geolocation/reporting/report.h"
#include "sea_target_geolocation/io/geoid_files.h"

namespace sea_target_geolocation {

const std::vector<std::pair<std::string, std::vector<double>>>& defaultSensitivitySteps() {
  static const std::vector<std::pair<std::string, std::vector<double>>> steps{
      {"height", {0.1, 0.5, 1.0}},     {"heading", {0.02, 0.2, 2.0}}, {"pitch", {0.02, 0.2, 2.0}},
      {"roll", {0.02, 0.2, 2.0}},      {"pan", {0.02, 0.2, 2.0}},     {"tilt", {0.02, 0.2, 2.0}},
      {"pixel_u", {1.0, 3.0, 5.0}},    {"pixel_v", {1.0, 3.0, 5.0}},  {"focal", {0.1, 0.5, 1.0}}};
  return steps;
}

namespace {

void perturb(Observation& o, const std::string& input, double step) {
  if (input == "height") o.ins.height_m += step;
  else if (input == "heading") o.ins.heading_deg = wrapDeg360(o.ins.heading_deg + step);
  else if (input == "pitch") o.ins.pitch_deg += step;
  else if (input == "roll") o.ins.roll_deg += step;
  else if (input == "pan") o.pod.pan_deg += step;
  else if (input == "tilt") o.pod.tilt_deg += step;
  else if (input == "gimbal_roll") o.pod.roll_deg += step;
  else if (input == "pixel_u") o.pixel.u += step;
  else if (input == "pixel_v") o.pixel.v += step;
  else if (input == "focal") o.pod.focal_mm += step;
  else throw std::invalid_argument("unknown sensitivity input '" + input +
                                   "' (height, heading, pitch, roll, pan, tilt, gimbal_roll, pixel_u, pixel_v, focal)");
}

}  // namespace

std::vector<SensitivityRow> sensitivity(const Config& config, const Observation& observation,
                                        const std::vector<std::pair<std::string, std::vector<double>>>& steps) {
  const Geolocator locator(config, loadGeoidGrids(config));
  const Geolocation nominal = locator.locate(observation);
  if (!nominal.ok()) throw std::invalid_argument(std::string("the geometry is not located: ") + nominal.detail);
  std::vector<SensitivityRow> rows;
  for (const auto& [input, values] : steps) {
    for (double step : values) {
      Observation o = observation;
      perturb(o, input, step);
      const Geolocation r = locator.locate(o);
      SensitivityRow row{input, step, 0.0, 0.0, r.ok()};
      if (r.ok()) {
        row.error_m = geodesicDistance(r.lat_deg, r.lon_deg, nominal.lat_deg, nominal.lon_deg);
        row.rel_error = row.error_m / nominal.ground_range_m;
      }
      rows.push_back(row);
    }
  }
  return rows;
}

namespace {

/// A level platform heading north at @p height looking 30° right of the nose, its pod
/// aimed (principal point) at a target on the ellipsoid at @p slant metres, found on
/// the curved surface by bisection on the ground distance.
Observation aimedObservation(const Config& config, const MonteCarloOptions& options, double height, double slant,
                             const TangentPlane& local) {
  Observation o;
  o.ins = {options.latitude_deg, options.longitude_deg, height, 0.0, 0.0, 0.0};
  double lo = 0.0, hi = slant;
  GeodeticPoint target;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    geodesicDirect(o.ins.lat_deg, o.ins.lon_deg, 30.0, mid, target.lat_deg, target.lon_deg);
    double x, y, z;
    local.forward(target.lat_deg, target.lon_deg, 0.0, x, y, z);
    (std::sqrt(x * x + y * y + z * z) < slant ? lo : hi) = mid;
  }
  double x, y, z;
  local.forward(target.lat_deg, target.lon_deg, 0.0, x, y, z);
  // Along the refracted line of sight that reaches the target (the chord without refraction).
  const Eigen::Vector3d aim = departureToward(Eigen::Vector3d(x, y, z), Eigen::Vector3d::UnitZ(), config.atmosphere.refraction_k);
  o.pod = podAnglesToward(config, o.ins, aim, options.focal_mm);
  o.pixel = {config.camera.principalU(), config.camera.principalV()};
  o.surface_height_m = 0.0;
  return o;
}

/// One observation with every input drawn from its configured sigma (the
/// installation into @p drawn).
Observation drawnObservation(const Config& config, const Observation& o, const std::array<double, kUncertaintyInputCount>& sigma,
                             const TangentPlane& local, std::mt19937_64& rng,
                             std::normal_distribution<double>& normal, Config& drawn) {
  const auto install_sigma = config.installSigmaDeg();
  drawn = config;
  drawn.install.heading_deg += install_sigma[0] * normal(rng);
  drawn.install.pitch_deg += install_sigma[1] * normal(rng);
  drawn.install.roll_deg += install_sigma[2] * normal(rng);
  Observation p = o;
  local.reverse(sigma[kInsEast] * normal(rng), sigma[kInsNorth] * normal(rng), sigma[kInsUp] * normal(rng),
                p.ins.lat_deg, p.ins.lon_deg, p.ins.height_m);
  p.ins.heading_deg = wrapDeg360(p.ins.heading_deg + rad2deg(sigma[kInsHeading]) * normal(rng));
  p.ins.pitch_deg += rad2deg(sigma[kInsPitch]) * normal(rng);
  p.ins.roll_deg += rad2deg(sigma[kInsRoll]) * normal(rng);
  p.pod.pan_deg += rad2deg(sigma[kPodPan]) * normal(rng);
  p.pod.tilt_deg += rad2deg(sigma[kPodTilt]) * normal(rng);
  // Drawn only for a rolling gimbal, so that the draws of a two-axis one stay the same.
  if (sigma[kPodRoll] > 0.0) p.pod.roll_deg += rad2deg(sigma[kPodRoll]) * normal(rng);
  p.pixel.u += sigma[kPixelU] * normal(rng);
  p.pixel.v += sigma[kPixelV] * normal(rng);
  p.pod.focal_mm += sigma[kFocal] * normal(rng);
  p.surface_height_m = sigma[kSurfaceHeight] * normal(rng);
  // Drawn only when refraction is uncertain, so that the draws without it stay the same.
  if (sigma[kRefractionK] > 0.0) drawn.atmosphere.refraction_k += sigma[kRefractionK] * normal(rng);
  return p;
}

}  // namespace

std::vector<MonteCarloCell> monteCarlo(const Config& config, const MonteCarloOptions& options) {
  const GeoidGrids grids = loadGeoidGrids(config);  // one grid for every draw
  const Geolocator nominal_locator(config, grids);
  const auto& sigma = nominal_locator.inputSigmas();
  std::vector<MonteCarloCell> cells;
  std::mt19937_64 rng(options.seed);
  std::normal_distribution<double> normal;  // (shared by every cell: it keeps a spare draw)
  LocateOptions position_only;
  position_only.uncertainty = false;
  position_only.ground_range = false;
  for (double height : options.heights_m) {
    for (double slant : options.slant_ranges_m) {
      MonteCarloCell& cell = cells.emplace_back();
      cell.slant_range_m = slant;
      cell.height_m = height;
      if (!(height > 0.0) || !(slant > 0.0)) throw std::invalid_argument("heights and slant ranges must be > 0");
      if (slant <= height * 1.05) {
        cell.impossible = "slant range not above the height";
        continue;
      }
      const TangentPlane local(options.latitude_deg, options.longitude_deg, height);
      const Observation o = aimedObservation(config, options, height, slant, local);
      const Geolocation nominal = nominal_locator.locate(o);
      // Past the horizon the aim point is below it: the ray meets the sea nearer (or
      // not at all), and this cell's geometry does not exist.
      if (!nominal.ok() || std::abs(nominal.slant_range_m - slant) > 1.0) {
        cell.impossible = "beyond the horizon";
        continue;
      }
      cell.ground_range_m = nominal.ground_range_m;
      if (const auto j = nominal_locator.positionJacobian(o)) {
        for (int k = 0; k < kUncertaintyInputCount; ++k) cell.budget_m[k] = j->col(k).norm() * sigma[k];
      }
      std::vector<double> errors, rel;
      for (std::size_t i = 0; i < options.samples; ++i) {
        Config drawn;
        const Observation p = drawnObservation(config, o, sigma, local, rng, normal, drawn);
        const Geolocation r = Geolocator(drawn, grids).locate(p, position_only);
        if (!r.ok()) {  // a draw that lifts the ray above the horizon
          ++cell.missed;
          continue;
        }
        const double e = geodesicDistance(r.lat_deg, r.lon_deg, nominal.lat_deg, nominal.lon_deg);
        errors.push_back(e);
        rel.push_back(e / nominal.ground_range_m);
      }
      cell.samples = errors.size();
      cell.median_error_m = percentile(errors, 50);
      cell.p95_error_m = percentile(errors, 95);
      cell.median_rel_error = percentile(rel, 50);
      cell.p95_rel_error = percentile(rel, 95);
    }
  }
  return cells;
}

}  // namespace sea_target_geolocation
