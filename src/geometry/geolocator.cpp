#include "sea_target_geolocation/geometry/geolocator.h"


#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "sea_target_geolocation/core/validation.h"
#include "sea_target_geolocation/geometry/chain.h"
#include "sea_target_geolocation/geometry/refraction.h"

namespace sea_target_geolocation {

double Geolocation::rayHeadingDeg() const { return wrapDeg360(rad2deg(std::atan2(ray_enu.x(), ray_enu.y()))); }

double Geolocation::rayElevationDeg() const { return rad2deg(std::asin(std::clamp(ray_enu.z(), -1.0, 1.0))); }

namespace {


/// ECEF → geodetic, with the ENU basis at that point as the columns of ecef_from_enu.
void geodeticFromEcef(const Eigen::Vector3d& p, double& lat, double& lon, double& h,
                      Eigen::Matrix3d& ecef_from_enu) {
  const GeodeticFrame g = geodeticFrameFromEcef(p);
  lat = g.lat_deg;
  lon = g.lon_deg;
  h = g.height_m;
  ecef_from_enu = g.ecef_from_enu;
}

bool within(double value, double lo, double hi) { return std::isfinite(value) && value >= lo && value <= hi; }

// Newton on f(t) = h(Q + t·d) − h_s stops when the height residual is below this.
constexpr double kHeightTolerance_m = 1e-5;
// ... and when the next Newton step along the ray is below this.
constexpr double kRangeTolerance_m = 1e-4;

}  // namespace



namespace {

std::shared_ptr<const GeoidModel> surfaceGrid(const Config& config, const GeoidGrids& grids) {
  if (!grids.surface && config.surface.model != "ellipsoid") {
    throw std::invalid_argument("Geolocator: no grid given for surface.model " + config.surface.model);
  }
  return grids.surface ? grids.surface : ellipsoidGeoid();
}

}  // namespace

Geolocator::Geolocator(const Config& config, const GeoidGrids& grids)
    : config_(config),
      grids_(grids),
      camera_(config.camera),
      surface_(surfaceGrid(config, grids), config.surface.offset_m),
      ins_heights_(config, grids.ins),
      refraction_k_(config.atmosphere.refraction_k) {
  const SigmaConfig& s = config.sigmas;
  const auto install = config.installSigmaDeg();
  sigmas_[kInsEast] = s.insHorizontal();
  sigmas_[kInsNorth] = s.insHorizontal();
  sigmas_[kInsUp] = s.insHeight();
  sigmas_[kInsHeading] = deg2rad(s.heading_deg);
  sigmas_[kInsPitch] = deg2rad(s.pitch_deg);
  sigmas_[kInsRoll] = deg2rad(s.roll_deg);
  sigmas_[kInstallHeading] = deg2rad(install[0]);
  sigmas_[kInstallPitch] = deg2rad(install[1]);
  sigmas_[kInstallRoll] = deg2rad(install[2]);
  sigmas_[kPodPan] = deg2rad(s.pan_deg);
  sigmas_[kPodTilt] = deg2rad(s.tilt_deg);
  sigmas_[kPodRoll] = deg2rad(s.gimbal_roll_deg);
  sigmas_[kPixelU] = s.pixel_px;
  sigmas_[kPixelV] = s.pixel_px;
  sigmas_[kFocal] = s.focal_mm;
  sigmas_[kSurfaceHeight] = s.surface_m;
  sigmas_[kRefractionK] = s.refraction_k;
  sigmas_[kLaserRange] = s.range_m;
  for (int k = 0; k < kUncertaintyInputCount; ++k) {
    correlated_[k] = correlatedAcrossFrames(k, config.tracking.correlated_ins, config.tracking.correlated_pod);
  }
}

Eigen::Matrix2d Geolocation::covariance() const {
  const double c = corr_east_north * sigma_east_m * sigma_north_m;
  Eigen::Matrix2d m;
  m << sigma_east_m * sigma_east_m, c, c, sigma_north_m * sigma_north_m;
  return m;
}

PoseGeometry Geolocator::prepare(const InsPose& ins, const PodAngles& pod) const {
  PoseGeometry g;
  auto invalid = [&g](const char* why) {
    g.status = Status::InvalidInput;
    g.detail = why;
    return g;
  };
  if (const char* why = invalidIns(ins)) return invalid(why);
  if (const char* why = invalidPod(pod)) return invalid(why);
  if (const char* why = camera_.focalProblem(pod.focal_mm)) return invalid(why);

  g.lat_deg = ins.lat_deg;
  g.lon_deg = ins.lon_deg;
  g.focal_mm = pod.focal_mm;
  const double undulation = surface_.undulation(ins.lat_deg, ins.lon_deg);
  if (!std::isfinite(undulation)) return invalid("geoid undefined at the platform position");
  g.height_m = ins_heights_.ellipsoidal(ins.lat_deg, ins.lon_deg, ins.height_m);
  if (!std::isfinite(g.height_m)) return invalid("geoid of ins.geoid undefined at the platform position");
  g.surface_height_nadir_m = undulation + surface_.offset();

  g.ecef_from_enu = ecefFromEnu(g.lat_deg, g.lon_deg, g.height_m, g.ecef);

  // d = L_k · A_k(s_k·a_k) · R_k · r with L_k the product left of step k, so
  // ∂d/∂a_k = L_k·s_k[e_k]×·A_k·R_k·r = (s_k·L_k·e_k) × d: each angle turns the ray
  // about its own axis carried into ENU by the rotations left of it.
  const Chain chain = rayChain(config_, ins, pod);
  Eigen::Matrix3d left = Eigen::Matrix3d::Identity();
  for (int k = 0; k < kChainAngles; ++k) {
    const ChainStep& step = chain[k];
    g.rotation_axis_ecef[k] = g.ecef_from_enu * (step.sense * left.col(static_cast<int>(step.axis)));
    left = left * step.rotation();
  }
  g.enu_from_camera = left;
  g.ecef_from_camera = g.ecef_from_enu * left;
  g.status = Status::Ok;
  return g;
}

PoseGeometry Geolocator::prepare(const InsPose& ins, const PodAngles& pod, const Eigen::Matrix3d& enu_from_camera) const {
  PoseGeometry g = prepare(ins, pod);
  if (g.ok()) {
    g.enu_from_camera = enu_from_camera;
    g.ecef_from_camera = g.ecef_from_enu * enu_from_camera;
  }
  return g;
}

Eigen::Vector3d Geolocator::lineOfSightEnu(const PoseGeometry& pose, const Pixel& pixel) const {
  return (pose.enu_from_camera * camera_.rayFromPixel(pixel, pose.focal_mm)).normalized();
}

Eigen::Vector3d Geolocator::departureEnu(const Eigen::Vector3d& enu) const {
  return departureToward(enu, Eigen::Vector3d::UnitZ(), refraction_k_);
}

std::optional<Pixel> Geolocator::project(const PoseGeometry& pose, const Eigen::Vector3d& point_ecef) const {
  if (!pose.ok()) return std::nullopt;
  const Eigen::Vector3d enu = pose.ecef_from_enu.transpose() * (point_ecef - pose.ecef);
  if (refraction_k_ == 0.0) return camera_.pixelFromRay(pose.enu_from_camera.transpose() * enu, pose.focal_mm);
  return camera_.pixelFromRay(pose.enu_from_camera.transpose() * departureEnu(enu), pose.focal_mm);
}

Intersection Geolocator::intersect(const Eigen::Vector3d& q, const Eigen::Vector3d& d,
                                   std::optional<double> fixed_height_m) const {
  double lat, lon, h;
  Eigen::Matrix3d ecef_from_enu;
  geodeticFromEcef(q, lat, lon, h, ecef_from_enu);
  const double surface = fixed_height_m ? *fixed_height_m : surface_.height(lat, lon);
  const RayStart start{h - surface, ecef_from_enu.col(2).dot(d), surface, {lat, lon, h, ecef_from_enu}};
  return refraction_k_ == 0.0 ? intersectFrom(q, d, fixed_height_m, start) : intersectArc(q, d, fixed_height_m, start);
}

Intersection Geolocator::intersect(const PoseGeometry& pose, const Eigen::Vector3d& d,
                                   std::optional<double> fixed_height_m) const {
  const double surface = fixed_height_m ? *fixed_height_m : pose.surface_height_nadir_m;
  const RayStart start{pose.height_m - surface, pose.ecef_from_enu.col(2).dot(d), surface,
                       {pose.lat_deg, pose.lon_deg, pose.height_m, pose.ecef_from_enu}};
  return refraction_k_ == 0.0 ? intersectFrom(pose.ecef, d, fixed_height_m, start)
                              : intersectArc(pose.ecef, d, fixed_height_m, start);
}

namespace {

/// A point Q + t·d of a ray: where it is and how high above the surface.
struct RaySample {
  double t, f, slope, surface;
  Eigen::Vector3d p;
  GeodeticFrame g;
};

/// One ray and Newton's method along it on f(t) = h(Q + t·d) − h_s; with @p arc, the
/// refracted line of sight (t its arc length).
class Ray {
 public:
  Ray(const Eigen::Vector3d& q, const Eigen::Vector3d& d, std::optional<double> fixed_height_m,
      const SurfaceModel& surface, const SightArc* arc = nullptr)
      : q_(q), d_(d), fixed_height_m_(fixed_height_m), surface_(surface), arc_(arc) {}

