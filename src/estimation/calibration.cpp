#include "sea_target_geolocation/estimation/calibration.h"


#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>
#include <random>
#include <sstream>
#include <stdexcept>

#include "sea_target_geolocation/geometry/camera.h"
#include "sea_target_geolocation/geometry/chain.h"
#include "sea_target_geolocation/geometry/refraction.h"
#include "sea_target_geolocation/geometry/surface.h"
#include "sea_target_geolocation/estimation/time_matching.h"

namespace sea_target_geolocation {

CalibrationVectors calibrationVectors(const Config& config, const CalibrationPoint& point,
                                      const InsHeightModel& heights) {
  const Observation& o = point.observation;
  const double height = heights.ellipsoidal(o.ins.lat_deg, o.ins.lon_deg, o.ins.height_m);
  const TangentPlane platform(o.ins.lat_deg, o.ins.lon_deg, height);
  Eigen::Vector3d enu;
  platform.forward(point.truth.lat_deg, point.truth.lon_deg, point.truth.height_m, enu.x(), enu.y(), enu.z());
  CalibrationVectors v;
  v.range_m = enu.norm();
  const Chain chain = rayChain(config, o.ins, o.pod);
  const Eigen::Matrix3d enu_from_body = stageRotation(chain, kInsStage);
  // The direction the line of sight leaves in to reach the point (bent by refraction).
  const double k = config.atmosphere.refraction_k;
  v.body = (enu_from_body.transpose() * (k == 0.0 ? enu : departureToward(enu, Eigen::Vector3d::UnitZ(), k))).normalized();
  v.up = enu_from_body.transpose() * Eigen::Vector3d::UnitZ();
  const CameraModel camera(config.camera);
  v.pod = (stageRotation(chain, kGimbalStage) * camera.rayFromPixel(o.pixel, o.pod.focal_mm)).normalized();
  return v;
}

namespace {

Eigen::Matrix3d installation(const Eigen::Vector3d& angles_rad) {
  return rotationFromHeadingPitchRoll(angles_rad[0], angles_rad[1], angles_rad[2]);
}

/// Closed-form Wahba: the rotation R minimising Σ |b_i − R·p_i|² (SVD of Σ b pᵀ).
Eigen::Matrix3d wahba(const std::vector<CalibrationVectors>& v, const std::vector<std::size_t>& use) {
  Eigen::Matrix3d b = Eigen::Matrix3d::Zero();
  for (std::size_t i : use) b += v[i].body * v[i].pod.transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(b, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

/// Two small-angle residuals (radians) of one point, R·p − b: across the line of
/// sight (horizontal) and along the vertical plane through it.
Eigen::Vector2d residual(const Eigen::Matrix3d& r, const CalibrationVectors& v) {
  const Eigen::Vector3d predicted = r * v.pod;
  Eigen::Vector3d across = v.up.cross(v.body);
  if (across.norm() < 1e-9) across = v.body.unitOrthogonal();  // looking straight down
  across.normalize();
  const Eigen::Vector3d vertical = v.body.cross(across);
  return Eigen::Vector2d(predicted.dot(across), predicted.dot(vertical));
}

/// Weights of the two residual components (1/σ²).
struct Weights {
  double across = 1.0, vertical = 1.0;
};

double angleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

struct Fit {
  Eigen::Vector3d angles;           ///< heading, pitch, roll (rad)
  Eigen::Matrix3d normal;           ///< JᵀJ at the solution
  double sum_squares = 0.0;
};

/// Gauss-Newton on the Euler angles of the installation from the Wahba start,
/// weighted least squares on the residual components.
Fit refine(const std::vector<CalibrationVectors>& v, const std::vector<std::size_t>& use, const Weights& w = Weights()) {
  const Eigen::Vector2d scale(std::sqrt(w.across), std::sqrt(w.vertical));
  const auto start = headingPitchRollFromRotation(wahba(v, use));
  Fit fit;
  fit.angles = Eigen::Vector3d(start.heading_rad, start.pitch_rad, start.roll_rad);
  const std::size_t m = 2 * use.size();
  Eigen::VectorXd r(m);
  Eigen::MatrixXd j(m, 3);
  for (int iteration = 0; iteration < 20; ++iteration) {
    const Eigen::Matrix3d rot = installation(fit.angles);
    for (std::size_t k = 0; k < use.size(); ++k) r.segment<2>(2 * k) = residual(rot, v[use[k]]).cwiseProduct(scale);
    for (int a = 0; a < 3; ++a) {
      Eigen::Vector3d step = Eigen::Vector3d::Zero();
      step[a] = 1e-7;
      const Eigen::Matrix3d plus = installation(fit.angles + step), minus = installation(fit.angles - step);
      for (std::size_t k = 0; k < use.size(); ++k) {
        j.block<2, 1>(2 * k, a) = (residual(plus, v[use[k]]) - residual(minus, v[use[k]])).cwiseProduct(scale) / 2e-7;
      }
    }
    fit.normal = j.transpose() * j;
    fit.sum_squares = r.squaredNorm();
    const Eigen::Vector3d delta = fit.normal.ldlt().solve(-j.transpose() * r);
    if (!delta.allFinite()) break;
    fit.angles += delta;
    if (delta.norm() < 1e-12) break;
  }
  const Eigen::Matrix3d rot = installation(fit.angles);
  fit.sum_squares = 0.0;
  for (std::size_t k : use) fit.sum_squares += residual(rot, v[k]).cwiseProduct(scale).squaredNorm();
  return fit;
}

double median(std::vector<double> x) {
  std::sort(x.begin(), x.end());
  const std::size_t n = x.size();
  return n == 0 ? 0.0 : (n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]));
}

const char* kAngleNames[] = {"heading", "pitch", "roll"};

}  // namespace

namespace {

// Floor of the robust sigma: noise-free points must not all look like outliers.
constexpr double kSigmaFloor = 2e-5;  // rad, 0.001°

/// The state of one calibration: the vectors of every point, which are used, the fit.
struct Calibration {
  std::vector<CalibrationVectors> v;
  std::vector<bool> outlier, duplicate;
  Fit fit;
  Weights weights;
  double sigma_across = kSigmaFloor, sigma_vertical = kSigmaFloor;
  double prior_across = 0.0, prior_vertical = 0.0;  ///< sensor noise of one observation (rad)
  std::vector<std::size_t> inliers() const {
    std::vector<std::size_t> use;
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!outlier[i] && !duplicate[i]) use.push_back(i);
    }
    return use;
  }
};

