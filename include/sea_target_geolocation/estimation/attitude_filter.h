/**
 * @file attitude_filter.h
 * @brief The seed's adaptive Kalman filter on the line-of-sight attitude, done right
 * (docs/cli.md): heading, pitch and roll of the camera frame in ENU, each axis its own
 * filter, innovations wrapped to (−180°, 180°], Sage-Husa estimates of R and Q from
 * squared innovations over a sliding window, both kept positive and bounded; a
 * random-walk model (the seed's) or a constant-rate model for a slewing pod.
 */
#pragma once

#include <array>
#include <deque>
#include <string>
#include <vector>

#include "sea_target_geolocation/core/config.h"
#include "sea_target_geolocation/geometry/line_of_sight.h"
#include "sea_target_geolocation/geometry/rotations.h"

namespace sea_target_geolocation {

/// Consistency of the filter: normalised innovation squared per axis (χ² with 1
/// degree of freedom when the filter is consistent).
struct NisStatistics {
  std::size_t count = 0;
  double mean = 0.0;            ///< ideally 1
  double inside_95 = 0.0;       ///< fraction below 3.841; ideally 0.95
};

class AttitudeFilter {
 public:
  explicit AttitudeFilter(const FilterConfig& config);

  /// Feeds one measurement at @p stamp (seconds, increasing) and returns the filtered
  /// attitude. A stamp that does not increase, or a gap longer than
  /// config.reset_gap_s, restarts the filter from this measurement.
  LosAttitude update(double stamp, const LosAttitude& measured);

  /// The filtered attitude at @p stamp ≥ the last update (prediction, no update).
  LosAttitude predict(double stamp) const;

  /// Current 1σ of each axis (degrees) and the adaptive noise estimates.
  std::array<double, 3> sigmaDeg() const;
  std::array<double, 3> measurementSigmaDeg() const;  ///< √R̂
  std::array<double, 3> processSigmaDeg() const;      ///< √Q̂ per second
  const NisStatistics& nis() const { return nis_; }
  bool initialised() const { return initialised_; }

 private:
  struct Axis {
    double angle = 0.0, rate = 0.0;           // state
    double p00 = 0.0, p01 = 0.0, p11 = 0.0;   // covariance (angle, rate)
    double r = 0.0, q = 0.0;                  // measurement variance, process spectral density
    std::deque<double> innovations, predicted_variances;  // window of ν² and H P⁻ Hᵀ
  };
  void start(double stamp, const LosAttitude& measured);
  void step(Axis& a, double measured, double dt, bool wrap);

  FilterConfig config_;
  std::array<Axis, 3> axes_;
  double last_stamp_ = 0.0;
  bool initialised_ = false;
  NisStatistics nis_;
  double nis_sum_ = 0.0;
  std::size_t nis_inside_ = 0;
};

/// A filtered attitude series (for filter.csv): time stamps, attitudes and the raw
/// attitudes measured at the same times.
struct FilteredAttitudes {
  std::vector<double> stamps;
  std::vector<LosAttitude> attitudes;
  std::vector<LosAttitude> measured;
};

}  // namespace sea_target_geolocation
