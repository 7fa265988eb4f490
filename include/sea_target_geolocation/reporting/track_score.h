/**
 * @file track_score.h
 * @brief How well the confirmed tracks answer "how many targets, and where is each" against
 * truth (docs/tracking.md, "Scoring"): GOSPA per output time (Rahmathullah, García-Fernández
 * and Svensson 2017, with c = 50 m, p = 2, α = 2) and its localisation, missed and false
 * parts, id switches per target, false-track seconds and the time from a target's first
 * detection to its first detection that fed a confirmed track. The truth set at a time is the targets in view: those
 * detected (and located) within the output interval before it.
 */
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "sea_target_geolocation/core/distribution.h"
#include "sea_target_geolocation/estimation/target_tracker.h"
#include "sea_target_geolocation/io/truth.h"

namespace sea_target_geolocation {

/// GOSPA of one time. The parts are the p-th-power terms (as Stone Soup reports them):
/// localisation + missed + false = distance^p.
struct Gospa {
  double distance_m = 0.0;
  double localisation_m2 = 0.0;
  double missed_m2 = 0.0;
  double false_m2 = 0.0;
  std::vector<int> truth_of;  ///< per estimate, the truth it is assigned to, or −1
};

constexpr double kGospaCutoff_m = 50.0;
constexpr double kGospaOrder = 2.0;

/// GOSPA (α = 2) between estimates and truths given as east/north metres on one plane.
Gospa gospa(const std::vector<Eigen::Vector2d>& estimates, const std::vector<Eigen::Vector2d>& truths,
            double cutoff_m = kGospaCutoff_m, double order = kGospaOrder);

/// The score of a run, fed by TrackLog with the rows and the located detections.
class TrackScore {
 public:
  TrackScore(const TruthTable& truth, double interval_s) : truth_(truth), interval_s_(interval_s) {}
  /// A located detection of truth target @p object (nothing: clutter) at @p stamp.
  void seen(std::optional<std::int64_t> object, double stamp);
  /// A located detection of truth target @p object fed a confirmed track at @p stamp.
  void tracked(std::optional<std::int64_t> object, double stamp);
  /// A track row at an output time (rows come in time order).
  void row(const TrackState& state);
  /// Scores every output time up to @p now: call once the rows up to @p now are given and
  /// before the detections at @p now are seen.
  void advance(double now);

  Distribution distance_m;           ///< GOSPA per output time
  double localisation_m2 = 0.0, missed_m2 = 0.0, false_m2 = 0.0;  ///< summed over the times
  std::uint64_t times = 0;
  std::uint64_t id_switches = 0;     ///< a target's assigned track changed
  double false_track_s = 0.0;        ///< confirmed tracks assigned to no target in view, × interval
  Distribution time_to_track_s;      ///< per target, first detection → first that fed a confirmed track
  std::size_t targets() const { return first_seen_.size(); }
  std::uint64_t targetsNeverTracked() const;
  double meanDistance() const { return times ? distance_sum_ / static_cast<double>(times) : 0.0; }

 private:
  void score(double stamp);
  std::optional<double> next_time_;
  const TruthTable& truth_;
  double interval_s_;
  std::vector<TrackState> rows_;     ///< of the time being gathered
  std::map<std::int64_t, double> first_seen_, last_seen_;
  std::map<std::int64_t, std::int64_t> track_of_;  ///< each target's latest assigned track
  std::map<std::int64_t, double> first_tracked_;
  double distance_sum_ = 0.0;
};

}  // namespace sea_target_geolocation