/// The sensor noise of one observation in the two residual components (rad): heading
/// and pan across the line of sight, pitch, roll and tilt along the vertical, and a
/// pixel either way. The scatter the fit assumes is never smaller than this.
void priorNoise(const Config& config, const std::vector<CalibrationPoint>& points, Calibration& c) {
  const SigmaConfig& s = config.sigmas;
  double pixel = 0.0;
  for (const auto& p : points) pixel += s.pixel_px * config.camera.pixel_pitch_mm[0] / p.observation.pod.focal_mm;
  pixel /= static_cast<double>(points.size());
  auto rss = [](std::initializer_list<double> x) {
    double sum = 0.0;
    for (double v : x) sum += v * v;
    return std::sqrt(sum);
  };
  c.prior_across = rss({deg2rad(s.heading_deg), deg2rad(s.pan_deg), pixel});
  c.prior_vertical = rss({deg2rad(s.pitch_deg), deg2rad(s.roll_deg), deg2rad(s.tilt_deg), pixel});
}

/// Observations repeated exactly (one frame given twice) carry no more information
/// than one: only the first is used.
void markDuplicates(Calibration& c) {
  std::map<std::array<double, 6>, std::size_t> seen;
  c.duplicate.assign(c.v.size(), false);
  for (std::size_t i = 0; i < c.v.size(); ++i) {
    const auto& x = c.v[i];
    const std::array<double, 6> key{x.body.x(), x.body.y(), x.body.z(), x.pod.x(), x.pod.y(), x.pod.z()};
    c.duplicate[i] = !seen.emplace(key, i).second;
  }
}

