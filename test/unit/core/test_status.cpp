// The statuses: one table, in the order of their values, named as the files write them.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "sea_target_geolocation/core/status.h"

namespace sea_target_geolocation {
namespace {

TEST(Status, EveryStatusHasItsValueAndADistinctName) {
  std::set<std::string> names;
  for (std::size_t i = 0; i < kStatusCount; ++i) {
    EXPECT_EQ(statusIndex(kStatuses[i]), i);
    names.insert(statusName(kStatuses[i]));
    ASSERT_TRUE(statusFromCode(static_cast<unsigned>(i)));
    EXPECT_EQ(*statusFromCode(static_cast<unsigned>(i)), kStatuses[i]);
  }
  EXPECT_EQ(names.size(), kStatusCount);
  EXPECT_STREQ(statusName(Status::Ok), "OK");
  EXPECT_STREQ(statusName(Status::InvalidInput), "INVALID_INPUT");
  EXPECT_FALSE(statusFromCode(kStatusCount)) << "a code past the table is no status";
}

TEST(Status, TheSummaryLineCountsEachStatusInOrder) {
  StatusCounts counts{};
  counts[statusIndex(Status::Ok)] = 12;
  counts[statusIndex(Status::NoPose)] = 3;
  counts[statusIndex(Status::InvalidInput)] = 1;
  EXPECT_EQ(statusCountsText(counts), "OK 12, NO_INTERSECTION 0, NO_POSE 3, INVALID_INPUT 1");
}

}  // namespace
}  // namespace sea_target_geolocation
