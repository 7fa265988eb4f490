// Every n-th of a stream in bounded memory: never more than max kept, evenly spread,
// the first element always kept.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "sea_target_geolocation/core/thinning.h"

namespace sea_target_geolocation {
namespace {

TEST(Thinning, ShortStreamsAreKeptWhole) {
  std::vector<int> kept;
  std::uint64_t every = 1;
  for (int i = 0; i < 10; ++i) keepThinned(kept, every, static_cast<std::uint64_t>(i), i, 10);
  EXPECT_EQ(every, 1u);
  EXPECT_EQ(kept, (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9}));
}

TEST(Thinning, ALongStreamKeepsEveryPowerOfTwoThWithinTheBound) {
  const std::size_t max = 100;
  for (const std::uint64_t n : {101u, 1000u, 12345u, 1000000u}) {
    std::vector<std::uint64_t> kept;
    std::uint64_t every = 1;
    for (std::uint64_t i = 0; i < n; ++i) keepThinned(kept, every, i, i, max);
    ASSERT_LE(kept.size(), max) << n;
    // Spread over the whole stream: the step is the smallest power of two that fits.
    EXPECT_GT(kept.size(), max / 2) << n;
    EXPECT_EQ(every & (every - 1), 0u) << "a power of two";
    for (std::size_t k = 0; k < kept.size(); ++k) EXPECT_EQ(kept[k], k * every) << n;
    EXPECT_GT(kept.back() + every, n - 1) << "the kept ones reach the end of the stream";
  }
}

}  // namespace
}  // namespace sea_target_geolocation