  /// The sample at @p t; @p near, the frame of an earlier sample of this ray or of its
  /// start, saves two atan2 (when within a few kilometres).
  RaySample at(double t, const GeodeticFrame* near) const {
    RaySample s;
    s.t = t;
    s.p = arc_ ? arc_->at(t) : Eigen::Vector3d(q_ + t * d_);
    s.g = geodeticFrameFromEcef(s.p, near);
    s.surface = fixed_height_m_ ? *fixed_height_m_ : surface_.height(s.g.lat_deg, s.g.lon_deg);
    s.f = s.g.height_m - s.surface;
    // The gradient of geodetic height is the unit ellipsoid normal (ENU up).
    s.slope = s.g.ecef_from_enu.col(2).dot(arc_ ? arc_->tangent(t) : d_);
    return s;
  }

  /// Newton from @p s. With @p start_surface (the surface height at t = 0) the step
  /// also follows the surface's own change along the ray, taken from the last two
  /// samples (a secant on h_s): on a geoid that change (about 1e-4 m per metre) would
  /// otherwise cost a third sample for most rays.
  std::optional<RaySample> newton(RaySample s, int max_iterations, bool monotone,
                                  std::optional<double> start_surface = std::nullopt) const {
    double previous_t = 0.0, previous_surface = start_surface.value_or(0.0);
    for (int i = 0; i < max_iterations; ++i) {
      if (!std::isfinite(s.f)) return std::nullopt;
      // Along a line, geodetic height is convex (distance to a convex body), so from
      // above the surface a Newton step never passes the first crossing, and a
      // non-negative slope there means the ray has stopped descending: no crossing.
      if (monotone && s.slope >= 0.0) return std::nullopt;
      double slope = s.slope;
      if (start_surface && std::abs(s.t - previous_t) > 1e-3) {
        slope -= (s.surface - previous_surface) / (s.t - previous_t);
      }
      if (slope == 0.0) return std::nullopt;
      const double step = -s.f / slope;
      // Converged in height and along the ray (at grazing incidence a tiny height
      // residual is a long way along the ray).
      if (std::abs(s.f) < kHeightTolerance_m && std::abs(step) < kRangeTolerance_m) return s;
      previous_t = s.t;
      previous_surface = s.surface;
      s = at(s.t + step, &s.g);
    }
    return std::nullopt;
  }

