/**
 * @file calibration_health.h
 * @brief The health check of the calibration at sea (docs/calibration.md): the mean
 * NIS of the confirmed tracks' updates over a sliding window. While the installation
 * and the latencies are what the configuration says, each update's NIS is χ²₂ (mean
 * 2); after a remount or a latency change the detections of a still target move as
 * the geometry turns, which the tracks cannot follow, and the mean grows.
 */
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "sea_target_geolocation/estimation/target_tracker.h"

namespace sea_target_geolocation {

/// What the window says.
struct CalibrationHealth {
  std::size_t updates = 0;  ///< confirmed-track updates in the window
  double window_s = 0.0;    ///< the time they span
  double mean_nis = 0.0;    ///< 2 expected
  double limit = 0.0;       ///< the mean NIS beyond which it warns
  bool enough = false;      ///< updates ≥ the minimum: the mean means something
  bool warn = false;        ///< enough, and the mean beyond the limit
  /// "NIS 7.3 over 60 s, expected 2 (limit 2.5; 4210 track updates)", for people.
  std::string describe() const;
};

class CalibrationMonitor {
 public:
  /// A window of @p window_s, warning beyond a mean NIS of @p limit (tracking.health_*).
  CalibrationMonitor(double window_s, double limit) : window_s_(window_s), limit_(limit) {}
  /// An update of a confirmed track at @p stamp (its image time), its innovation
  /// whitened (FedTrack::whitened_innovation).
  void add(double stamp, const Eigen::Vector2d& whitened);
  /// What an image did (TargetTracker::addImage at @p stamp): the updates of tracks that
  /// were confirmed before it (a new track's first innovations say nothing of the
  /// calibration). Offline (TrackLog) and live (the Tracker job) alike.
  void add(double stamp, const std::vector<FedTrack>& fed);
  /// The window ending at the newest update.
  CalibrationHealth health() const;
  /// Fewer updates than this in a window say nothing (a target seen now and then).
  static constexpr std::size_t kMinUpdates = 300;

 private:
  struct Update {
    double stamp;
    double nis;
  };
  double window_s_, limit_;
  std::deque<Update> window_;
  double nis_sum_ = 0.0;
};

}  // namespace sea_target_geolocation
