// Cursor-on-Target events: what each attribute says, in real units.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <regex>
#include <string>

#include "sea_target_geolocation/geometry/rotations.h"
#include "sea_target_geolocation/io/geoid_files.h"
#include "sea_target_geolocation/reporting/cot.h"
#include "support.h"

namespace sea_target_geolocation {
namespace {

/// The value of attribute @p name of element @p element in @p xml ("" when absent).
std::string attributeOf(const std::string& xml, const std::string& element, const std::string& name) {
  std::smatch m;
  const std::regex pattern("<" + element + "\\b[^>]*\\s" + name + "=\"([^\"]*)\"");
  return std::regex_search(xml, m, pattern) ? m[1].str() : "";
}

TrackState driftingTarget() {
  TrackState s;
  s.target_id = 7;
  s.detector_id = 31;
  s.stamp = 1682906420.0;  // 2023-05-01T02:00:20Z
  s.last_fix = s.stamp;
  s.first_fix = s.stamp - 60.0;
  s.position = {38.86, 121.64, 9.2};
  s.vel_east_mps = 0.3;
  s.vel_north_mps = 0.4;  // 0.5 m/s toward 36.87°
  s.position_covariance << 100.0, 30.0, 30.0, 25.0;
  s.velocity_covariance << 0.0004, 0.0, 0.0, 0.0009;
  s.cep95_m = 25.0;
  s.detections = 42;
  return s;
}

TEST(CircularErrorRadius, HoldsItsProbabilityOfTheWholeError) {
  // The ce circle of an elongated error holds 68.27 % of it: measured on 200 000 draws
  // (the fraction's 1σ there is 0.1 %; allowed 0.5 %).
  const Eigen::Matrix2d cov = (Eigen::Matrix2d() << 100.0, 30.0, 30.0, 25.0).finished();
  const double ce = circularErrorRadius(cov(0, 0), cov(1, 1), cov(0, 1), kCotCircularProbability);
  const Eigen::Matrix2d l = cov.llt().matrixL();
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n;
  int inside = 0;
  const int draws = 200000;
  for (int i = 0; i < draws; ++i) inside += (l * Eigen::Vector2d(n(rng), n(rng))).norm() <= ce;
  EXPECT_NEAR(static_cast<double>(inside) / draws, kCotCircularProbability, 0.005);
  // A round error: the Rayleigh radius σ √(−2 ln(1 − p)) = 1.5152 σ, to 1 mm at σ = 10 m.
  EXPECT_NEAR(circularErrorRadius(100.0, 100.0, 0.0, kCotCircularProbability), 15.152, 1e-3);
  // A line: the 1-D ±1σ, exactly σ.
  EXPECT_NEAR(circularErrorRadius(100.0, 0.0, 0.0, kCotCircularProbability), 10.0, 1e-6);
  // At 95 % it is the CEP95 the tracks carry (1 mm).
  EXPECT_NEAR(circularErrorRadius(100.0, 25.0, 30.0, 0.95), cep95FromCovariance(100.0, 25.0, 30.0), 1e-3);
  EXPECT_THROW(circularErrorRadius(1.0, 1.0, 0.0, 1.0), std::invalid_argument);
}

TEST(CotTrackEvent, SaysWhereWhenHowWellAndWhereTo) {
  const CotConfig cot;
  const TrackState s = driftingTarget();
  const std::string xml = cotTrackEvent(s, cot, 120.0, 0.5);
  EXPECT_EQ(attributeOf(xml, "event", "uid"), "seageo.T7");
  EXPECT_EQ(attributeOf(xml, "event", "type"), "a-u-S");
  EXPECT_EQ(attributeOf(xml, "event", "how"), "m-i");
  EXPECT_EQ(attributeOf(xml, "event", "time"), "2023-05-01T02:00:20.000Z");
  EXPECT_EQ(attributeOf(xml, "event", "start"), "2023-05-01T02:00:20.000Z");
  EXPECT_EQ(attributeOf(xml, "event", "stale"), "2023-05-01T02:02:20.000Z");  // + delete_after_s
  EXPECT_EQ(attributeOf(xml, "point", "lat"), "38.86000000");
  EXPECT_EQ(attributeOf(xml, "point", "le"), "0.5");
  const double ce = std::stod(attributeOf(xml, "point", "ce"));
  EXPECT_NEAR(ce, circularErrorRadius(100.0, 25.0, 30.0, kCotCircularProbability), 0.05);
  EXPECT_GT(ce, 10.0);  // more than the larger σ alone would hold
  EXPECT_EQ(attributeOf(xml, "track", "course"), "36.9");
  EXPECT_EQ(attributeOf(xml, "track", "speed"), "0.50");
  // Along the drift (0.6, 0.8): σ² = 0.36·0.0004 + 0.64·0.0009 → 0.027 m/s; across:
  // 0.64·0.0004 + 0.36·0.0009 → 0.024 m/s, over 0.5 m/s → 2.8°.
  EXPECT_EQ(attributeOf(xml, "track", "eSpeed"), "0.03");
  EXPECT_EQ(attributeOf(xml, "track", "eCourse"), "2.8");
  EXPECT_EQ(attributeOf(xml, "contact", "callsign"), "SEAGEO T7");
  EXPECT_EQ(attributeOf(xml, "link", "uid"), "seageo");
  EXPECT_NE(xml.find("(detector id 31): 42 detections, CEP95 25.0 m"), std::string::npos) << xml;
  EXPECT_EQ(xml.find('\n'), std::string::npos);  // one line: convert --cot's format
}

TEST(CotTrackEvent, APredictionIsSaidAndNeverStaleBeforeItStarts) {
  TrackState s = driftingTarget();
  s.stamp = s.last_fix + 200.0;  // coasting past delete_after_s (a late row)
  const std::string xml = cotTrackEvent(s, CotConfig{}, 120.0, 0.5);
  EXPECT_EQ(attributeOf(xml, "event", "how"), "m-p");
  EXPECT_EQ(attributeOf(xml, "event", "stale"), "2023-05-01T02:03:41.000Z");  // start + 1 s
  s.vel_east_mps = s.vel_north_mps = 0.0;  // no drift: no 1σ of a course that is not there
  const std::string still = cotTrackEvent(s, CotConfig{}, 120.0, 0.5);
  EXPECT_EQ(attributeOf(still, "track", "speed"), "0.00");
  EXPECT_EQ(attributeOf(still, "track", "eCourse"), "");
}

TEST(CotRateLimiter, OneEventPerUidPerInterval) {
  CotRateLimiter limiter(1.0);
  EXPECT_TRUE(limiter.allow("a", 10.0));
  EXPECT_FALSE(limiter.allow("a", 10.5));
  EXPECT_TRUE(limiter.allow("b", 10.5));  // each uid its own
  EXPECT_TRUE(limiter.allow("a", 11.0));
  EXPECT_TRUE(limiter.allow("a", 3.0));  // time went back (a replay restarted): not held for hours
  limiter.forget("a");
  EXPECT_TRUE(limiter.allow("a", 3.1));
}

TEST(PlatformView, LooksWhereThePodLooksAndReachesTheSea) {
  const Config config = test::ellipsoidConfig();
  const Geolocator locator(config, loadGeoidGrids(config));
  const InsPose ins{38.85, 121.64, 1000.0, 30.0, 0.0, 0.0};
  // The pod 45° below the horizon, toward north-east (azimuth 45°).
  const Eigen::Vector3d look(std::sin(45 * kDegToRad) * std::cos(45 * kDegToRad),
                             std::cos(45 * kDegToRad) * std::cos(45 * kDegToRad), -std::sin(45 * kDegToRad));
  const PodAngles pod = test::pointAt(config, ins, look, 50.0);
  const auto view = platformView(locator, locator.prepare(ins, pod), 100.0);
  ASSERT_TRUE(view);
  EXPECT_NEAR(view->sensor_azimuth_deg, 45.0, 0.01);
  EXPECT_NEAR(view->sensor_elevation_deg, -45.0, 0.01);
  // 640 px × 15 µm over 50 mm: 2·atan(4.8 / 50) = 10.967°; 512 px: 8.784°.
  EXPECT_NEAR(view->sensor_fov_deg, 10.967, 0.001);
  EXPECT_NEAR(view->sensor_vfov_deg, 8.784, 0.001);
  // √2 · 1000 m over a flat sea, a little longer over the curved one (< 1 m here).
  EXPECT_NEAR(view->sensor_range_m, 1414.2, 1.0);
  const std::string xml = cotPlatformEvent(*view, CotConfig{}, 10.0);
  EXPECT_EQ(attributeOf(xml, "event", "uid"), "seageo");
  EXPECT_EQ(attributeOf(xml, "event", "type"), "a-f-A");
  EXPECT_EQ(attributeOf(xml, "sensor", "azimuth"), "45.00");
  EXPECT_EQ(attributeOf(xml, "sensor", "range"), "1414");
}

TEST(PlatformView, AboveTheHorizonTheConeEndsAtTheHorizon) {
  const Config config = test::ellipsoidConfig();
  const Geolocator locator(config, loadGeoidGrids(config));
  const InsPose ins{38.85, 121.64, 1000.0, 0.0, 0.0, 0.0};
  const PodAngles pod = test::pointAt(config, ins, Eigen::Vector3d(0.0, 1.0, 0.1).normalized(), 50.0);
  const auto view = platformView(locator, locator.prepare(ins, pod), 100.0);
  ASSERT_TRUE(view);
  EXPECT_GT(view->sensor_elevation_deg, 5.0);
  // √(2 R h): 112.9 km from 1000 m (the cone's length; 1 km of slack for the radius used).
  EXPECT_NEAR(view->sensor_range_m, 112.9e3, 1e3);
}

}  // namespace
}  // namespace sea_target_geolocation
