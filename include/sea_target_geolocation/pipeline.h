/**
 * @file pipeline.h
 * @brief The offline pipeline of `seageo process`: time matching, geolocation and the
 * comparison with truth for every recorded detection, then the report and maps.
 */
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sea_target_geolocation/attitude_filter.h"
#include "sea_target_geolocation/distribution.h"
#include "sea_target_geolocation/geolocator.h"
#include "sea_target_geolocation/streams.h"
#include "sea_target_geolocation/time_matching.h"

namespace sea_target_geolocation {

/// What happened to one detection.
struct DetectionOutcome {
  const DetectionRecord* record = nullptr;
  Geolocation result;
  std::optional<InsPose> platform;       ///< the matched INS pose, when there was one
  std::optional<GeodeticPoint> truth;    ///< the target's truth at the image time
  std::optional<TruthError> error;       ///< when located and truth is known
};

/// Runs every detection through time matching and the locator, in input order, and
/// hands each outcome to @p sink. Every detection produces exactly one outcome.
class Pipeline {
 public:
  Pipeline(const Config& config, Model model);
  struct RunSummary {
    StreamRepairs ins, pod;  ///< what sorting the pose streams repaired
    std::size_t ins_used = 0, pod_used = 0;  ///< samples the matchers hold (after the repairs)
    bool filtered = false;   ///< the line-of-sight filter was applied
    NisStatistics nis;       ///< its consistency
    FilteredAttitudes filter_output;   ///< filtered and raw line of sight at each measurement time
  };
  RunSummary run(const RecordedStreams& streams, const TruthTable* truth,
              const std::function<void(const DetectionOutcome&)>& sink,
              const std::function<void(double)>& progress = nullptr) const;
  /// The same with the detections from @p detections (streamed) instead of
  /// streams.detections; the INS and pod streams still come from @p streams.
  RunSummary run(const RecordedStreams& streams, DetectionSource& detections, const TruthTable* truth,
              const std::function<void(const DetectionOutcome&)>& sink,
              const std::function<void(double)>& progress = nullptr) const;
  const Geolocator& locator() const { return locator_; }

 private:
  Config config_;
  Model model_;
  Geolocator locator_;
};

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
  void setStreams(const RecordedStreams& streams, const Pipeline::RunSummary& run);
  /// The report texts.
  std::string markdown(const std::string& title, const std::string& inputs);
  std::string json(const std::string& inputs);
  std::uint64_t total() const;
  std::uint64_t count(Status status) const { return overall_.counts[static_cast<int>(status)]; }

  struct Group {
    std::array<std::uint64_t, 4> counts{};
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
  const Group& overall() const { return overall_; }
  /// The filter's consistency and, when known, the errors without it (side by side).
  void setFilter(const FilterConfig& config, const NisStatistics& nis, const Group* unfiltered);
  const std::map<std::int64_t, Group>& perTarget() const { return targets_; }

 private:
  Group overall_;
  std::map<std::int64_t, Group> targets_;
  Group* last_target_ = nullptr;  ///< targets_[last_id_]
  std::int64_t last_id_ = 0;
  std::vector<RangeBin> bins_{{0, 1000, "0–1 km", {}, {}},      {1000, 2000, "1–2 km", {}, {}},
                              {2000, 3000, "2–3 km", {}, {}},   {3000, 5000, "3–5 km", {}, {}},
                              {5000, 10000, "5–10 km", {}, {}}, {10000, 1e12, "> 10 km", {}, {}}};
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
};

/// Percentile (0–100) by linear interpolation between order statistics; 0 if empty.
double percentile(std::vector<double> values, double p);
/// The same for values already sorted ascending.
double sortedPercentile(const std::vector<double>& sorted, double p);

/**
 * @brief GeoJSON and KML of a run: the platform track (1 s), each target's truth,
 * its estimates (one multi-point per target, thinned to at most
 * @p max_points_per_target in GeoJSON and a tenth of that in KML; individual points
 * with their uncertainty when the whole run has at most @p max_individual_points),
 * and the 95 % circle of each target's mean estimate.
 *
 * It keeps what the maps show, not every estimate (results.csv has those): memory
 * stays bounded however long the flight.
 */
class MapWriter {
 public:
  explicit MapWriter(std::size_t max_individual_points = 5000, std::size_t max_points_per_target = 20000)
      : max_individual_(max_individual_points), max_thinned_(std::max<std::size_t>(2, max_points_per_target)) {}
  // Movable, not copyable: it keeps a pointer into its own map.
  MapWriter(MapWriter&&) = default;
  MapWriter& operator=(MapWriter&&) = default;
  MapWriter(const MapWriter&) = delete;
  MapWriter& operator=(const MapWriter&) = delete;
  void add(const DetectionOutcome& outcome);
  void addPlatformTrack(const std::vector<InsSample>& ins);
  void addTruth(const TruthTable& truth);
  std::string geojson() const;
  std::string kml() const;

  struct Estimate {
    double stamp, lat, lon, cep95;
    std::optional<double> error;
  };
  /// One target's estimates as the maps see them.
  struct Target {
    std::uint64_t count = 0;
    double first_lon = 0.0;  ///< longitudes are averaged as offsets from this (antimeridian)
    double lat_sum = 0.0, lon_offset_sum = 0.0, cep95_sum = 0.0;
    std::uint64_t every = 1;  ///< thinned keeps the estimates whose index is a multiple of this
    std::vector<std::array<double, 2>> thinned;  ///< lat, lon
    std::vector<Estimate> individual;  ///< all of them, while the run has few enough
  };
  const std::map<std::int64_t, Target>& targets() const { return targets_; }
  /// Whether the maps carry individual points (the run has few enough).
  bool individual() const { return located_ <= max_individual_; }

 private:
  std::size_t max_individual_, max_thinned_;
  std::map<std::int64_t, Target> targets_;
  Target* last_target_ = nullptr;  ///< targets_[last_id_]
  std::int64_t last_id_ = 0;
  std::vector<std::array<double, 3>> track_;  // lat, lon, height
  std::map<std::int64_t, std::vector<GeodeticPoint>> truth_;
  std::size_t located_ = 0;
};

}  // namespace sea_target_geolocation