/// Weighted fit on the inliers: unweighted first, then twice weighted by the scatter
/// of each residual component (robust, and at least the sensor noise).
void fitInliers(Calibration& c) {
  const std::vector<std::size_t> use = c.inliers();
  c.fit = refine(c.v, use);
  for (int pass = 0; pass < 2; ++pass) {
    const Eigen::Matrix3d rot = installation(c.fit.angles);
    std::vector<double> across, vertical;
    for (std::size_t i : use) {
      const Eigen::Vector2d r = residual(rot, c.v[i]);
      across.push_back(std::abs(r.x()));
      vertical.push_back(std::abs(r.y()));
    }
    c.sigma_across = std::max({kSigmaFloor, c.prior_across, 1.4826 * median(across)});
    c.sigma_vertical = std::max({kSigmaFloor, c.prior_vertical, 1.4826 * median(vertical)});
    c.weights = {1.0 / (c.sigma_across * c.sigma_across), 1.0 / (c.sigma_vertical * c.sigma_vertical)};
    c.fit = refine(c.v, use, c.weights);
  }
}

/// Outliers: the residual, normalised by the scatter of each component, against
/// `threshold` robust sigmas of all such residuals (1.4826 × median). Judged only
/// with redundancy left (at least three points after removal). True if any was found.
bool rejectOutliers(Calibration& c, double threshold) {
  const std::vector<std::size_t> use = c.inliers();
  if (use.size() < 4) return false;
  const Eigen::Matrix3d rot = installation(c.fit.angles);
  std::vector<double> normalised;
  for (std::size_t i : use) {
    const Eigen::Vector2d r = residual(rot, c.v[i]);
    normalised.push_back(std::hypot(r.x() / c.sigma_across, r.y() / c.sigma_vertical));
  }
  const double limit = threshold * 1.4826 * median(normalised);
  std::vector<std::size_t> above;
  for (std::size_t k = 0; k < use.size(); ++k) {
    // ... and above a floor, so that near-perfect data has no "outliers".
    if (normalised[k] > limit && residual(rot, c.v[use[k]]).norm() > threshold * kSigmaFloor) above.push_back(k);
  }
  if (above.empty() || use.size() - above.size() < 3) return false;
  for (std::size_t k : above) c.outlier[use[k]] = true;
  return true;
}

