// The health check's window: the mean NIS of what came in the last window_s, judged
// only with enough updates, warning beyond its limit; and which of an image's updates
// it takes.
#include <gtest/gtest.h>

#include <random>

#include "sea_target_geolocation/estimation/calibration_health.h"

namespace sea_target_geolocation {
namespace {

TEST(CalibrationMonitor, TheMeanNisOfTheWindowAgainstItsLimit) {
  CalibrationMonitor monitor(60.0, 2.3);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n01;
  EXPECT_FALSE(monitor.health().enough);
  // 100 s of white innovations at 30 Hz, then 30 s whose σ is 1.4 times larger.
  double t = 0.0;
  for (; t < 100.0; t += 1.0 / 30.0) monitor.add(t, Eigen::Vector2d(n01(rng), n01(rng)));
  const CalibrationHealth right = monitor.health();
  ASSERT_TRUE(right.enough);
  EXPECT_NEAR(right.window_s, 60.0, 0.05);
  EXPECT_NEAR(right.updates, 1800.0, 2.0);  // only the last 60 s
  // The mean of 1800 χ²₂: 2 ± 0.05 (1σ); 0.2 is 4σ.
  EXPECT_NEAR(right.mean_nis, 2.0, 0.2);
  EXPECT_FALSE(right.warn) << right.describe();
  for (; t < 130.0; t += 1.0 / 30.0) monitor.add(t, 1.4 * Eigen::Vector2d(n01(rng), n01(rng)));
  const CalibrationHealth changed = monitor.health();
  // Half the window at 1.96 × 2: about 2.96.
  EXPECT_NEAR(changed.mean_nis, 2.96, 0.25);
  EXPECT_TRUE(changed.warn) << changed.describe();
  EXPECT_NE(changed.describe().find("expected 2 (limit 2.30"), std::string::npos) << changed.describe();
  // A NaN says nothing (it is not counted).
  monitor.add(t, Eigen::Vector2d(NAN, 0.0));
  EXPECT_EQ(monitor.health().updates, changed.updates);
}

TEST(CalibrationMonitor, FewUpdatesAreNotJudged) {
  CalibrationMonitor monitor(60.0, 2.3);
  for (int k = 0; k < 299; ++k) monitor.add(k * 0.1, Eigen::Vector2d(5.0, 5.0));
  EXPECT_FALSE(monitor.health().warn);
  EXPECT_NE(monitor.health().describe().find("too few"), std::string::npos);
  monitor.add(30.0, Eigen::Vector2d(5.0, 5.0));
  EXPECT_TRUE(monitor.health().warn);
}

// Only updates of tracks confirmed before the image count: a track's first innovations
// (its drift not yet known) and the detections that updated nothing say nothing.
TEST(CalibrationMonitor, TakesTheUpdatesOfTracksConfirmedBefore) {
  CalibrationMonitor monitor(60.0, 2.3);
  std::vector<FedTrack> fed(4);
  fed[0].update = TrackUpdate::Updated, fed[0].was_confirmed = true, fed[0].whitened_innovation = Eigen::Vector2d(1, 1);
  fed[1].update = TrackUpdate::Updated, fed[1].was_confirmed = false, fed[1].whitened_innovation = Eigen::Vector2d(9, 9);
  fed[2].update = TrackUpdate::Outlier, fed[2].was_confirmed = true;
  fed[3].update = TrackUpdate::Started;
  monitor.add(1.0, fed);
  EXPECT_EQ(monitor.health().updates, 1u);
  EXPECT_DOUBLE_EQ(monitor.health().mean_nis, 2.0);
}

/// A confirmed track's row at @p north_m, @p east_m of the landmark's place, σ 2 m.
TrackState rowAt(std::int64_t id, double stamp, double north_m, double east_m) {
  TrackState row;
  row.target_id = id;
  row.stamp = stamp;
  row.position = {38.86 + north_m / 111040.0, 121.64 + east_m / 86620.0, 0.0};
  row.position_covariance = 4.0 * Eigen::Matrix2d::Identity();
  return row;
}

// A row on a landmark is compared with it by the row's covariance; a landmark with two
// rows in reach (a boat passing the buoy) is compared with neither; one bound to an id
// takes that track's row wherever it is.
TEST(CalibrationMonitor, LandmarksAreComparedWithTheirOneRow) {
  CalibrationMonitor monitor(60.0, 2.3);
  FlightLandmark buoy{"buoy", {{std::nullopt, 38.86, 121.64, 0.0}}, std::nullopt};
  FlightLandmark vessel{"vessel", {{std::nullopt, 38.87, 121.64, 0.0}}, 7};
  monitor.setLandmarks({buoy, vessel});
  for (int k = 0; k < 30; ++k) monitor.addRows({rowAt(1, k, 2.0, 2.0)});  // 2.8 m off at σ 2 m: NIS 2
  CalibrationHealth h = monitor.health();
  ASSERT_EQ(h.landmark_rows, 30u);
  EXPECT_NEAR(h.landmark_mean_nis, 2.0, 0.02);
  EXPECT_FALSE(h.warn);
  monitor.addRows({rowAt(1, 30, 2.0, 2.0), rowAt(2, 30, -20.0, 10.0)});  // two in reach: neither
  EXPECT_EQ(monitor.health().landmark_rows, 30u);
  // Track 7 is the vessel's, 1.1 km north of the buoy: 12 m off it.
  for (int k = 31; k < 40; ++k) monitor.addRows({rowAt(7, k, 1110.4 + 12.0, 0.0)});
  h = monitor.health();
  EXPECT_EQ(h.landmark_rows, 39u);
  EXPECT_TRUE(h.warn) << h.describe();
  EXPECT_NE(h.describe().find("on landmarks NIS"), std::string::npos);
}

}  // namespace
}  // namespace sea_target_geolocation