  /// First guess: the near forward crossing of the ellipsoid inflated by @p c metres
  /// (exact for surface.model = ellipsoid with no offset).
  std::optional<double> inflatedEllipsoidCrossing(double c) const {
    const double a = wgs84EquatorialRadius() + c;
    const double b = wgs84EquatorialRadius() * (1.0 - wgs84Flattening()) + c;
    const Eigen::Vector3d& q = q_;
    const Eigen::Vector3d& d = d_;
    const double qa = (d.x() * d.x() + d.y() * d.y()) / (a * a) + d.z() * d.z() / (b * b);
    const double qb = (q.x() * d.x() + q.y() * d.y()) / (a * a) + q.z() * d.z() / (b * b);
    const double qc = (q.x() * q.x() + q.y() * q.y()) / (a * a) + q.z() * q.z() / (b * b) - 1.0;
    const double disc = qb * qb - qa * qc;
    if (disc < 0.0) return std::nullopt;
    const double root = std::sqrt(disc);
    // Near root from outside (stable form), the only forward root from inside.
    const double t0 = qc > 0.0 ? qc / (-qb + root) : (-qb + root) / qa;
    if (!std::isfinite(t0) || !(t0 > 0.0)) return std::nullopt;
    return t0;
  }

  /// The point at @p t, which lies on the ellipsoid itself, in closed form: tan φ =
  /// z / ((1 − e²)·ρ), normal ∝ (x, y, z / (1 − e²)). This skips the ECEF → geodetic
  /// conversion, the costliest step of a result. Nothing at the poles (east undefined).
  std::optional<RaySample> onEllipsoid(double t) const {
    RaySample s;
    s.t = t;
    s.p = arc_ ? arc_->at(t) : Eigen::Vector3d(q_ + t * d_);
    // (hypot is exact to the last bit and slow; at the Earth's radius the square root
    // of the sum has no overflow to guard against: the arc's, the straight ray's as it was)
    const double rho = arc_ ? std::sqrt(s.p.x() * s.p.x() + s.p.y() * s.p.y()) : std::hypot(s.p.x(), s.p.y());
    if (!(rho > 1.0)) return std::nullopt;
    const double f = wgs84Flattening();
    const double one_minus_e2 = (1.0 - f) * (1.0 - f);
    s.g.lat_deg = rad2deg(std::atan2(s.p.z(), one_minus_e2 * rho));
    s.g.lon_deg = rad2deg(std::atan2(s.p.y(), s.p.x()));
    s.g.height_m = 0.0;
    s.f = 0.0;
    s.surface = 0.0;
    const Eigen::Vector3d up = Eigen::Vector3d(s.p.x(), s.p.y(), s.p.z() / one_minus_e2).normalized();
    const Eigen::Vector3d east(-s.p.y() / rho, s.p.x() / rho, 0.0);
    s.g.ecef_from_enu << east, up.cross(east), up;
    s.slope = up.dot(arc_ ? arc_->tangent(t) : d_);
    return s;
  }

