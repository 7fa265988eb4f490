/**
 * @file calibration.h
 * @brief Installation-angle calibration from surveyed points (docs/cli.md): the
 * rotation C_B←P between pod base and INS body that best maps each pixel ray onto
 * the line of sight to its surveyed point.
 */
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

#include "sea_target_geolocation/core/config.h"
#include "sea_target_geolocation/geometry/geolocator.h"
#include "sea_target_geolocation/geometry/surface.h"

namespace sea_target_geolocation {

/// One detection of a surveyed point.
struct CalibrationPoint {
  std::string id;
  Observation observation;
  GeodeticPoint truth;
};

struct CalibrationOptions {
  /// A point whose residual (normalised by the scatter of each component) exceeds this
  /// many robust sigmas (1.4826 × median) of all such residuals is an outlier.
  double outlier_threshold = 3.0;
  double narrow_cone_deg = 5.0;    ///< warn when every line of sight is within this of their mean
};

struct PointResidual {
  std::string id;
  double residual_deg = 0.0;      ///< angle between the fitted pixel ray and the line of sight
  double residual_m = 0.0;        ///< that angle at the point's slant range
  double range_m = 0.0;
  double leave_one_out_deg = 0.0; ///< residual when the point is left out of the fit (0: not computed)
  double leave_one_out_m = 0.0;
  bool outlier = false;
  bool duplicate = false;         ///< repeats an earlier observation exactly: not used
};

struct CalibrationResult {
  double heading_deg = 0.0, pitch_deg = 0.0, roll_deg = 0.0;
  std::array<double, 3> sigma_deg{0, 0, 0};  ///< 1σ of heading, pitch, roll
  Eigen::Quaterniond body_from_pod = Eigen::Quaterniond::Identity();
  double wahba_heading_deg = 0.0, wahba_pitch_deg = 0.0, wahba_roll_deg = 0.0;  ///< closed-form start
  std::vector<PointResidual> points;
  std::size_t used = 0;
  double rms_deg = 0.0, rms_m = 0.0;
  double leave_one_out_rms_deg = 0.0, leave_one_out_rms_m = 0.0;
  /// Scatter of the residuals across (horizontal) and along (vertical) the line of
  /// sight: the INS heading error makes the first larger than the second.
  double sigma_horizontal_deg = 0.0, sigma_vertical_deg = 0.0;
  std::vector<std::string> warnings;
};

/// Unit line of sight to the truth in the body frame and unit pixel ray in the pod
/// base frame, for one point (the two sides of Wahba's problem).
struct CalibrationVectors {
  Eigen::Vector3d body;   ///< C_B←enu · e  (e: platform → truth, ENU)
  Eigen::Vector3d pod;    ///< C_P←C · ray
  Eigen::Vector3d up;     ///< local vertical in the body frame (residuals split on it)
  double range_m = 0.0;
};
/// @p heights converts `msl` INS heights.
CalibrationVectors calibrationVectors(const Config& config, const CalibrationPoint& point, const InsHeightModel& heights);

/**
 * @brief Estimates the installation from N ≥ 2 points: closed-form Wahba (SVD), then
 * Gauss-Newton on the angular residuals with outliers (> threshold × robust sigma)
 * removed and the fit repeated; 1σ from the residual scatter and the normal matrix;
 * leave-one-out prediction errors (of an even sample of 200 points for long logs);
 * warnings for poorly determined axes. Throws
 * std::invalid_argument for fewer than two usable points.
 */
CalibrationResult calibrateInstallation(const Config& config, const GeoidGrids& grids,
                                        const std::vector<CalibrationPoint>& points,
                                        const CalibrationOptions& options = CalibrationOptions());


/// Error of locating each point (at its surveyed height) with the installation of
/// @p config: geodesic distance to the truth, metres.
std::vector<double> locationErrors(const Config& config, const GeoidGrids& grids,
                                   const std::vector<CalibrationPoint>& points);

/// Prediction error on held-out points when calibrating from n of them: for each n,
/// @p repeats random subsets (seeded) are calibrated and the RMS angle between the
/// predicted ray and the line of sight of every point outside the subset is taken.
struct CurvePoint {
  std::size_t n;
  double fit_rms_deg;       ///< median over subsets of the fit residual RMS
  double held_out_rms_deg;  ///< median over subsets of the held-out RMS
  double held_out_rms_m;
};
std::vector<CurvePoint> residualVersusPoints(const Config& config, const GeoidGrids& grids,
                                             const std::vector<CalibrationPoint>& points,
                                             const std::vector<std::size_t>& sizes, int repeats, std::uint64_t seed);


}  // namespace sea_target_geolocation
