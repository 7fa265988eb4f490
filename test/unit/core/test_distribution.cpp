// The report's percentiles: exact up to a cap, then a bounded histogram.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include "sea_target_geolocation/core/distribution.h"

namespace sea_target_geolocation {
namespace {

// The report's percentiles: exact while a group holds up to Distribution::kExact
// values (every bundled scenario and test), then from a histogram whose bins are
// 1/1024 of an octave: within 0.1 % of the exact percentile, in memory that does not
// grow with the number of detections (--truth once grew ~55 B a detection).
TEST(Percentiles, ExactUpToTheCapThenWithinATenthOfAPercent) {
  std::mt19937_64 rng(12);
  std::lognormal_distribution<double> errors(2.0, 1.0);  // metres: median ~7 m, long tail
  for (std::size_t n : {0, 1, 2, 3, 20, 101, 4097, static_cast<int>(Distribution::kExact),
                        static_cast<int>(Distribution::kExact) + 1, 1000000}) {
    Distribution d;
    std::vector<double> values(n);
    for (auto& v : values) {
      v = errors(rng);
      d.add(v);
    }
    std::sort(values.begin(), values.end());
    EXPECT_EQ(d.exact(), n <= Distribution::kExact);
    for (double p : {0.0, 50.0, 95.0, 100.0}) {
      const double exact = sortedPercentile(values, p);
      if (d.exact() || p == 0.0 || p == 100.0) {
        ASSERT_EQ(d.percentile(p), exact) << "n " << n << " p " << p;
      } else {
        ASSERT_NEAR(d.percentile(p), exact, 1e-3 * exact) << "n " << n << " p " << p;
      }
    }
  }
}

// A histogram bin holds two bytes and carries past 65 535 elsewhere: a long run that
// puts 150 000 values in one bin (a fixed error, a stuck sensor) keeps every count.
TEST(Percentiles, ABinPastSixtyFiveThousandKeepsItsCount) {
  Distribution d;
  for (int i = 0; i < 150000; ++i) d.add(5.0);
  for (int i = 0; i < 50000; ++i) d.add(10.0);
  ASSERT_FALSE(d.exact());
  EXPECT_EQ(d.size(), 200000u);
  const auto counts = d.histogram(0.0, 20.0, 4);
  EXPECT_EQ(counts, (std::vector<std::uint64_t>{0, 150000, 50000, 0, 0, 0}));
  // 5.0 opens a bin 4/1024 m wide ([4, 8) in 1024 steps): the median is in it; the
  // 76th percentile is in the last bin, clamped to the largest value.
  for (double p : {50.0, 74.0}) {
    EXPECT_GE(d.percentile(p), 5.0);
    EXPECT_LT(d.percentile(p), 5.0 + 4.0 / 1024);
  }
  EXPECT_EQ(d.percentile(76.0), 10.0);
}

// A report keeps each target's errors and forms the overall distribution by merging
// them: that must equal adding every value to one distribution, in every state the
// parts and the whole can be in (both exact, exact parts whose union is past the cap,
// histograms with carries, an exact part merged into a histogram, empty parts).
TEST(Percentiles, MergingPartsEqualsAddingEveryValue) {
  std::mt19937_64 rng(17);
  std::lognormal_distribution<double> errors(2.0, 1.0);
  const std::vector<std::vector<std::size_t>> splits{
      {0, 0}, {10, 0, 7}, {30000, 30000}, {40000, 40000}, {Distribution::kExact, 1}, {200000, 3, 0, 90000}};
  for (const auto& sizes : splits) {
    for (bool stuck : {false, true}) {  // stuck: most values in one bin, past 65 535 in it
      Distribution whole, merged;
      std::vector<Distribution> parts(sizes.size());
      for (std::size_t k = 0; k < sizes.size(); ++k) {
        for (std::size_t i = 0; i < sizes[k]; ++i) {
          const double v = stuck && i % 4 != 0 ? 5.0 : errors(rng);
          parts[k].add(v);
          whole.add(v);
        }
      }
      for (const auto& part : parts) merged.merge(part);
      SCOPED_TRACE(testing::Message() << "parts of " << sizes[0] << "… stuck " << stuck);
      ASSERT_EQ(merged.size(), whole.size());
      ASSERT_EQ(merged.exact(), whole.exact());
      for (double p : {0.0, 1.0, 50.0, 95.0, 99.9, 100.0}) ASSERT_EQ(merged.percentile(p), whole.percentile(p)) << p;
      if (!whole.empty()) {
        ASSERT_EQ(merged.histogram(0.0, whole.percentile(99), 40), whole.histogram(0.0, whole.percentile(99), 40));
      }
    }
  }
}

// The histogram the error plot draws: exact counts while exact, then shared out of the
// fine bins (0.07 % of the value wide) by overlap: only the two fine bins that straddle
// a plot bin's edges can be split wrongly, each at most 1/24 of a plot bin here (14 mm
// at 20 m against 0.33 m), so a count is within 8 % of the exact one and none is lost.
TEST(Percentiles, HistogramCountsEqualTheValuesInEachBin) {
  std::mt19937_64 rng(16);
  std::lognormal_distribution<double> errors(1.5, 0.8);
  for (std::size_t n : {std::size_t{1000}, Distribution::kExact + 1, std::size_t{400000}}) {
    Distribution d;
    std::vector<double> values(n);
    for (auto& v : values) {
      v = errors(rng);
      d.add(v);
    }
    const double top = d.percentile(99.5);
    const int bins = 60;
    const auto counts = d.histogram(0.0, top, bins);
    ASSERT_EQ(counts.size(), static_cast<std::size_t>(bins) + 2);
    std::vector<std::uint64_t> expected(counts.size(), 0);
    for (double v : values) {
      expected[v >= top ? bins + 1 : static_cast<std::size_t>(std::min(v / (top / bins), bins - 1.0))]++;
    }
    std::uint64_t total = 0;
    for (std::size_t k = 0; k < counts.size(); ++k) {
      total += counts[k];
      if (d.exact()) {
        EXPECT_EQ(counts[k], expected[k]) << "n " << n << " bin " << k;
      } else {
        EXPECT_NEAR(static_cast<double>(counts[k]), static_cast<double>(expected[k]),
                    3.0 + 0.08 * static_cast<double>(expected[k]))
            << "n " << n << " bin " << k;
      }
    }
    EXPECT_NEAR(static_cast<double>(total), static_cast<double>(n), d.exact() ? 0.0 : 0.5 * (bins + 2));
    EXPECT_EQ(counts[static_cast<std::size_t>(bins)], 0u);  // nothing below 0
  }
}

}  // namespace
}  // namespace sea_target_geolocation
