/**
 * @file flight_calibration.h
 * @brief Calibration from the flight itself (docs/cli.md, "calibrate --from-flight"):
 * the INS and pod stream latencies and the installation angles, estimated jointly from
 * detections of targets that are still or drift slowly — each target's position and
 * drift a nuisance parameter — with each term's σ and correlations, and which terms the
 * flight does not determine (and the manoeuvre that would).
 */
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "sea_target_geolocation/core/config.h"
#include "sea_target_geolocation/core/streams.h"
#include "sea_target_geolocation/geometry/surface.h"

namespace sea_target_geolocation {

/// The terms estimated, in this order: time_matching.ins_offset_s, pod_offset_s (s),
/// install.heading_deg, pitch_deg, roll_deg (°).
enum FlightTerm : int { kTermInsOffset, kTermPodOffset, kTermInstallHeading, kTermInstallPitch, kTermInstallRoll, kFlightTerms };
const char* flightTermName(int term);

struct FlightCalibrationOptions {
  std::size_t min_detections_per_target = 30;  ///< a target seen fewer times is not used
  double outlier_sigmas = 4.0;                 ///< of the robust scale of the normalised residuals
  /// A term is determined when its σ is at most this (latencies s, angles °) and it is
  /// not correlated beyond max_correlation with another.
  double max_sigma_offset_s = 0.005;
  double max_sigma_angle_deg = 0.03;
  double max_correlation = 0.98;
};

/// How a target's detections scatter about its fitted drift, before and after.
struct FlightTargetFit {
  std::int64_t id = 0;
  std::size_t detections = 0;
  double rms_before_m = 0.0, rms_after_m = 0.0;
};

/// Residual RMS (m) in bins of a quantity, before and after.
struct FlightResidualBin {
  double from = 0.0, to = 0.0;
  std::size_t count = 0;
  double rms_before_m = 0.0, rms_after_m = 0.0;
};

struct FlightCalibration {
  std::array<double, kFlightTerms> value{};  ///< the configuration's values, estimated
  std::array<double, kFlightTerms> start{};  ///< as configured
  std::array<double, kFlightTerms> sigma{};
  Eigen::Matrix<double, kFlightTerms, kFlightTerms> correlation = Eigen::Matrix<double, kFlightTerms, kFlightTerms>::Identity();
  std::array<bool, kFlightTerms> determined{};
  std::array<std::string, kFlightTerms> why_not;  ///< the reason and the manoeuvre, when not determined
  std::size_t detections_used = 0, outliers = 0, without_pose = 0, without_id = 0;
  std::vector<FlightTargetFit> targets;
  std::vector<FlightResidualBin> by_pod_rate_dps, by_azimuth_deg;
  double normalised_rms = 0.0;  ///< √(mean rᵀWr / 2) after: 1 when the weights are right
  bool allDetermined() const;
};

/**
 * @brief Estimates the terms from @p detections (ids from the detector: each id one
 * target) of @p streams with @p config as the start: Gauss-Newton on every detection's
 * position (the white part of its covariance as weight) against its target's
 * position + drift × time, outliers beyond outlier_sigmas removed and counted; σ from
 * the information matrix, scaled by the residuals' scatter when that is larger.
 * Throws std::invalid_argument naming what is missing: no target seen long enough,
 * detections without ids or poses.
 */
FlightCalibration calibrateFromFlight(const Config& config, const GeoidGrids& grids, const RecordedStreams& streams,
                                      const std::vector<Detection>& detections,
                                      const FlightCalibrationOptions& options = FlightCalibrationOptions());

/// @p config with the determined terms of @p c applied.
Config withFlightCalibration(Config config, const FlightCalibration& c);

}  // namespace sea_target_geolocation