  /// The arc's crossing of the ellipsoid inflated by @p c metres (its quadric
  /// (x² + y²)/a² + z²/b² = 1, 20 operations a step, no geodetic conversion) by Newton
  /// from @p s: the arc's counterpart of inflatedEllipsoidCrossing. Nothing unless it
  /// converges on a descending crossing.
  std::optional<double> arcEllipsoidCrossing(double c, double s) const {
    const double a = wgs84EquatorialRadius() + c;
    const double b = wgs84EquatorialRadius() * (1.0 - wgs84Flattening()) + c;
    const double ia2 = 1.0 / (a * a), ib2 = 1.0 / (b * b);
    for (int i = 0; i < 8; ++i) {
      const Eigen::Vector3d p = arc_->at(s), t = arc_->tangent(s);
      const double g = (p.x() * p.x() + p.y() * p.y()) * ia2 + p.z() * p.z() * ib2 - 1.0;
      const double slope = 2.0 * ((p.x() * t.x() + p.y() * t.y()) * ia2 + p.z() * t.z() * ib2);
      if (!(slope < 0.0)) return std::nullopt;
      const double step = -g / slope;
      s += step;
      if (!(s > 0.0)) return std::nullopt;
      if (std::abs(step) < 1e-7) return s;
    }
    return std::nullopt;
  }

