/**
 * @file track_log.h
 * @brief The tracks of a `process` run: every located detection, put in time order
 * (TimeOrderWindow, tracking.reorder_s, as live) and run through one TargetTracker as
 * it comes; the rows of tracks.csv, each target's latest state, and with truth the
 * tracks' errors beside those of single detections and of a plain average of them.
 * Memory: the rows (one per target per output interval), not the detections.
 */
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "sea_target_geolocation/distribution.h"
#include "sea_target_geolocation/pipeline.h"
#include "sea_target_geolocation/target_tracker.h"
#include "sea_target_geolocation/truth.h"

namespace sea_target_geolocation {

/// A track row against truth.
struct TrackTruthError {
  double age_s = 0.0;            ///< since the track's first detection
  double error_m = 0.0;          ///< geodesic distance track → truth
  double vel_error_mps = 0.0;    ///< |track drift − truth drift|
  double nees = 0.0;             ///< normalised position error squared (χ²₂: mean 2)
  double average_error_m = 0.0;  ///< the plain average of the detections so far → truth
};

/// The tracks' accuracy over a run (the report's "Tracks against truth").
struct TrackAccuracy {
  /// Track, plain-average and single-frame errors from each age on (10, 30, 120 s).
  struct ByAge {
    double from_s;
    Distribution track_m, average_m;
  };
  std::vector<ByAge> by_age{{10, {}, {}}, {30, {}, {}}, {120, {}, {}}};
  Distribution single_frame_m;
  static constexpr double kVelocityAge_s = 60.0;
  double vel_sq_sum = 0.0;        ///< Σ squared drift errors of rows kVelocityAge_s or older
  std::uint64_t vel_rows = 0;
  double nees_sum = 0.0;
  std::uint64_t rows = 0, inside95 = 0;
  double velocityRms() const;
  double meanNees() const { return rows ? nees_sum / rows : 0.0; }
  double coverage95() const { return rows ? static_cast<double>(inside95) / rows : 0.0; }
};

class TrackLog {
 public:
  /// With @p truth (kept by the caller, may be null) the rows get their errors.
  TrackLog(const TrackingConfig& config, const TruthTable* truth);
  /// Takes a detection's outcome (the located ones are tracked).
  void add(const DetectionOutcome& outcome);
  /// After the last add(): the detections still waiting, the last rows.
  void finish();

  struct Row {
    TrackState state;
    std::optional<TrackTruthError> truth;
    /// Where the platform was at the track's latest detection (for NMEA TTM's
    /// distance and bearing from own ship).
    GeodeticPoint platform;
  };
  const std::deque<Row>& rows() const { return rows_; }
  /// Each target's state at its latest detection (also of tracks dropped since).
  const std::map<std::int64_t, TrackState>& latest() const { return latest_; }
  /// Where the platform was at each target's latest detection.
  const std::map<std::int64_t, GeodeticPoint>& platformAtLatest() const { return platform_; }
  /// Whether the track of a target was dropped (silent for delete_after_s) before the end.
  bool lost(std::int64_t target_id) const { return lost_.count(target_id) != 0; }
  /// With truth: the latest state's error, and the target's single-frame errors.
  struct TargetTruth {
    std::optional<TrackTruthError> latest;
    Distribution single_frame_m;
  };
  const std::map<std::int64_t, TargetTruth>& targetTruth() const { return target_truth_; }
  const TrackAccuracy& accuracy() const { return accuracy_; }
  /// Located detections that came more than reorder_s out of time order (not used).
  std::uint64_t late() const { return tracker_.late(); }
  /// tracks.csv (SPEC §10), with error columns when there was truth.
  std::string csv() const;

 private:
  struct Located {
    TrackMeasurement m;
    Eigen::Vector3d ecef;  ///< the located point (the locator's, as compareWithTruth uses it)
    std::optional<double> error_m;
    GeodeticPoint platform;
  };
  std::optional<TrackTruthError> evaluate(const TrackState& state, const TruthTable& truth) const;
  void account(const TrackTruthError& error);
  void track(const Located& l);
  void emit(const TrackState& s);

  TrackingConfig config_;
  const TruthTable* truth_;
  TargetTracker tracker_;
  TimeOrderWindow<Located> window_;
  std::optional<double> last_stamp_;
  std::deque<Row> rows_;  ///< (a deque: grows without copying what it holds)
  std::map<std::int64_t, TrackState> latest_;
  std::map<std::int64_t, TargetTruth> target_truth_;
  std::map<std::int64_t, GeodeticPoint> platform_;
  std::set<std::int64_t> lost_;
  /// Per target: Σ ECEF of its detections so far and their count (the plain average).
  std::map<std::int64_t, std::pair<Eigen::Vector3d, std::uint64_t>> sums_;
  TrackAccuracy accuracy_;
};

/// The report's "Targets" section: where each target is at its latest detection
/// (degrees and degrees-decimal-minutes), when, its drift and CEP95; with truth also
/// the errors. @p enabled false says tracking was off.
std::string targetsMarkdown(const TrackLog* tracks, bool enabled);
/// "Tracks against truth": track, plain-average and single-detection p95 by track age,
/// drift RMS, the 95 % ellipse's coverage and the NEES. Empty without truth.
std::string trackAccuracyMarkdown(const TrackLog& tracks);
/// The same two as the report's JSON "tracks" object.
void appendTracksJson(std::string& out, const TrackLog* tracks, bool enabled);

}  // namespace sea_target_geolocation
