// A detection with a laser range: the point at that range along the refracted line of
// sight, fused with the surface's; a target above the sea, a ray that misses it, a
// range that cannot be, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "sea_target_geolocation/geometry/geolocator.h"
#include "sea_target_geolocation/geometry/gimbal.h"
#include "sea_target_geolocation/io/geoid_files.h"
#include "support.h"

namespace sea_target_geolocation {
namespace {

constexpr double kLat = 38.86, kLon = 121.64;

Config shipConfig() {
  Config config = test::ellipsoidConfig();
  config.atmosphere.refraction_k = 0.13;
  config.sigmas.refraction_k = 0.05;
  config.sigmas.range_m = 1.0;
  return config;
}

/// A level ship's pod at @p height looking at the point @p ground_m out at azimuth 60°,
/// @p above_m over the sea: the observation of the image centre and the point's ECEF.
Observation lookingAt(const Geolocator& locator, double height, double ground_m, double above_m, Eigen::Vector3d& target) {
  Observation o;
  o.ins = {kLat, kLon, height, 0.0, 0.0, 0.0};
  double lat, lon;
  geodesicDirect(kLat, kLon, 60.0, ground_m, lat, lon);
  ecefFromGeodetic(lat, lon, above_m, target);
  const PoseGeometry platform = locator.prepare(o.ins, PodAngles{0.0, 0.0, 300.0});
  const Eigen::Vector3d enu = platform.ecef_from_enu.transpose() * (target - platform.ecef);
  o.pod = podAnglesToward(locator.config(), o.ins, locator.departureEnu(enu), 300.0);
  o.pixel = {locator.config().camera.principalU(), locator.config().camera.principalV()};
  return o;
}

/// The true arc length to @p target (the chord: they differ by 0.1 mm at 20 km).
double rangeTo(const Geolocator& locator, const Observation& o, const Eigen::Vector3d& target) {
  return (target - locator.prepare(o.ins, o.pod).ecef).norm();
}

// The goal: from 30 m at 10 km a 1 m range shrinks CEP95 to a tenth of the surface's
// or less (measured: 37 m against 15 km with the uncalibrated installation's 0.1°), and
// puts the target where it is.
TEST(LaserRange, ShrinksTheErrorAtGrazingAnglesToATenth) {
  const Config config = shipConfig();
  const Geolocator locator{config, loadGeoidGrids(config)};
  Eigen::Vector3d target;
  Observation o = lookingAt(locator, 30.0, 10e3, 0.0, target);
  const Geolocation surface_only = locator.locate(o);
  ASSERT_TRUE(surface_only.ok()) << surface_only.detail;
  o.range_m = rangeTo(locator, o, target);
  const Geolocation ranged = locator.locate(o);
  ASSERT_TRUE(ranged.ok()) << ranged.detail;
  EXPECT_LT((ranged.ecef - target).norm(), 0.01);  // both solutions are the truth, noise-free
  EXPECT_LT(ranged.cep95_m, surface_only.cep95_m / 10.0) << ranged.cep95_m << " vs " << surface_only.cep95_m;
  ASSERT_TRUE(ranged.range_sea_height_m);
  EXPECT_NEAR(*ranged.range_sea_height_m, 0.0, 0.01);
  EXPECT_GT(ranged.range_sea_height_sigma_m, 0.5);  // the surface's 0.5 m at least
  EXPECT_FALSE(ranged.range_disagrees);
  EXPECT_STREQ(ranged.detail, "");
}

// A target on a ship's bridge 15 m above the sea at 5 km: the surface's point is
// kilometres beyond it, the range's is on it. With the uncalibrated installation's 0.1°
// the range's point is ±9 m in height, so 15 m is no proof: not flagged, but the
// fusion, weighing the surface's kilometres against the range's metre, lands on the
// target all the same. Calibrated (0.01°), it is flagged and located by the range.
TEST(LaserRange, ATargetAboveTheSeaIsLocatedByTheRangeAndSaid) {
  Config config = shipConfig();
  Eigen::Vector3d target;
  {
    const Geolocator uncalibrated{config, loadGeoidGrids(config)};
    Observation o = lookingAt(uncalibrated, 30.0, 5e3, 15.0, target);
    o.range_m = rangeTo(uncalibrated, o, target);
    const Geolocation fused = uncalibrated.locate(o);
    ASSERT_TRUE(fused.ok()) << fused.detail;
    EXPECT_FALSE(fused.range_disagrees);
    EXPECT_GT(fused.range_sea_height_sigma_m, 5.0);
    EXPECT_LT((fused.ecef - target).norm(), 1.0);
  }
  config.sigmas.install_deg = 0.01;
  const Geolocator locator{config, loadGeoidGrids(config)};
  Observation o = lookingAt(locator, 30.0, 5e3, 15.0, target);
  const Geolocation surface_only = locator.locate(o);
  ASSERT_TRUE(surface_only.ok());
  EXPECT_GT((surface_only.ecef - target).norm(), 1000.0);
  o.range_m = rangeTo(locator, o, target);
  const Geolocation ranged = locator.locate(o);
  ASSERT_TRUE(ranged.ok()) << ranged.detail;
  EXPECT_TRUE(ranged.range_disagrees);
  EXPECT_NEAR(*ranged.range_sea_height_m, 15.0, 0.01);
  EXPECT_LT((ranged.ecef - target).norm(), 0.01);
  EXPECT_NEAR(ranged.height_m, 15.0, 0.01);
  EXPECT_NE(std::string(ranged.detail).find("above the sea"), std::string::npos) << ranged.detail;
}

// Looking above the horizon at a mast 40 m tall 25 km out (past the 30 m pod's 21 km
// refracted horizon): no surface, and the range alone locates it.
TEST(LaserRange, ARayThatMissesTheSeaIsLocatedByTheRange) {
  const Config config = shipConfig();
  const Geolocator locator{config, loadGeoidGrids(config)};
  Eigen::Vector3d target;
  Observation o = lookingAt(locator, 30.0, 25e3, 40.0, target);
  EXPECT_EQ(locator.locate(o).status, Status::NoIntersection);
  o.range_m = rangeTo(locator, o, target);
  const Geolocation ranged = locator.locate(o);
  ASSERT_TRUE(ranged.ok()) << ranged.detail;
  EXPECT_LT((ranged.ecef - target).norm(), 0.01);
  EXPECT_NE(std::string(ranged.detail).find("misses the sea"), std::string::npos) << ranged.detail;
  // Its uncertainty is the range's along the line of sight and the angles' across it.
  EXPECT_GT(ranged.cep95_m, 1.0);
  EXPECT_LT(ranged.cep95_m, 200.0);
}

// A range 300 m past where the line of sight meets the sea: the surface, k or the angles
// are off (or the range). Said, and located by the range alone.
TEST(LaserRange, ARangeThatEndsUnderTheSeaIsSaidAndTheRangeKept) {
  const Config config = shipConfig();
  const Geolocator locator{config, loadGeoidGrids(config)};
  Eigen::Vector3d target;
  Observation o = lookingAt(locator, 200.0, 3e3, 0.0, target);
  const Geolocation surface_only = locator.locate(o);
  o.range_m = rangeTo(locator, o, target) + 300.0;
  const Geolocation ranged = locator.locate(o);
  ASSERT_TRUE(ranged.ok()) << ranged.detail;
  EXPECT_TRUE(ranged.range_disagrees);
  EXPECT_LT(*ranged.range_sea_height_m, -10.0);
  EXPECT_GT((ranged.ecef - surface_only.ecef).norm(), 299.0);
  EXPECT_NEAR((ranged.ecef - target).norm(), 300.0, 0.5);
  EXPECT_NE(std::string(ranged.detail).find("below the sea"), std::string::npos) << ranged.detail;
}

// Looking steeply down the surface is the better of the two: the fusion weighs it so,
// and the fused CEP95 is never worse than either alone.
TEST(LaserRange, TheFusionIsNeverWorseThanEitherSolution) {
  Config config = shipConfig();
  config.sigmas.range_m = 20.0;  // a poor rangefinder
  const Geolocator locator{config, loadGeoidGrids(config)};
  for (double ground : {300.0, 2e3, 8e3}) {
    Eigen::Vector3d target;
    Observation o = lookingAt(locator, 200.0, ground, 0.0, target);
    const Geolocation surface_only = locator.locate(o);
    o.range_m = rangeTo(locator, o, target);
    const Geolocation ranged = locator.locate(o);
    ASSERT_TRUE(ranged.ok() && surface_only.ok());
    EXPECT_LE(ranged.cep95_m, surface_only.cep95_m * (1 + 1e-9)) << ground;
  }
}

TEST(LaserRange, ImpossibleRangesAreInvalidInputWithTheReason) {
  const Config config = shipConfig();
  const Geolocator locator{config, loadGeoidGrids(config)};
  Eigen::Vector3d target;
  Observation o = lookingAt(locator, 30.0, 5e3, 0.0, target);
  for (double bad : {0.0, -5.0, std::nan(""), std::numeric_limits<double>::infinity(), 5e6}) {
    o.range_m = bad;
    const Geolocation r = locator.locate(o);
    EXPECT_EQ(r.status, Status::InvalidInput) << bad;
    EXPECT_NE(std::string(r.detail).find("laser range"), std::string::npos) << r.detail;
  }
}

// The flat-earth baseline stays the seed's method: a range changes nothing there.
TEST(LaserRange, TheFlatEarthModelIgnoresIt) {
  const Config config = shipConfig();
  const Geolocator locator{config, loadGeoidGrids(config)};
  Eigen::Vector3d target;
  Observation o = lookingAt(locator, 200.0, 3e3, 0.0, target);
  const Geolocation flat = locator.locate(o, Model::Aop);
  o.range_m = rangeTo(locator, o, target) + 50.0;
  const Geolocation flat_ranged = locator.locate(o, Model::Aop);
  ASSERT_TRUE(flat.ok() && flat_ranged.ok());
  EXPECT_EQ((flat.ecef - flat_ranged.ecef).norm(), 0.0);
  EXPECT_FALSE(flat_ranged.range_sea_height_m);
}

}  // namespace
}  // namespace sea_target_geolocation