 private:
  const Eigen::Vector3d& q_;
  const Eigen::Vector3d& d_;
  std::optional<double> fixed_height_m_;
  const SurfaceModel& surface_;
  const SightArc* arc_;
};

Intersection hitAt(const RaySample& s, const Eigen::Vector3d& tangent) {
  Intersection out;
  out.hit = true;
  out.tangent = tangent;
  out.range_m = s.t;
  out.ecef = s.p;
  out.lat_deg = s.g.lat_deg;
  out.lon_deg = s.g.lon_deg;
  out.height_m = s.g.height_m;
  out.ecef_from_enu = s.g.ecef_from_enu;
  return out;
}

Intersection missed(const char* why) {
  Intersection out;
  out.detail = why;
  return out;
}

/// Why a ray from @p start cannot reach the surface at all, or null. From above the
/// first crossing descends; from below (a surveyed point above the platform) height is
/// convex along the ray too (and the arc bends down): a ray that starts downwards goes
/// through the ground before it rises again.
const char* startProblem(double f0, double slope) {
  if (!std::isfinite(f0)) return "surface height undefined at the platform";
  if (std::abs(f0) < 1e-3) return "platform is on the surface";
  if (f0 > 0.0 && slope >= 0.0) return "line of sight does not descend to the surface";
  if (f0 < 0.0 && slope <= 0.0) return "line of sight does not rise to the surface above the platform";
  return nullptr;
}

}  // namespace

bool Geolocator::bareEllipsoid(std::optional<double> fixed_height_m) const {
  return fixed_height_m ? *fixed_height_m == 0.0 : surface_.isEllipsoid() && surface_.offset() == 0.0;
}

Intersection Geolocator::intersectFrom(const Eigen::Vector3d& q, const Eigen::Vector3d& d,
                                       std::optional<double> fixed_height_m, const RayStart& start) const {
  if (const char* why = startProblem(start.height_above_surface_m, start.slope)) return missed(why);
  const bool above = start.height_above_surface_m > 0.0;
  const Ray ray(q, d, fixed_height_m, surface_);
  // From above the first crossing descends, from below it ascends.
  auto rightWay = [above](const RaySample& s) { return above ? s.slope < 0.0 : s.slope > 0.0; };
  if (const auto t0 = ray.inflatedEllipsoidCrossing(start.surface_height_m)) {
    if (bareEllipsoid(fixed_height_m)) {
      // The surface is the ellipsoid itself (h_s = 0 everywhere): the near root is the answer.
      const auto s = ray.onEllipsoid(*t0);
      if (s && rightWay(*s)) return hitAt(*s, d);
    }
    const auto solved = ray.newton(ray.at(*t0, &start.frame), 12, false, start.surface_height_m);
    if (solved && solved->t > 0.0 && rightWay(*solved)) return hitAt(*solved, d);
  }
  if (!above) return missed("no forward crossing of the surface from below");
  // Grazing ray, or a guess that landed on the far crossing: walk from the platform,
  // which never skips the first crossing.
  const auto solved = ray.newton(ray.at(0.0, &start.frame), 200, true);
  if (solved && solved->t > 0.0) return hitAt(*solved, d);
  return missed("line of sight does not reach the surface");
}

namespace {

/// The first positive root of f0 + b·s + c·s²/2 (stable forms), or nothing.
std::optional<double> firstQuadraticRoot(double f0, double b, double c) {
  if (c == 0.0) {
    const double s = -f0 / b;
    return std::isfinite(s) && s > 0.0 ? std::optional<double>(s) : std::nullopt;
  }
  const double disc = b * b - 2.0 * c * f0;
  if (!(disc >= 0.0)) return std::nullopt;
  const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
  double best = std::numeric_limits<double>::infinity();
  for (double s : {q / (0.5 * c), f0 / q}) {
    if (std::isfinite(s) && s > 0.0) best = std::min(best, s);
  }
  return std::isfinite(best) ? std::optional<double>(best) : std::nullopt;
}

/// 1/(radius of curvature) of the ellipsoid's normal section along the horizontal part
/// of @p d at @p frame (Euler's formula).
double sectionCurvature(const GeodeticFrame& frame, const Eigen::Vector3d& d) {
  const double f = wgs84Flattening(), e2 = f * (2.0 - f), a = wgs84EquatorialRadius();
  const double east = frame.ecef_from_enu.col(0).dot(d), north = frame.ecef_from_enu.col(1).dot(d);
  const double horizontal2 = east * east + north * north;
  const double cos2_azimuth = horizontal2 > 0.0 ? north * north / horizontal2 : 1.0;
  const double sin_lat = frame.ecef_from_enu(2, 2);  // the up vector's z
  const double w2 = 1.0 - e2 * sin_lat * sin_lat;
  return std::sqrt(w2) / a * (cos2_azimuth * w2 / (1.0 - e2) + 1.0 - cos2_azimuth);
}

}  // namespace

Intersection Geolocator::intersectArc(const Eigen::Vector3d& q, const Eigen::Vector3d& d,
                                      std::optional<double> fixed_height_m, const RayStart& start) const {
  // (The arc bends down: a ray that starts level or rising meets the sea only in a duct,
  // hundreds of kilometres out, past anything a pod resolves.)
  const double f0 = start.height_above_surface_m;
  if (const char* why = startProblem(f0, start.slope)) return missed(why);
  const bool above = f0 > 0.0;
  const SightArc arc = sightArc(q, d, start.frame.ecef_from_enu.col(2), refraction_k_);
  const Ray ray(q, d, fixed_height_m, surface_, &arc);
  auto rightWay = [above](const RaySample& s) { return above ? s.slope < 0.0 : s.slope > 0.0; };
  // Height along the arc to second order: f0 + s·sin ε + s²·cos²ε·(1/ρ − k/R)/2, with ρ
  // the surface's radius of curvature along the ray: the first guess.
  const double c = arc.sin_zenith * arc.sin_zenith * sectionCurvature(start.frame, d) -
                   arc.curvature * arc.sin_zenith;
  if (auto s0 = firstQuadraticRoot(f0, start.slope, c)) {
    // Refined on the ellipsoid inflated by the surface under the platform, as the
    // straight ray's guess is: exact for the bare ellipsoid, one Newton step or two
    // from the answer on a geoid.
    const auto on_quadric = above ? ray.arcEllipsoidCrossing(start.surface_height_m, *s0) : std::nullopt;
    if (on_quadric) s0 = on_quadric;
    if (on_quadric && bareEllipsoid(fixed_height_m)) {
      const auto s = ray.onEllipsoid(*s0);
      if (s && rightWay(*s)) return hitAt(*s, arc.tangent(s->t));
    }
    const auto solved = ray.newton(ray.at(*s0, &start.frame), 12, false, start.surface_height_m);
    if (solved && solved->t > 0.0 && rightWay(*solved)) return hitAt(*solved, arc.tangent(solved->t));
  }
  if (!above) return missed("no forward crossing of the surface from below");
  // Near the refracted horizon: walk from the platform (height along the arc is convex
  // unless k exceeds the surface's curvature, a duct, where it is concave and Newton
  // from the platform converges from beyond the crossing).
  const auto solved = ray.newton(ray.at(0.0, &start.frame), 200, true);
  if (solved && solved->t > 0.0) return hitAt(*solved, arc.tangent(solved->t));
  return missed("line of sight does not reach the surface (beyond the refracted horizon)");
}

Intersection Geolocator::intersectFlat(const PoseGeometry& pose, const Eigen::Vector3d& ray_enu,
                                       const Eigen::Vector3d& direction, std::optional<double> surface_height_m) const {
  const double surface = surface_height_m ? *surface_height_m : pose.surface_height_nadir_m;
  const double depth = surface - pose.height_m;  // plane z = h_s − h_platform
  if (!(ray_enu.z() * depth > 0.0)) return missed("line of sight does not reach the flat-earth plane");
  const double t = depth / ray_enu.z();
  // Flat earth has no horizon: past the real one (√(H·(2R + H)) for a height H above
  // the surface) its answer is not a place on the sea at all.
  const double above = -depth, radius = wgs84EquatorialRadius();
  if (t * std::hypot(ray_enu.x(), ray_enu.y()) > std::sqrt(std::max(0.0, above * (2.0 * radius + above)))) {
    return missed("flat-earth intersection beyond the horizon");
  }
  Intersection hit;
  const TangentPlane local(pose.lat_deg, pose.lon_deg, pose.height_m);
  const Eigen::Vector3d p = t * ray_enu;
  local.reverse(p.x(), p.y(), p.z(), hit.lat_deg, hit.lon_deg, hit.height_m);
  hit.hit = true;
  hit.range_m = t;
  hit.tangent = direction;
  hit.ecef = pose.ecef + t * direction;
  double lat, lon, h;
  geodeticFromEcef(hit.ecef, lat, lon, h, hit.ecef_from_enu);
  return hit;
}

Geolocation Geolocator::locate(const Observation& obs, const LocateOptions& options) const {
  return locate(prepare(obs.ins, obs.pod), obs.pixel, obs.surface_height_m, options, obs.range_m);
}

Geolocation Geolocator::locate(const PoseGeometry& pose, const Pixel& pixel, std::optional<double> surface_height_m,
                               const LocateOptions& options, std::optional<double> range_m) const {
  Geolocation out;
  if (!pose.ok()) {
    out.status = pose.status;
    out.detail = pose.detail;
    return out;
  }
  if (!std::isfinite(pixel.u) || !std::isfinite(pixel.v) || !camera_.contains(pixel)) {
    out.status = Status::InvalidInput;
    out.detail = "pixel not a number inside the image";
    return out;
  }
  if (surface_height_m && !within(*surface_height_m, -1000.0, 10000.0)) {
    out.status = Status::InvalidInput;
    out.detail = "surface height not a number in [-1000, 10000] m";
    return out;
  }
  if (range_m && !(*range_m > 0.0 && *range_m <= kMaxLaserRange_m)) {
    out.status = Status::InvalidInput;
    out.detail = "laser range not a number in (0, 100000] m";
    return out;
  }
  const Eigen::Vector3d ray_camera = camera_.rayFromPixel(pixel, pose.focal_mm);
  if (!ray_camera.allFinite()) {
    out.status = Status::InvalidInput;
    out.detail = "lens distortion could not be removed at this pixel";
    return out;
  }
  const Eigen::Vector3d ray_enu = (pose.enu_from_camera * ray_camera).normalized();
  out.ray_enu = ray_enu;
  const Eigen::Vector3d direction = pose.ecef_from_enu * ray_enu;

  const Intersection hit = options.model == Model::Aop ? intersectFlat(pose, ray_enu, direction, surface_height_m)
                                                       : intersect(pose, direction, surface_height_m);
  if (range_m && options.model == Model::Iesi) {
    locateWithRange(pose, pixel, ray_camera, hit, *range_m, surface_height_m, options, out);
    return out;
  }
  if (!hit.hit) {
    out.status = Status::NoIntersection;
    out.detail = hit.detail;
    return out;
  }
  out.status = Status::Ok;
  out.lat_deg = hit.lat_deg;
  out.lon_deg = hit.lon_deg;
  out.height_m = hit.height_m;
  out.ecef = hit.ecef;
  out.up = hit.ecef_from_enu.col(2);
  out.slant_range_m = refraction_k_ == 0.0 || options.model == Model::Aop ? hit.range_m : (hit.ecef - pose.ecef).norm();
  if (options.ground_range) {
    out.ground_range_m = geodesicDistance({pose.lat_deg, pose.lon_deg, pose.height_m, pose.ecef, pose.ecef_from_enu.col(2)},
                                          {hit.lat_deg, hit.lon_deg, hit.height_m, hit.ecef, hit.ecef_from_enu.col(2)});
  }
  if (options.uncertainty) propagate(pose, pixel, ray_camera, hit, options.model == Model::Iesi && refraction_k_ != 0.0, out);
  return out;
}

PositionJacobian Geolocator::jacobianAt(const PoseGeometry& pose, const Pixel& pixel, const Eigen::Vector3d& ray_camera,
                                        const Intersection& hit) const {
  // p = Q + s·D with D the unnormalised ECEF ray and h(p) = h_s. To first order
  // n·δp = δh_s with n the surface normal at p, so
  //   δp = P·(δQ + s·δD) + D·δh_s/(n·D),   P = I − D·nᵀ/(n·D).
  const Eigen::Vector3d big_d = pose.ecef_from_camera * ray_camera;
  const double s = hit.range_m / big_d.norm();
  const Eigen::Matrix3d& target_ecef_from_enu = hit.ecef_from_enu;
  const Eigen::Vector3d normal = target_ecef_from_enu.col(2);
  const double nd = normal.dot(big_d);
  const Eigen::Matrix3d projector = Eigen::Matrix3d::Identity() - big_d * normal.transpose() / nd;
  // Rows east and north of the target's ENU, applied after the projector.
  const Eigen::Matrix<double, 2, 3> to_en = target_ecef_from_enu.leftCols<2>().transpose() * projector;

  PositionJacobian jacobian;
  for (int k = 0; k < 3; ++k) jacobian.col(kInsEast + k) = to_en * pose.ecef_from_enu.col(k);
  static_assert(kPodRoll - kInsHeading + 1 == kChainAngles, "the chain's angles are contiguous inputs");
  for (int k = 0; k < kChainAngles; ++k) {
    jacobian.col(kInsHeading + k) = to_en * (s * pose.rotation_axis_ecef[k].cross(big_d));
  }
  const Eigen::Matrix3d ray_jacobian = camera_.rayJacobian(pixel, pose.focal_mm);
  for (int k = 0; k < 3; ++k) {
    jacobian.col(kPixelU + k) = to_en * (s * (pose.ecef_from_camera * ray_jacobian.col(k)));
  }
  jacobian.col(kSurfaceHeight) = target_ecef_from_enu.leftCols<2>().transpose() * big_d / nd;
  // A straight ray that k would bend: δp = b'(κ)·dκ/dk·down with b' = s²/2 at κ = 0.
  const SightArc arc = sightArc(pose.ecef, big_d / big_d.norm(), pose.ecef_from_enu.col(2), 0.0);
  jacobian.col(kRefractionK) = to_en * (0.5 * hit.range_m * hit.range_m * arc.per_k * arc.down);
  jacobian.col(kLaserRange).setZero();
  return jacobian;
}

ArcMotion Geolocator::arcMotion(const PoseGeometry& pose, const Pixel& pixel, const Eigen::Vector3d& ray_camera,
                                double s) const {
  // p = Q + a(s)·d + b(s)·n(d) (refraction.h): how each input moves it at fixed s.
  const Eigen::Vector3d big_d = pose.ecef_from_camera * ray_camera;
  const double length = big_d.norm();
  const Eigen::Vector3d d = big_d / length;
  const SightArc arc = sightArc(pose.ecef, d, pose.ecef_from_enu.col(2), refraction_k_);
  const SightArc::Motion m = arc.motionAt(s);
  ArcMotion motion = ArcMotion::Zero();
  for (int k = 0; k < 3; ++k) motion.col(kInsEast + k) = pose.ecef_from_enu.col(k);
  for (int k = 0; k < kChainAngles; ++k) motion.col(kInsHeading + k) = arc.turned(m, pose.rotation_axis_ecef[k].cross(d));
  const Eigen::Matrix3d ray_jacobian = camera_.rayJacobian(pixel, pose.focal_mm);
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d dd = pose.ecef_from_camera * ray_jacobian.col(k) / length;
    motion.col(kPixelU + k) = arc.turned(m, dd - d.dot(dd) * d);
  }
  motion.col(kRefractionK) = m.per_curvature * arc.per_k;
  motion.col(kLaserRange) = arc.tangent(s);
  return motion;
}

