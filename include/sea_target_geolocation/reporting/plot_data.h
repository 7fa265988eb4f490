/**
 * @file plot_data.h
 * @brief What the plots of a `process` run draw, gathered while it runs: the
 * plotting script draws this and reads no results file, so plots cost a fraction of
 * the run and the same whatever the input format.
 */
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "sea_target_geolocation/estimation/attitude_filter.h"
#include "sea_target_geolocation/io/klv_streams.h"
#include "sea_target_geolocation/reporting/map_writer.h"
#include "sea_target_geolocation/reporting/outcome.h"
#include "sea_target_geolocation/reporting/report.h"

namespace sea_target_geolocation {

/// (ground range, error) of located detections with truth, thinned to at most
/// @p max_points spread evenly over the run, for the error-vs-range scatter.
class ErrorSamples {
 public:
  explicit ErrorSamples(std::size_t max_points = 20000) : max_(max_points) {}
  void add(const DetectionOutcome& outcome);
  const std::vector<std::array<double, 2>>& points() const { return kept_; }
  std::uint64_t every() const { return every_; }
  std::uint64_t count() const { return seen_; }

 private:
  std::size_t max_;
  std::vector<std::array<double, 2>> kept_;
  std::uint64_t every_ = 1, seen_ = 0;
};

/// At most this many estimates per target go to the map plot (the GeoJSON keeps more).
constexpr std::size_t kPlotPointsPerTarget = 4000;
/// Targets the map plot draws (the first ones by id).
constexpr std::size_t kPlotTargets = 100;
/// Bins of the error histogram, over [0, its 99.5th percentile).
constexpr int kHistogramBins = 60;

/**
 * @brief The plot data as one JSON object (for plot_results.py):
 *  - `errors`: the report's own error distribution as a histogram (`edges`, `counts`,
 *    `above` the last edge) and its `p50`/`p95` — the very numbers report.md prints;
 *  - `range_bins`: median and p95 error per ground-range bin of the report, and
 *    `error_vs_range`: thinned (range, error) points;
 *  - `platform`: the 1 s platform track; `coverage`: the area searched, per polygon its
 *    rings (outer first) of [lat, lon]; `targets`: per target its mean, mean CEP95
 *    and at most kPlotPointsPerTarget of its estimates as [seconds from the first
 *    estimate, lat, lon]; `truth`; `tracks` (tracks.csv rows, latest state);
 *  - `filter`: measured and filtered line of sight, thinned to at most 5000 instants.
 * Numbers only, no NaN: every value written is finite.
 */
std::string plotDataJson(const ProcessReport& report, const MapWriter& map, const ErrorSamples& samples,
                         const FilteredAttitudes* filter, const std::vector<KlvConsistency>* klv = nullptr);

}  // namespace sea_target_geolocation