/// Refuses a geometry that cannot determine the installation: fewer than two
/// distinct observations, or lines of sight that leave a rotation unobserved.
void checkDeterminable(const Calibration& c) {
  const std::size_t distinct = c.inliers().size();
  if (distinct < 2) {
    throw std::invalid_argument("calibration needs at least 2 distinct surveyed observations (" +
                                std::to_string(distinct) + " after removing exact repeats): one direction leaves "
                                "the rotation about it unknown");
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(c.fit.normal);
  const double weakest = eigen.eigenvalues()(0), strongest = eigen.eigenvalues()(2);
  if (!(weakest > 1e-12 * strongest)) {
    throw std::invalid_argument("the observations do not determine the installation: every line of sight is along "
                                "one direction, so the rotation about it is unobserved; add points at other azimuths "
                                "and image positions");
  }
}

/// Residuals in degrees and metres, and leave-one-out prediction errors (of an even
/// sample of 200 points for long logs).
void residuals(const std::vector<CalibrationPoint>& points, const Calibration& c, CalibrationResult& out) {
  const std::vector<std::size_t> use = c.inliers();
  const Eigen::Matrix3d rot = installation(c.fit.angles);
  double sum_deg = 0, sum_m = 0, loo_deg = 0, loo_m = 0;
  std::size_t loo_count = 0;
  const std::size_t stride = std::max<std::size_t>(1, use.size() / 200);
  for (std::size_t i = 0; i < points.size(); ++i) {
    PointResidual p;
    p.id = points[i].id;
    p.range_m = c.v[i].range_m;
    p.outlier = c.outlier[i];
    p.duplicate = c.duplicate[i];
    const double angle = angleBetween(rot * c.v[i].pod, c.v[i].body);
    p.residual_deg = rad2deg(angle);
    p.residual_m = angle * c.v[i].range_m;
    const auto rank = static_cast<std::size_t>(std::find(use.begin(), use.end(), i) - use.begin());
    if (rank < use.size()) {
      sum_deg += p.residual_deg * p.residual_deg;
      sum_m += p.residual_m * p.residual_m;
      if (use.size() >= 3 && rank % stride == 0) {
        std::vector<std::size_t> others;
        for (std::size_t k : use) {
          if (k != i) others.push_back(k);
        }
        const Fit without = refine(c.v, others, c.weights);
        const double predicted = angleBetween(installation(without.angles) * c.v[i].pod, c.v[i].body);
        p.leave_one_out_deg = rad2deg(predicted);
        p.leave_one_out_m = predicted * c.v[i].range_m;
        loo_deg += p.leave_one_out_deg * p.leave_one_out_deg;
        loo_m += p.leave_one_out_m * p.leave_one_out_m;
        ++loo_count;
      }
    }
    out.points.push_back(p);
  }
  out.rms_deg = std::sqrt(sum_deg / use.size());
  out.rms_m = std::sqrt(sum_m / use.size());
  if (loo_count) {
    out.leave_one_out_rms_deg = std::sqrt(loo_deg / loo_count);
    out.leave_one_out_rms_m = std::sqrt(loo_m / loo_count);
  }
}

/// The warnings a person must read.
void warnings(const std::vector<CalibrationPoint>& points, const Calibration& c, const CalibrationOptions& options,
              CalibrationResult& out) {
  std::size_t duplicates = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    duplicates += c.duplicate[i];
    if (!c.outlier[i]) continue;
    out.warnings.push_back("point '" + points[i].id + "' rejected as an outlier: residual " +
                           std::to_string(out.points[i].residual_deg) + " deg against a scatter of " +
                           std::to_string(rad2deg(c.sigma_across)) + " deg across and " +
                           std::to_string(rad2deg(c.sigma_vertical)) + " deg vertical (more than " +
                           std::to_string(options.outlier_threshold) + " robust sigmas)");
  }
  if (duplicates) {
    out.warnings.push_back(std::to_string(duplicates) + " observations repeat another exactly and were not used");
  }
  const std::vector<std::size_t> use = c.inliers();
  if (use.size() == 2) {
    out.warnings.push_back("only 2 points: one degree of freedom left, the sigmas are barely estimated and "
                           "outliers cannot be detected; use 5 or more points spread over the image and azimuth");
  }
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t i : use) mean += c.v[i].body;
  mean.normalize();
  double spread = 0.0;
  for (std::size_t i : use) spread = std::max(spread, rad2deg(angleBetween(c.v[i].body, mean)));
  if (spread < options.narrow_cone_deg) {
    // Rotation about the mean line of sight moves none of the points much.
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(c.fit.normal);
    const Eigen::Vector3d weak = eigen.eigenvectors().col(0);
    int dominant = 0;
    for (int a = 1; a < 3; ++a) {
      if (std::abs(weak[a]) > std::abs(weak[dominant])) dominant = a;
    }
    std::ostringstream w;
    w.precision(3);
    w << "all lines of sight lie within " << spread << " deg of their mean (azimuth "
      << wrapDeg360(rad2deg(std::atan2(mean.x(), mean.y()))) << " deg, elevation " << rad2deg(std::asin(mean.z()))
      << " deg in the INS frame): rotation about that direction is poorly determined, mostly the installation "
      << kAngleNames[dominant] << " (1 sigma " << out.sigma_deg[dominant]
      << " deg); add points at other azimuths and image positions";
    out.warnings.push_back(w.str());
  }
  for (int a = 0; a < 3; ++a) {
    if (out.sigma_deg[a] > 0.1) {
      out.warnings.push_back(std::string("installation ") + kAngleNames[a] + " is poorly determined: 1 sigma " +
                             std::to_string(out.sigma_deg[a]) + " deg");
    }
  }
}

}  // namespace