PositionJacobian Geolocator::jacobianOnArc(const PoseGeometry& pose, const Pixel& pixel,
                                           const Eigen::Vector3d& ray_camera, const Intersection& hit) const {
  // At fixed s an input moves p by δp₀; the arc length then moves so that
  // n_p·δp = δh_s: δp = P·δp₀ + t·δh_s/(n_p·t), P = I − t·n_pᵀ/(n_p·t), t the arc's
  // tangent at p (the straight case with D → t). The range plays no part.
  const Eigen::Vector3d normal = hit.ecef_from_enu.col(2);
  const double nt = normal.dot(hit.tangent);
  const Eigen::Matrix3d projector = Eigen::Matrix3d::Identity() - hit.tangent * normal.transpose() / nt;
  PositionJacobian jacobian = hit.ecef_from_enu.leftCols<2>().transpose() * projector *
                              arcMotion(pose, pixel, ray_camera, hit.range_m);
  jacobian.col(kSurfaceHeight) = hit.ecef_from_enu.leftCols<2>().transpose() * hit.tangent / nt;
  jacobian.col(kLaserRange).setZero();
  return jacobian;
}

std::optional<PositionJacobian> Geolocator::positionJacobian(const Observation& obs) const {
  const PoseGeometry pose = prepare(obs.ins, obs.pod);
  LocateOptions options;
  options.uncertainty = false;
  options.ground_range = false;
  const Geolocation located = locate(pose, obs.pixel, obs.surface_height_m, options);
  if (!located.ok()) return std::nullopt;
  const Eigen::Vector3d ray_camera = camera_.rayFromPixel(obs.pixel, pose.focal_mm);
  if (refraction_k_ != 0.0) {
    return jacobianOnArc(pose, obs.pixel, ray_camera,
                         intersect(pose, pose.ecef_from_enu * located.ray_enu, obs.surface_height_m));
  }
  Intersection hit;
  hit.range_m = located.slant_range_m;
  hit.ecef = located.ecef;
  double lat, lon, h;
  geodeticFromEcef(located.ecef, lat, lon, h, hit.ecef_from_enu);
  return jacobianAt(pose, obs.pixel, ray_camera, hit);
}

