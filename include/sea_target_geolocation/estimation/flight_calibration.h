/**
 * @file flight_calibration.h
 * @brief Calibration from the flight itself (docs/cli.md, "calibrate --from-flight"):
 * the INS and pod stream latencies and the installation angles, estimated jointly from detections of
 * targets that are still or drift slowly — each target's position and drift a nuisance
 * parameter, or known when it is a landmark — with each term's σ and correlations, and
 * which terms the flight does not determine (and the manoeuvre that would).
 */
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sea_target_geolocation/core/config.h"
#include "sea_target_geolocation/core/streams.h"
#include "sea_target_geolocation/geometry/geodesy.h"
#include "sea_target_geolocation/geometry/surface.h"

namespace sea_target_geolocation {

/// The terms estimated, in this order: time_matching.ins_offset_s, pod_offset_s (s),
/// install.heading_deg, pitch_deg, roll_deg (°).
enum FlightTerm : int { kTermInsOffset, kTermPodOffset, kTermInstallHeading, kTermInstallPitch, kTermInstallRoll, kFlightTerms };
/// The configuration key of @p term ("time_matching.ins_offset_s", …).
const char* flightTermName(int term);
/// Its unit ("s" or "°").
const char* flightTermUnit(int term);

/// A point whose position is known: a buoy, a lighthouse, a pier, or a vessel that
/// reports where it is (AIS): then several rows, each with its time.
struct FlightLandmark {
  std::string id;
  /// Where it is; one row for a still landmark, rows in time order for a moving one.
  struct Fix {
    std::optional<double> stamp;  ///< seconds since the epoch; none for a still landmark
    double lat_deg = 0.0, lon_deg = 0.0, height_m = 0.0;
  };
  std::vector<Fix> fixes;
  /// The detector id (or track id) that sees it; none: the nearest target in its gate.
  std::optional<std::int64_t> target_id;
};

/// Where @p landmark is at @p stamp: linear between its fixes, held beyond its ends.
GeodeticPoint landmarkPosition(const FlightLandmark& landmark, double stamp);

struct FlightCalibrationOptions {
  std::size_t min_detections_per_target = 30;  ///< a target seen fewer times is not used
  double outlier_sigmas = 4.0;                 ///< of the robust scale of the normalised residuals
  /// A term is determined when its σ is at most this (latencies s, angles °) and it is
  /// not correlated beyond max_correlation with another.
  double max_sigma_offset_s = 0.002;
  double max_sigma_angle_deg = 0.01;
  double max_correlation = 0.98;
  /// A target drifting faster than this (m/s, its detections' fitted drift) is left out:
  /// a boat under way turns and speeds up, and its course would be taken for a latency.
  double max_drift_mps = 3.0;
  /// A landmark without target_id is the target nearest to it within this (m), when no
  /// other is within twice that target's distance. In metres, not σ: the configured σ
  /// are what is being checked (a 0.3° installation error is 8 m at 1.5 km).
  double landmark_gate_m = 50.0;
};

/// How a target's detections scatter about its fitted drift, before and after.
struct FlightTargetFit {
  std::int64_t id = 0;
  std::string landmark;  ///< the landmark it is, when it is one
  std::size_t detections = 0;
  double rms_before_m = 0.0, rms_after_m = 0.0;
  double drift_east_mps = 0.0, drift_north_mps = 0.0;
  /// √(rᵀWr / 2n) after: 1 when the detections scatter as their σ say about one drift.
  double normalised_rms = 0.0;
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
  /// The smallest and largest eigenvalue of the terms' information (each term scaled by
  /// its determination limit): their ratio is the condition the report gives.
  double information_min = 0.0, information_max = 0.0;
  std::size_t detections = 0, detections_used = 0, outliers = 0, without_pose = 0, without_id = 0;
  std::size_t targets_too_short = 0, targets_too_fast = 0;  ///< targets left out, and why
  /// Targets left out because their detections do not scatter about one drift as their
  /// σ say (1.5 times more, and than the median target): two targets in one track, or
  /// a boat that turned.
  std::size_t targets_mixed = 0;
  /// Detections left out because a stream's motion changed abruptly at their time (a
  /// slew's start or stop: its smoothed rate is not its motion there).
  std::size_t during_abrupt_motion = 0;
  std::vector<FlightTargetFit> targets;
  std::vector<std::string> landmarks_unseen;  ///< landmarks no target matched
  std::vector<FlightResidualBin> by_angular_rate_dps, by_azimuth_deg;
  double normalised_rms = 0.0;  ///< √(rᵀWr / dof) after: 1 when the weights are right
  bool allDetermined() const;
  bool anyDetermined() const;
};

/**
 * @brief Estimates the terms from @p detections (each detector id one target) of
 * @p streams with @p config as the start: Gauss-Newton on every detection's position on
 * the sea (the part of its covariance that changes from image to image as its weight)
 * against its target's position + drift × time, or a landmark's known position;
 * outliers beyond outlier_sigmas of the robust scale removed and counted; σ from the
 * information matrix, scaled by the residuals' scatter when that is larger.
 * Throws std::invalid_argument naming what is missing: no detections, no ids, no
 * target seen long enough, every target moving fast, detections without poses.
 */
FlightCalibration calibrateFromFlight(const Config& config, const GeoidGrids& grids, const RecordedStreams& streams,
                                      const std::vector<Detection>& detections,
                                      const std::vector<FlightLandmark>& landmarks = {},
                                      const FlightCalibrationOptions& options = FlightCalibrationOptions());

/// @p config with the determined terms of @p c applied (installation σ from it too).
Config withFlightCalibration(Config config, const FlightCalibration& c);

}  // namespace sea_target_geolocation
