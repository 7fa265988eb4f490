// Pointing the pod at a position: the inverse of locating, and its statuses.
#include <GeographicLib/Geodesic.hpp>
#include <gtest/gtest.h>

#include <cmath>

#include "sea_target_geolocation/geometry/geolocator.h"
#include "sea_target_geolocation/geometry/pointing.h"
#include "sea_target_geolocation/io/geoid_files.h"
#include "support.h"

namespace sea_target_geolocation {
namespace {

// The reverse question: pan/tilt for a position, checked by a locate() of its own.
TEST(Pointing, PointingAtAPositionThenLocatingTheImageCentreGivesItBack) {
  test::Sweep s;
  int tested = 0;
  for (int trial = 0; trial < 500; ++trial) {
    Config config = test::ellipsoidConfig();
    config.pod.pan = s.uniform(0, 1) < 0.5 ? 1.0 : -1.0;
    config.pod.tilt = s.uniform(0, 1) < 0.5 ? 1.0 : -1.0;
    config.install = {s.uniform(-180, 180), s.uniform(-10, 10), s.uniform(-10, 10), std::nullopt};
    config.surface.offset_m = s.uniform(-3, 3);
    // Every other trial through the standard atmosphere: the pan and tilt that look at a
    // point along the refracted line of sight, out past the straight ray's horizon.
    if (trial % 2) config.atmosphere.refraction_k = 0.13;
    const Geolocator locator{config, loadGeoidGrids(config)};
    InsPose ins{s.uniform(-70, 70), s.uniform(-180, 180), std::exp(s.uniform(std::log(20.0), std::log(3000.0))),
                s.uniform(0, 360), s.uniform(-10, 10), s.uniform(-20, 20)};
    // A position on the sea up to 80 % of the horizon (95 % of the refracted one), any bearing.
    const double k = config.atmosphere.refraction_k;
    const double horizon = (k > 0 ? 0.95 : 0.8) * std::sqrt(2 * 6.371e6 * (ins.height_m - config.surface.offset_m) / (1 - k));
    double lat = 0, lon = 0, azi2 = 0;
    GeographicLib::Geodesic::WGS84().Direct(ins.lat_deg, ins.lon_deg, s.uniform(0, 360), s.uniform(10.0, horizon), lat,
                                            lon, azi2);
    const Pointing p = pointAt(locator, ins, 50.0, lat, lon);
    ASSERT_TRUE(p.ok()) << p.detail;
    // Independently: the observation with those angles at the principal point.
    const Observation centre{ins, p.pod, {config.camera.principalU(), config.camera.principalV()}, std::nullopt, std::nullopt};
    const Geolocation g = locator.locate(centre);
    ASSERT_TRUE(g.ok()) << g.detail;
    double distance = 0;
    GeographicLib::Geodesic::WGS84().Inverse(g.lat_deg, g.lon_deg, lat, lon, distance);
    EXPECT_LT(distance, 1e-3) << "trial " << trial;  // the intersection is exact to µm; 1 mm is the test's tolerance
    EXPECT_NEAR(g.height_m, config.surface.offset_m, 1e-4);
    EXPECT_GT(p.depression_deg, 0.0) << "a point on the sea is below the horizontal";
    ++tested;
  }
  EXPECT_EQ(tested, 500);
}

TEST(Pointing, BeyondTheHorizonOrOutOfRangeIsAStatusNotAnAngle) {
  const Geolocator locator{test::ellipsoidConfig(), loadGeoidGrids(test::ellipsoidConfig())};
  const InsPose ins{38.9, 121.6, 300.0, 30.0, 0.0, 0.0};
  // 300 m sees the sea to ~62 km: 90 km north is behind the curve of the earth.
  double lat = 0, lon = 0, azi2 = 0;
  GeographicLib::Geodesic::WGS84().Direct(ins.lat_deg, ins.lon_deg, 0.0, 90000.0, lat, lon, azi2);
  const Pointing far = pointAt(locator, ins, 50.0, lat, lon);
  EXPECT_EQ(far.status, Status::NoIntersection);
  EXPECT_GT(far.centre_error_m, 1.0);
  EXPECT_EQ(pointAt(locator, ins, 50.0, 91.0, 121.6).status, Status::InvalidInput);
  EXPECT_EQ(pointAt(locator, ins, 0.0, 38.92, 121.6).status, Status::InvalidInput) << "focal 0";
  InsPose bad = ins;
  bad.pitch_deg = 95.0;
  EXPECT_EQ(pointAt(locator, bad, 50.0, 38.92, 121.6).status, Status::InvalidInput);
  // A point in the air above the sea (an aircraft at 2 km) is looked up at.
  const Pointing air = pointAt(locator, ins, 50.0, 38.95, 121.6, 2000.0);
  ASSERT_TRUE(air.ok()) << air.detail;
  EXPECT_LT(air.depression_deg, 0.0);
  EXPECT_LT(air.centre_error_m, 1e-3);
}

}  // namespace
}  // namespace sea_target_geolocation