void Geolocator::propagate(const PoseGeometry& pose, const Pixel& pixel, const Eigen::Vector3d& ray_camera,
                           const Intersection& hit, bool on_arc, Geolocation& out) const {
  setUncertainty(on_arc ? jacobianOnArc(pose, pixel, ray_camera, hit) : jacobianAt(pose, pixel, ray_camera, hit), out);
}

void Geolocator::setUncertainty(const PositionJacobian& jacobian, Geolocation& out) const {
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
  out.correlated_covariance.setZero();
  for (int k = 0; k < kUncertaintyInputCount; ++k) {
    const Eigen::Matrix2d term = sigmas_[k] * sigmas_[k] * jacobian.col(k) * jacobian.col(k).transpose();
    covariance += term;
    if (correlated_[k]) out.correlated_covariance += term;
  }
  out.sigma_east_m = std::sqrt(covariance(0, 0));
  out.sigma_north_m = std::sqrt(covariance(1, 1));
  const double product = out.sigma_east_m * out.sigma_north_m;
  out.corr_east_north = product > 0.0 ? covariance(0, 1) / product : 0.0;
  out.cep95_m = cep95FromCovariance(covariance(0, 0), covariance(1, 1), covariance(0, 1));
  out.image_area_m2 = std::abs(jacobian.block<2, 2>(0, kPixelU).determinant()) * camera_.pixelCount();
}


}  // namespace sea_target_geolocation