CalibrationResult calibrateInstallation(const Config& config, const GeoidGrids& grids,
                                        const std::vector<CalibrationPoint>& points, const CalibrationOptions& options) {
  if (points.size() < 2) throw std::invalid_argument("calibration needs at least 2 surveyed points");
  Calibration c;
  const InsHeightModel heights(config, grids.ins);
  for (const auto& p : points) c.v.push_back(calibrationVectors(config, p, heights));
  c.outlier.assign(points.size(), false);
  markDuplicates(c);
  priorNoise(config, points, c);
  for (int round = 0; round < 5; ++round) {
    if (c.inliers().size() < 2) break;
    fitInliers(c);
    if (!rejectOutliers(c, options.outlier_threshold)) break;
  }
  checkDeterminable(c);

  CalibrationResult out;
  out.heading_deg = wrapDeg360(rad2deg(c.fit.angles[0]));
  out.pitch_deg = rad2deg(c.fit.angles[1]);
  out.roll_deg = rad2deg(c.fit.angles[2]);
  out.body_from_pod = Eigen::Quaterniond(installation(c.fit.angles));
  std::vector<std::size_t> all(points.size());
  std::iota(all.begin(), all.end(), 0);
  const auto start = headingPitchRollFromRotation(wahba(c.v, all));
  out.wahba_heading_deg = rad2deg(start.heading_rad);
  out.wahba_pitch_deg = rad2deg(start.pitch_rad);
  out.wahba_roll_deg = rad2deg(start.roll_rad);
  out.used = c.inliers().size();
  // 1σ: the per-component variances re-estimated from the final residuals (2N
  // residuals, 3 parameters: the weighted sum of squares over its degrees of freedom
  // rescales them, never below the sensor noise), times (Jᵀ W J)⁻¹.
  const double dof = 2.0 * out.used - 3.0;
  const double scale = std::max(1.0, dof > 0 ? c.fit.sum_squares / dof : 1.0);
  const Eigen::Matrix3d covariance = scale * c.fit.normal.inverse();
  out.sigma_horizontal_deg = rad2deg(c.sigma_across * std::sqrt(scale));
  out.sigma_vertical_deg = rad2deg(c.sigma_vertical * std::sqrt(scale));
  for (int a = 0; a < 3; ++a) out.sigma_deg[a] = rad2deg(std::sqrt(std::max(0.0, covariance(a, a))));
  residuals(points, c, out);
  warnings(points, c, options, out);
  return out;
}

std::vector<double> locationErrors(const Config& config, const GeoidGrids& grids,
                                   const std::vector<CalibrationPoint>& points) {
  const Geolocator locator(config, grids);
  std::vector<double> errors;
  LocateOptions options;
  options.uncertainty = false;
  options.ground_range = false;
  for (const auto& p : points) {
    Observation o = p.observation;
    if (!o.surface_height_m) o.surface_height_m = p.truth.height_m;
    const Geolocation r = locator.locate(o, options);
    errors.push_back(r.ok() ? geodesicDistance(r.lat_deg, r.lon_deg, p.truth.lat_deg, p.truth.lon_deg) : NAN);
  }
  return errors;
}

std::vector<CurvePoint> residualVersusPoints(const Config& config, const GeoidGrids& grids,
                                             const std::vector<CalibrationPoint>& points,
                                             const std::vector<std::size_t>& sizes, int repeats, std::uint64_t seed) {
  const InsHeightModel heights(config, grids.ins);
  std::vector<CalibrationVectors> v;
  for (const auto& p : points) v.push_back(calibrationVectors(config, p, heights));
  std::mt19937_64 rng(seed);
  std::vector<CurvePoint> curve;
  for (std::size_t n : sizes) {
    if (n < 2 || n >= points.size()) continue;
    std::vector<double> fit_rms, held_rms, held_m;
    for (int r = 0; r < repeats; ++r) {
      std::vector<std::size_t> order(points.size());
      std::iota(order.begin(), order.end(), 0);
      std::shuffle(order.begin(), order.end(), rng);
      const std::vector<std::size_t> subset(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(n));
      const Fit fit = refine(v, subset);
      const Eigen::Matrix3d rot = installation(fit.angles);
      double in = 0, out_deg = 0, out_m = 0;
      for (std::size_t k = 0; k < order.size(); ++k) {
        const double a = angleBetween(rot * v[order[k]].pod, v[order[k]].body);
        if (k < n) {
          in += a * a;
        } else {
          out_deg += a * a;
          out_m += std::pow(a * v[order[k]].range_m, 2);
        }
      }
      const double held = static_cast<double>(order.size() - n);
      fit_rms.push_back(rad2deg(std::sqrt(in / n)));
      held_rms.push_back(rad2deg(std::sqrt(out_deg / held)));
      held_m.push_back(std::sqrt(out_m / held));
    }
    curve.push_back({n, median(fit_rms), median(held_rms), median(held_m)});
  }
  return curve;
}


}  // namespace sea_target_geolocation
