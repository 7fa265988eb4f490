// The false alarms per image association assumes (clutter_estimate.h): the configured
// figure while the sea gives about that, what the detections show when they show more,
// and the configured figure again a window after.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "sea_target_geolocation/estimation/clutter_estimate.h"

namespace sea_target_geolocation {
namespace {

/// Feeds @p images images of Poisson(@p rate) unexplained detections; returns the share
/// of images (after the first window) whose assumed figure was raised, and the highest.
std::pair<double, double> feed(ClutterEstimate& clutter, double rate, int images, std::mt19937_64& rng) {
  std::poisson_distribution<int> count(rate);
  int raised = 0, judged = 0;
  double highest = 0.0;
  for (int k = 0; k < images; ++k) {
    clutter.nextImage();
    clutter.count(static_cast<std::uint64_t>(count(rng)));
    if (k < static_cast<int>(ClutterEstimate::kWindow)) continue;
    ++judged;
    raised += clutter.raised();
    highest = std::max(highest, clutter.perImage());
  }
  return {static_cast<double>(raised) / judged, highest};
}

TEST(ClutterEstimate, ASeaThatGivesWhatIsConfiguredKeepsTheConfiguredFigure) {
  // 0.5 false alarms an image (and the configured 0.5): 4σ below the count of a window
  // stays under it in all but about one window in 10⁴ (the tracks are those the
  // configuration gives).
  std::mt19937_64 rng(3);
  for (double rate : {0.5, 2.0, 10.0}) {
    ClutterEstimate clutter(rate);
    const auto [raised, highest] = feed(clutter, rate, 100000, rng);
    EXPECT_LT(raised, 1e-3) << rate;
    EXPECT_LT(highest, 1.5 * rate + 0.5) << rate;
  }
}

TEST(ClutterEstimate, MoreFalseAlarmsThanConfiguredAreAssumedButNeverMoreThanSeen) {
  std::mt19937_64 rng(4);
  for (double rate : {5.0, 20.0, 1000.0}) {
    ClutterEstimate clutter(0.5);
    std::poisson_distribution<int> count(rate);
    for (std::size_t k = 0; k < 10000; ++k) {
      clutter.nextImage();
      clutter.count(static_cast<std::uint64_t>(count(rng)));
      if (k < ClutterEstimate::kWindow) continue;
      ASSERT_TRUE(clutter.raised()) << rate << " at image " << k;
      // A lower bound: under the rate (but for one window in 10⁴), and 4σ more below it
      // at the most (1.7 at 5 an image, 954 at 1000).
      ASSERT_LT(clutter.perImage(), rate) << rate << " at image " << k;
      ASSERT_GT(clutter.perImage(), rate - 8.0 * std::sqrt(rate / ClutterEstimate::kWindow)) << rate << " at image " << k;
    }
  }
}

TEST(ClutterEstimate, ADetectorGoneWildForOneImageIsForgottenAWindowLater) {
  ClutterEstimate clutter(0.5);
  clutter.nextImage();
  clutter.count(10000);
  EXPECT_NEAR(clutter.perImage(), (10000 - 4 * 100) / 30.0, 1e-9);
  for (std::size_t k = 1; k < ClutterEstimate::kWindow; ++k) {
    clutter.nextImage();
    EXPECT_TRUE(clutter.raised()) << k;
  }
  clutter.nextImage();
  EXPECT_FALSE(clutter.raised());
  EXPECT_EQ(clutter.perImage(), 0.5);
}

}  // namespace
}  // namespace sea_target_geolocation
