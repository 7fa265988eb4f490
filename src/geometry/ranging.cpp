// A detection with a laser range (docs/frames.md "Laser range"): the point of the line
// of sight at that range, checked against the sea surface and fused with the surface's
// point along the same line of sight.
#include <algorithm>
#include <cmath>

#include "sea_target_geolocation/geometry/geolocator.h"
#include "sea_target_geolocation/geometry/refraction.h"

namespace sea_target_geolocation {

namespace {

/// A range and the surface disagree when the sea height the range implies is further
/// than this many σ from the configured surface (0.3 % of agreeing pairs at random).
constexpr double kDisagreeSigmas = 3.0;

/// Σ σ_k²·a_k·b_k over the inputs: the covariance of two linear functions of them.
template <typename A, typename B>
double covarianceOf(const A& a, const B& b, const std::array<double, kUncertaintyInputCount>& sigmas) {
  double sum = 0.0;
  for (int k = 0; k < kUncertaintyInputCount; ++k) sum += sigmas[k] * sigmas[k] * a.col(k).dot(b.col(k));
  return sum;
}

}  // namespace

void Geolocator::locateWithRange(const PoseGeometry& pose, const Pixel& pixel, const Eigen::Vector3d& ray_camera,
                                 const Intersection& hit, double range_m, std::optional<double> surface_height_m,
                                 const LocateOptions& options, Geolocation& out) const {
  const Eigen::Vector3d direction = pose.ecef_from_enu * out.ray_enu;
  const SightArc arc = sightArc(pose.ecef, direction, pose.ecef_from_enu.col(2), refraction_k_);
  const Eigen::Vector3d point = arc.at(range_m);
  const GeodeticFrame at_range = geodeticFrameFromEcef(point);
  const double surface = surface_height_m ? *surface_height_m : surface_.height(at_range.lat_deg, at_range.lon_deg);
  if (!std::isfinite(surface)) {
    out.status = Status::NoIntersection;
    out.detail = "surface height undefined at the laser range's point";
    return;
  }
  // The sea height the range implies, and its σ: the point's height moves by up·δp, the
  // configured surface by δh_s.
  const ArcMotion motion = arcMotion(pose, pixel, ray_camera, range_m);
  Eigen::Matrix<double, 1, kUncertaintyInputCount> vertical = at_range.ecef_from_enu.col(2).transpose() * motion;
  vertical(kSurfaceHeight) = -1.0;
  out.range_sea_height_m = at_range.height_m - surface;
  out.range_sea_height_sigma_m = std::sqrt(covarianceOf(vertical, vertical, sigmas_));
  out.range_disagrees = std::abs(*out.range_sea_height_m) > kDisagreeSigmas * out.range_sea_height_sigma_m;
  // Disagreeing, the range is kept and the surface's point dropped: a range that ends
  // above the sea is a target above it (a ship's bridge, a mast); one that ends below it
  // says the surface (tide, geoid) or k is off, or the angles are, and the range's point
  // is still the better of the two along the line of sight (the surface's moves by
  // 1/tan of the grazing angle per metre of height). Either way it is said and counted.
  const bool use_surface = hit.hit && !out.range_disagrees;
  out.range_alone = !use_surface;
  out.status = Status::Ok;
  out.detail = !out.range_disagrees ? (hit.hit ? "" : "line of sight misses the sea: located by the laser range alone")
               : *out.range_sea_height_m > 0.0
                   ? "laser range ends above the sea surface beyond 3 sigma (a target above the sea?): located by the range alone"
                   : "laser range ends below the sea surface beyond 3 sigma (surface, k or angles off?): located by the range alone";
  Eigen::Vector3d located = point;
  PositionJacobian jacobian = at_range.ecef_from_enu.leftCols<2>().transpose() * motion;
  if (use_surface) {
    // Both points lie on the one line of sight: the fused point is p_s + w·(p_r − p_s)
    // with the w that minimises the horizontal variance of (1 − w)·J_s + w·J_r, the
    // inputs they share (the angles) counted once.
    const PositionJacobian by_surface = refraction_k_ != 0.0 ? jacobianOnArc(pose, pixel, ray_camera, hit)
                                                             : jacobianAt(pose, pixel, ray_camera, hit);
    const PositionJacobian by_range = hit.ecef_from_enu.leftCols<2>().transpose() * motion;
    const PositionJacobian difference = by_range - by_surface;
    const double spread = covarianceOf(difference, difference, sigmas_);
    const double w = spread > 0.0 ? std::clamp(-covarianceOf(difference, by_surface, sigmas_) / spread, 0.0, 1.0) : 1.0;
    located = hit.ecef + w * (point - hit.ecef);
    jacobian = by_surface + w * difference;
  }
  const GeodeticFrame g = geodeticFrameFromEcef(located);
  out.lat_deg = g.lat_deg;
  out.lon_deg = g.lon_deg;
  out.height_m = g.height_m;
  out.ecef = located;
  out.up = g.ecef_from_enu.col(2);
  out.slant_range_m = (located - pose.ecef).norm();
  if (options.ground_range) {
    out.ground_range_m = geodesicDistance({pose.lat_deg, pose.lon_deg, pose.height_m, pose.ecef, pose.ecef_from_enu.col(2)},
                                          {g.lat_deg, g.lon_deg, g.height_m, located, out.up});
  }
  if (options.uncertainty) setUncertainty(jacobian, out);
}

}  // namespace sea_target_geolocation
