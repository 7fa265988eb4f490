/**
 * @file distribution.h
 * @brief Values whose percentiles a report prints, in bounded memory: kept exactly
 * up to kExact values, then as a histogram with bins 1/1024 of an octave wide, so a
 * percentile of a long run is within 0.1 % of the exact one and memory does not grow
 * with the number of detections.
 */
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

namespace sea_target_geolocation {

class Distribution {
 public:
  static constexpr std::size_t kExact = 1u << 16;

  void add(double value);
  /// Adds every value of @p other: the result is the same as adding them one by one
  /// (same percentiles, same histogram), so a report can keep only the parts of a
  /// union and form the whole once, at the end.
  void merge(const Distribution& other);
  std::uint64_t size() const { return count_; }
  bool empty() const { return count_ == 0; }
  /// Whether percentile() is exact (else within 0.1 % relative, and exact at 0 and 100).
  bool exact() const { return bins_.empty(); }
  /// The p-th percentile (0–100), linearly between order statistics like
  /// sortedPercentile(); 0 when empty.
  double percentile(double p) const;
  /// Counts in @p n equal bins over [@p lower, @p upper) (n + 2 numbers: the bins, then
  /// how many fell below and at or above). Exact while exact(); after, each 0.07 %-wide
  /// bin of the histogram is shared out by overlap, so counts may be off by one or two.
  std::vector<std::uint64_t> histogram(double lower, double upper, int n) const;

 private:
  double orderStatistic(std::uint64_t k) const;  ///< the k-th smallest (0-based)
  void toHistogram();
  std::uint64_t count_ = 0;
  double min_ = 0.0, max_ = 0.0;
  mutable std::vector<double> values_;  ///< while exact (sorted on demand)
  mutable bool sorted_ = true;
  void count(std::size_t bin);
  void count(std::size_t bin, std::uint64_t n);
  std::uint64_t binCount(std::size_t bin) const;
  /// Once past kExact: each bin's count modulo 2¹⁶, the rest in carries_ (the few
  /// bins of a very long run that pass 65 535). Two bytes a bin keep the bins a
  /// report updates for every detection in the cache (they are its cost with truth).
  std::vector<std::uint16_t> bins_;
  std::unordered_map<std::size_t, std::uint64_t> carries_;
};

/// Percentile (0–100) by linear interpolation between order statistics; 0 if empty.
double percentile(std::vector<double> values, double p);
/// The same for values already sorted ascending.
double sortedPercentile(const std::vector<double>& sorted, double p);

}  // namespace sea_target_geolocation
