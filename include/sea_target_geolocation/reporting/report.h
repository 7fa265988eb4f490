/**
 * @file report.h
 * @brief The report of a `process` run (report.md, report.json): counts per status,
 * error percentiles per target and by range, the streams' repairs and refusals, why
 * detections were not located, the filter's consistency.
 */
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "sea_target_geolocation/core/distribution.h"
#include "sea_target_geolocation/reporting/coverage.h"
#include "sea_target_geolocation/reporting/outcome.h"
#include "sea_target_geolocation/reporting/track_log.h"

namespace sea_target_geolocation {

/// Statistics for the report: counts per status, error percentiles, error vs range.
class ProcessReport {
 public:
  ProcessReport() = default;
  // Movable, not copyable: it keeps a pointer into its own map.
  ProcessReport(ProcessReport&&) = default;
  ProcessReport& operator=(ProcessReport&&) = default;
  ProcessReport(const ProcessReport&) = delete;
  ProcessReport& operator=(const ProcessReport&) = delete;
  void add(const DetectionOutcome& outcome);
  /// Lists these targets even if they were never detected.
  void addTargets(const std::vector<std::int64_t>& ids);
  void setStreams(const RecordedStreams& streams, const RunSummary& run);
  /// What the inputs' patterns say may be a wrong unit (unit_checks.h): first in the report.
  void setWarnings(std::vector<std::string> warnings) { warnings_ = std::move(warnings); }
  /// The report texts.
  std::string markdown(const std::string& title, const std::string& inputs);
  std::string json(const std::string& inputs);
  std::uint64_t total() const;
  std::uint64_t count(Status status) const { return overall_.counts[statusIndex(status)]; }

  struct Group {
    StatusCounts counts{};
    Distribution errors_m;
    Distribution rel_errors;
    std::uint64_t inside_cep95 = 0; ///< errors within the reported 95 % circle
  };
  /// Errors of the overall group by ground range to the truth, in six bins to > 10 km.
  struct RangeBin {
    double from_m, to_m;
    const char* label;
    Distribution errors_m, rel_errors;
  };
  /// Every detection's group. Its error distributions are the union of the targets'
  /// (formed here, when asked after new errors, rather than added to twice per detection).
  const Group& overall() const;
  const std::vector<RangeBin>& rangeBins() const { return bins_; }
  /// The filter's consistency and, when known, the errors without it (side by side).
  void setFilter(const FilterConfig& config, const NisStatistics& nis, const Group* unfiltered);
  const std::map<std::int64_t, Group>& perTarget() const { return targets_; }
  /// Targets with a group of their own; the detections of further ids are pooled under
  /// kOtherTargets (a detector that gives every detection a new id).
  static constexpr std::size_t kMaxTargets = 1000;
  static constexpr std::int64_t kOtherTargets = std::numeric_limits<std::int64_t>::min();
  /// The run's tracks (kept by the caller; null when tracking is off).
  void setTracks(const TrackLog* tracks) { tracks_ = tracks; }
  /// The area searched (kept by the caller; null when coverage is off): a section of
  /// report.md after the Targets, and report.json's `coverage`.
  void setCoverage(const CoverageAccumulator* coverage) { coverage_ = coverage; }
  /// The atmosphere the rays were cast through (atmosphere.refraction_k and its σ).
  void setAtmosphere(double refraction_k, double sigma_k) {
    refraction_k_ = refraction_k;
    sigma_k_ = sigma_k;
  }

  /// The detections with a laser range: the sea height each implies against the
  /// configured surface (docs/frames.md "Laser range"), a check of the surface and of k.
  struct LaserRanges {
    std::uint64_t ranged = 0;
    std::uint64_t above = 0, below = 0;  ///< disagreeing beyond 3σ, ending above / below the sea
    std::uint64_t without_sea = 0;       ///< the line of sight met no sea: the range alone
    double sum_height_m = 0.0;           ///< of the implied sea heights (their mean: a bias of the surface or k)
    double sum_normalised_squares = 0.0; ///< of (height / σ)²: mean 1 when the surface and k hold
    Distribution abs_height_m;
  };
  const LaserRanges& laserRanges() const { return ranges_; }

 private:
  void appendJsonRangeBins(std::string& j) const;
  void appendJsonStreams(std::string& j) const;
  void appendStreamsMarkdown(std::ostream& md) const;
  void appendPerTargetMarkdown(std::ostream& md);  ///< per target, and error vs range
  void appendFilterMarkdown(std::ostream& md);     ///< the filter's consistency and effect
  void appendRangeMarkdown(std::ostream& md) const;  ///< the atmosphere and the laser ranges
  void appendRangeJson(std::string& j) const;
  void appendCoverageMarkdown(std::ostream& md) const;
  void appendCoverageJson(std::string& j) const;

  mutable Group overall_;
  mutable bool overall_errors_stale_ = false;  ///< errors added since overall_'s were formed
  std::map<std::int64_t, Group> targets_;
  Group* last_target_ = nullptr;  ///< targets_[last_id_]
  std::int64_t last_id_ = 0;
  std::vector<RangeBin> bins_{{0, 1000, "0–1 km", {}, {}},      {1000, 2000, "1–2 km", {}, {}},
                              {2000, 3000, "2–3 km", {}, {}},   {3000, 5000, "3–5 km", {}, {}},
                              {5000, 10000, "5–10 km", {}, {}}, {10000, 1e12, "> 10 km", {}, {}}};
  const TrackLog* tracks_ = nullptr;
  const CoverageAccumulator* coverage_ = nullptr;
  double refraction_k_ = 0.0, sigma_k_ = 0.0;
  LaserRanges ranges_;
  bool filtered_ = false;
  FilterConfig filter_;
  NisStatistics nis_;
  std::optional<Group> unfiltered_;
  /// "STATUS: reason" → count; reasons without the values that caused them, so this
  /// stays small (and at most kMaxReasons, the rest counted together).
  std::map<std::string, std::uint64_t> reasons_;
  static constexpr std::size_t kMaxReasons = 64;
  std::size_t ins_samples_ = 0, pod_samples_ = 0;
  StreamRejections rejected_ins_, rejected_pod_;
  std::string selection_;
  InputDamage damage_;
  StreamRepairs ins_repairs_, pod_repairs_;
  std::string image_times_;  ///< what the image-time checks found (empty: nothing)
  std::vector<std::string> warnings_;
  std::vector<std::string> notes_;  ///< the pose streams' reading notes
  std::optional<ClockJump> ins_jump_, pod_jump_;
};

}  // namespace sea_target_geolocation
