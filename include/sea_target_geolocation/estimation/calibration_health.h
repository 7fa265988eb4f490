/**
 * @file calibration_health.h
 * @brief The health check of the calibration at sea (docs/cli.md, "Health check at
 * sea"): the mean NIS of the confirmed tracks' updates over a sliding window. While the installation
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

#include "sea_target_geolocation/estimation/flight_calibration.h"
#include "sea_target_geolocation/estimation/target_tracker.h"

namespace sea_target_geolocation {

/// What the window says.
struct CalibrationHealth {
  std::size_t updates = 0;  ///< confirmed-track updates in the window
  double window_s = 0.0;    ///< the time they span
  double mean_nis = 0.0;    ///< 2 expected
  double limit = 0.0;       ///< the mean NIS beyond which it warns
  bool enough = false;      ///< updates ≥ the minimum: the mean means something
  /// Landmarks in view: the confirmed tracks' rows on a landmark against its known
  /// position, by the row's whole covariance (the correlated part included): their mean
  /// NIS, 2 expected; it sees what the innovations cannot (a bias the tracks absorbed).
  std::size_t landmark_rows = 0;
  double landmark_mean_nis = 0.0;
  bool landmarks_enough = false;  ///< landmark_rows ≥ kMinLandmarkRows
  bool warn = false;        ///< either mean beyond the limit, with enough behind it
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
  /// The landmarks in view (landmarks.csv, as `calibrate --from-flight` reads them).
  void setLandmarks(std::vector<FlightLandmark> landmarks) { landmarks_ = std::move(landmarks); }
  /// The confirmed tracks' rows of one output time (tracks.csv's): a landmark is
  /// compared with the row bound to it (its target_id the row's detector or track id),
  /// else with the only row within kLandmarkReach_m of it (none, or two — a boat passing
  /// the buoy: not compared). Offline and live alike.
  void addRows(const std::vector<TrackState>& rows);
  /// The window ending at the newest update.
  CalibrationHealth health() const;
  /// Forgets the windows (a clock that went back), keeps the landmarks.
  void restart() { window_ = landmark_window_ = NisWindow(); }
  static constexpr double kLandmarkReach_m = 50.0;
  static constexpr std::size_t kMinLandmarkRows = 20;
  /// Fewer updates than this in a window say nothing (a target seen now and then).
  static constexpr std::size_t kMinUpdates = 300;

 private:
  /// NIS values of the last window_s: their sum kept as they come and go.
  struct NisWindow {
    std::deque<std::pair<double, double>> values;  ///< (stamp, NIS)
    double sum = 0.0;
    void add(double stamp, double nis, double window_s);
    double mean() const { return values.empty() ? 0.0 : sum / static_cast<double>(values.size()); }
  };
  double window_s_, limit_;
  NisWindow window_;           ///< the confirmed tracks' innovations
  std::vector<FlightLandmark> landmarks_;
  NisWindow landmark_window_;  ///< track rows against landmarks
};

}  // namespace sea_target_geolocation
