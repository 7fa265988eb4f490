/**
 * @file track_log.h
 * @brief The tracks of a `process` run: every located detection, put in time order
 * (TimeOrderWindow, tracking.reorder_s, as live) and run through one TargetTracker an
 * image at a time; the rows of tracks.csv, each target's latest state, the track each
 * detection fed (results.csv's track_id), and with truth the tracks' errors beside those
 * of single detections and of a plain average of them. Memory: the rows (one per target
 * per output interval) and the detections of reorder_s, not all the detections.
 */
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <deque>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "sea_target_geolocation/core/distribution.h"
#include "sea_target_geolocation/reporting/outcome.h"
#include "sea_target_geolocation/estimation/calibration_health.h"
#include "sea_target_geolocation/estimation/target_tracker.h"
#include "sea_target_geolocation/io/truth.h"
#include "sea_target_geolocation/reporting/track_score.h"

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
  struct Row;
  /// Takes each row as it is made, in time order (tracks.csv, tracks.nmea stream them).
  using RowSink = std::function<void(const Row&)>;
  /// With @p truth (kept by the caller, may be null) the rows get their errors.
  TrackLog(const TrackingConfig& config, const TruthTable* truth, RowSink sink = nullptr);
  /// Takes a detection's outcome (the located ones are tracked); @p seq numbers it for
  /// the track id sink.
  void add(const DetectionOutcome& outcome, std::uint64_t seq = 0);
  /// `position` association: told, for each located detection add() took, once it is
  /// known, the id of the (confirmed) track it fed, or nothing (none, or one never
  /// confirmed). Every seq is told exactly once by the end of finish().
  using TrackIdSink = std::function<void(std::uint64_t seq, std::optional<std::int64_t> track_id)>;
  void setTrackIdSink(TrackIdSink sink) { id_sink_ = std::move(sink); }
  const AssociationCounts& associationCounts() const { return tracker_.associationCounts(); }
  /// With truth, `position` association and rows at an interval: the tracking score.
  const TrackScore* score() const { return score_ ? &*score_ : nullptr; }
  /// The calibration's health check over the run (calibration_health.h), once a second
  /// of image time: the window's figures, the first warning, the worst window.
  struct HealthLog {
    std::vector<std::pair<double, CalibrationHealth>> seconds;  ///< (image time, the window ending there)
    std::optional<double> first_warning;
    std::size_t warnings = 0;  ///< seconds whose window warned
    CalibrationHealth worst;   ///< the window furthest beyond its limits (or the last)
  };
  const HealthLog& health() const { return health_; }
  /// Landmarks in view for the health check (CalibrationMonitor::setLandmarks).
  void setLandmarks(std::vector<FlightLandmark> landmarks) { monitor_.setLandmarks(std::move(landmarks)); }
  const CalibrationMonitor& monitor() const { return monitor_; }
  const TrackingConfig& config() const { return config_; }
  /// After the last add(): the detections still waiting, the last rows.
  void finish();

  struct Row {
    TrackState state;
    std::optional<TrackTruthError> truth;
    /// Where the platform was at the track's latest detection (for NMEA TTM's
    /// distance and bearing from own ship).
    GeodeticPoint platform;
  };
  /// Each target's state at its latest detection (also of tracks dropped since), for at
  /// most kMaxTargets targets (the first seen: a detector that gives every detection a
  /// new id must not make memory grow with them; their rows still reach the sink).
  const std::map<std::int64_t, TrackState>& latest() const { return latest_; }
  static constexpr std::size_t kMaxTargets = 1000;
  /// Confirmed tracks of targets beyond kMaxTargets (their rows reached the sink only).
  std::uint64_t tracksBeyondLimit() const { return beyond_limit_; }
  /// The rows' positions per target (stamp, lat, lon), for the maps and GPX tracks.
  const std::map<std::int64_t, std::vector<std::array<double, 3>>>& points() const { return points_; }
  /// Tracks dropped before they were confirmed, and their detections (tracking.confirm_*).
  std::uint64_t unconfirmedTracks() const { return tracker_.unconfirmedTracks(); }
  std::uint64_t unconfirmedDetections() const { return tracker_.unconfirmedDetections(); }
  std::uint64_t rowCount() const { return row_count_; }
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
  /// tracks.csv (docs/formats.md): its header line, and each row's line.
  std::string csvHeader() const;
  void appendCsv(std::string& out, const Row& row) const;

 private:
  struct Located {
    std::uint64_t seq = 0;
    std::optional<std::int64_t> object;  ///< with truth: the truth target it is
    TrackMeasurement m;
    Eigen::Vector3d ecef;  ///< the located point (the locator's, as compareWithTruth uses it)
    std::optional<double> error_m;
    GeodeticPoint platform;
  };
  std::optional<TrackTruthError> evaluate(const TrackState& state, const TruthTable& truth) const;
  void account(const TrackTruthError& error);
  /// A located detection in time order: gathered into its image.
  void take(Located l);
  /// The gathered image through the tracker, then each detection's bookkeeping.
  void trackImage();
  void bookkeep(const Located& l, const FedTrack& fed);
  void emit(const TrackState& s);
  /// What the tracker says of its tracks' keys and ids, for the per-target detail.
  void onConfirmed(std::int64_t key, std::int64_t id);
  void onMerged(std::int64_t from, std::int64_t into);
  /// The seqs waiting for @p track's fate get @p id.
  void resolve(std::int64_t track, std::optional<std::int64_t> id);
  /// Whether the target has (or may be given) per-target detail.
  bool detailed(std::int64_t id);

  TrackingConfig config_;
  const TruthTable* truth_;
  TargetTracker tracker_;
  TimeOrderWindow<Located> window_;
  std::optional<double> last_stamp_;
  std::vector<Located> image_;  ///< the detections of the image being gathered
  RowSink sink_;
  TrackIdSink id_sink_;
  /// `position`: the seqs of detections that fed a track not yet confirmed, by its key.
  std::map<std::int64_t, std::vector<std::uint64_t>> waiting_ids_;
  std::map<std::int64_t, std::int64_t> objects_;  ///< the truth target of each target's latest detection
  std::uint64_t row_count_ = 0, beyond_limit_ = 0;
  std::set<std::int64_t> detailed_;  ///< the targets with detail, at most kMaxTargets
  std::map<std::int64_t, std::vector<std::array<double, 3>>> points_;
  std::map<std::int64_t, TrackState> latest_;
  std::map<std::int64_t, TargetTruth> target_truth_;
  std::map<std::int64_t, GeodeticPoint> platform_;
  GeodeticPoint last_platform_;  ///< at the latest detection tracked (for targets without detail)
  std::set<std::int64_t> lost_;
  /// Per target: Σ ECEF of its detections so far and their count (the plain average).
  std::map<std::int64_t, std::pair<Eigen::Vector3d, std::uint64_t>> sums_;
  TrackAccuracy accuracy_;
  std::optional<TrackScore> score_;
  CalibrationMonitor monitor_{config_.health_window_s, config_.health_nis_limit};
  std::vector<TrackState> rows_now_;  ///< the rows of the latest output time, for the landmarks
  HealthLog health_;
  /// Feeds the monitor with the updates of confirmed tracks in @p fed; checks once a second.
  void checkHealth(double stamp, const std::vector<FedTrack>& fed);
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
/// When association assumed more false alarms than tracking.clutter_per_image because
/// the detections showed more (clutter_estimate.h): how many, and what to do.
std::optional<std::string> clutterSeenWarning(const TrackLog& tracks);

}  // namespace sea_target_geolocation
