// Lookups by time: the pair around a time, the last entry at or before it, the guess
// for steady tracks, the nearest entry within a tolerance.
#include <gtest/gtest.h>

#include <map>
#include <random>
#include <vector>

#include "sea_target_geolocation/core/timeline.h"

namespace sea_target_geolocation {
namespace {

struct Entry {
  double stamp;
};

TEST(Timeline, ThePairAroundATimeIsClampedToTheEnds) {
  const std::vector<Entry> s{{1.0}, {2.0}, {3.0}, {4.0}};
  EXPECT_EQ(timeline::pairAround(s, 0.5), 0u) << "before the start: the first pair, to extrapolate";
  EXPECT_EQ(timeline::pairAround(s, 1.0), 0u);
  EXPECT_EQ(timeline::pairAround(s, 2.5), 1u);
  EXPECT_EQ(timeline::pairAround(s, 3.0), 2u) << "at a stamp: the pair that starts there";
  EXPECT_EQ(timeline::pairAround(s, 4.0), 2u) << "at the end: the last pair";
  EXPECT_EQ(timeline::pairAround(s, 9.0), 2u);
}

TEST(Timeline, FirstAfterFirstAtOrAfterAndLastAtOrBefore) {
  const std::vector<Entry> s{{1.0}, {2.0}, {2.0}, {3.0}};
  EXPECT_EQ(timeline::firstAfter(s, 2.0), 3u);
  EXPECT_EQ(timeline::firstAtOrAfter(s, 2.0), 1u);
  EXPECT_EQ(timeline::firstAfter(s, 0.0), 0u);
  EXPECT_EQ(timeline::firstAfter(s, 3.0), 4u);
  EXPECT_EQ(timeline::lastAtOrBefore(s, 0.9), nullptr);
  EXPECT_EQ(timeline::lastAtOrBefore(s, 2.5), &s[2]);
  EXPECT_EQ(timeline::lastAtOrBefore(s, 3.0), &s[3]);
  const std::vector<Entry> empty;
  EXPECT_EQ(timeline::lastAtOrBefore(empty, 1.0), nullptr);
}

// The guess from a steady rate must give the binary search's answer on steady,
// jittered, bunched and repeated stamps, at and between them and outside.
TEST(Timeline, TheSteadyGuessAlwaysEqualsTheSearch) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int shape = 0; shape < 4; ++shape) {
    std::vector<Entry> s;
    double t = 0.0;
    for (int i = 0; i < 500; ++i) {
      const double step = shape == 0 ? 1.0 : shape == 1 ? 0.5 + unit(rng) : shape == 2 ? (i % 50 ? 0.01 : 30.0) : 0.0;
      t += step;
      s.push_back({shape == 3 ? static_cast<double>(i / 10) : t});
    }
    for (int k = 0; k < 5000; ++k) {
      const double at = s.front().stamp - 5.0 + unit(rng) * (s.back().stamp - s.front().stamp + 10.0);
      ASSERT_EQ(timeline::firstAfterSteady(s, at), timeline::firstAfter(s, at)) << "shape " << shape << " at " << at;
    }
    for (const Entry& e : s) ASSERT_EQ(timeline::firstAfterSteady(s, e.stamp), timeline::firstAfter(s, e.stamp));
  }
}

TEST(Timeline, NearestWithinTheToleranceAndFinalOnceAStampAtOrAfterArrived) {
  std::map<double, int> by_stamp{{10.000, 1}, {10.033, 2}, {10.100, 3}};
  bool final = false;
  auto at = [&](double t, double tolerance) {
    auto it = timeline::nearestWithin(by_stamp, t, tolerance, &final);
    return it == by_stamp.end() ? 0 : it->second;
  };
  EXPECT_EQ(at(10.004, 0.0167), 1);  // 4 ms after the first
  EXPECT_TRUE(final);
  EXPECT_EQ(at(10.020, 0.0167), 2);  // 13 ms before the second, 20 ms after the first
  EXPECT_EQ(at(10.0665, 0.0167), 0);  // 33.5 ms from both: none
  EXPECT_TRUE(final) << "10.100 arrived: nothing nearer can come";
  EXPECT_EQ(at(10.110, 0.0167), 3);
  EXPECT_FALSE(final) << "a stamp between 10.110 and 10.1267 could still arrive";
  EXPECT_EQ(at(10.200, 0.0167), 0);
  EXPECT_FALSE(final);
  EXPECT_EQ(at(10.0165, 0.0), 0) << "zero tolerance: equal stamps only";
  EXPECT_EQ(at(10.033, 0.0), 2);
  std::map<double, int> none;
  EXPECT_EQ(timeline::nearestWithin(none, 1.0, 1.0, &final), none.end());
  EXPECT_FALSE(final);
}

}  // namespace
}  // namespace sea_target_geolocation
