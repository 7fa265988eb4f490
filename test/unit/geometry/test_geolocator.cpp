// The locator: the worked example, the round trip, sign conventions, intersection edge
// cases, the flat-earth (AOP) baseline, bad input.
#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/Geodesic.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "sea_target_geolocation/geometry/geolocator.h"
#include "sea_target_geolocation/io/geoid_files.h"
#include "support.h"

namespace sea_target_geolocation {
namespace {

using test::distance;
using test::ecefFromGeodetic;

// The exact answer of docs/frames.md, given to 1e-8° (≈ 1 mm): the tolerance below is 1 mm
// plus that rounding.
TEST(WorkedExample, ExactAnswerToOneMillimetre) {
  const Geolocator locator{test::ellipsoidConfig(), loadGeoidGrids(test::ellipsoidConfig())};
  const Geolocation r = locator.locate(test::workedExample());
  ASSERT_TRUE(r.ok()) << r.detail;
  EXPECT_LT(geodesicDistance(r.lat_deg, r.lon_deg, 38.92586764, 121.68299896), 0.001 + 0.0011);
  EXPECT_NEAR(r.height_m, 0.0, 0.001);
  EXPECT_NEAR(r.slant_range_m, 7764.0, 1.0);
}

TEST(WorkedExample, SeedPrintedAnswerWithinTwelveMetres) {
  // The seed rounds the optical-axis angles to 0.01°, which moves it 11.7 m.
  const Geolocator locator{test::ellipsoidConfig(), loadGeoidGrids(test::ellipsoidConfig())};
  const Geolocation r = locator.locate(test::workedExample());
  ASSERT_TRUE(r.ok());
  const double d = geodesicDistance(r.lat_deg, r.lon_deg, 38.92577726, 121.68292988);
  EXPECT_LT(d, 12.0);
  EXPECT_GT(d, 11.0);  // and it really is the rounding, not agreement
}

TEST(WorkedExample, OpticalAxisAttitude) {
  const Geolocator locator{test::ellipsoidConfig(), loadGeoidGrids(test::ellipsoidConfig())};
  const auto o = test::workedExample();
  const PoseGeometry pose = locator.prepare(o.ins, o.pod);
  const Eigen::Vector3d axis = pose.enu_from_camera.col(1);
  EXPECT_NEAR(wrapDeg360(rad2deg(std::atan2(axis.x(), axis.y()))), 29.62, 0.005);
  EXPECT_NEAR(rad2deg(std::asin(axis.z())), 0.74, 0.005);
}

/// The sweep's sign conventions, installation and (every third trial) tide, drawn.
Config sweepConfig(test::Sweep& s, int trial) {
  Config config = test::ellipsoidConfig();
  config.pod.pan = s.uniform(0, 1) < 0.5 ? 1.0 : -1.0;
  config.pod.tilt = s.uniform(0, 1) < 0.5 ? 1.0 : -1.0;
  config.pod.roll = s.uniform(0, 1) < 0.5 ? 1.0 : -1.0;
  config.install = {s.uniform(-180, 180), s.uniform(-30, 30), s.uniform(-30, 30), std::nullopt};
  if (trial % 3 == 0) config.surface.offset_m = s.uniform(-5, 5);
  return config;
}

// A random geometry of the round-trip sweep: a platform, an attitude, an installation,
// sign conventions and a target on the surface that the camera sees.
TEST(RoundTrip, RandomSweepLocatesBackWithinOneMillimetre) {
  test::Sweep s;
  int tested = 0, nadir_like = 0, wrapped_heading = 0, far = 0, large_install = 0, rolled = 0;
  const double special_headings[] = {359.99, 0.01, 0.0, 180.0};
  for (int trial = 0; tested < 1500 && trial < 20000; ++trial) {
    const Config config = sweepConfig(s, trial);
    const Geolocator locator{config, loadGeoidGrids(config)};

    InsPose ins;
    ins.lat_deg = s.uniform(-70, 70);
    ins.lon_deg = s.uniform(-180, 180);
    const double platform_above_surface = std::exp(s.uniform(std::log(20.0), std::log(3000.0)));
    ins.height_m = platform_above_surface + config.surface.offset_m;
    ins.heading_deg = trial % 5 == 0 ? special_headings[trial % 4] : s.uniform(0, 360);
    ins.pitch_deg = s.uniform(-15, 15);
    ins.roll_deg = s.uniform(-25, 25);

    // Target: any azimuth, any ground range from nadir to near the horizon.
    const double horizon = std::sqrt(2 * 6.371e6 * platform_above_surface);
    const double ground = trial % 10 == 0 ? s.uniform(0.5, 20) : s.uniform(0, std::min(30000.0, 0.95 * horizon));
    double lat2, lon2;
    GeographicLib::Geodesic::WGS84().Direct(ins.lat_deg, ins.lon_deg, s.uniform(-180, 180), ground, lat2, lon2);
    const Eigen::Vector3d target = ecefFromGeodetic(lat2, lon2, config.surface.offset_m);
    const double slant = distance(target, ecefFromGeodetic(ins.lat_deg, ins.lon_deg, ins.height_m));
    if (slant < 100.0 || slant > 30000.0) continue;

    // Point the pod near the target, off-centre by up to 80 % of the half field.
    const double focal = s.uniform(25, 150);
    const double half_field = std::atan(0.5 * 512 * 0.015 / focal) * 0.8;
    Eigen::Vector3d aim = test::directionEnu(ins, target);
    aim = (Az(s.uniform(-half_field, half_field)) * Ax(s.uniform(-half_field, half_field)) * aim).normalized();
    PodAngles pod = test::pointAt(config, ins, aim, focal);
    // Half the trials on a three-axis gimbal: the roll turns the image about its centre.
    if (trial % 2 == 0) pod.roll_deg = s.uniform(-180, 180);
    const PoseGeometry pose = locator.prepare(ins, pod);
    ASSERT_TRUE(pose.ok()) << pose.detail;
    const auto pixel = locator.project(pose, target);
    if (!pixel || !locator.camera().contains(*pixel)) continue;

    const Geolocation r = locator.locate(pose, *pixel);
    ASSERT_TRUE(r.ok()) << "trial " << trial << ": " << r.detail;
    EXPECT_LT(distance(r.ecef, target), 0.001) << "trial " << trial << " slant " << slant << " height "
                                                 << ins.height_m << " heading " << ins.heading_deg;
    EXPECT_NEAR(r.height_m, config.surface.offset_m, 0.001);
    ++tested;
    nadir_like += rad2deg(std::asin(-test::directionEnu(ins, target).z())) > 80.0;
    wrapped_heading += ins.heading_deg > 359.0 || ins.heading_deg < 1.0;
    far += slant > 15000.0;
    large_install += std::abs(config.install.heading_deg) > 150.0;
    rolled += std::abs(pod.roll_deg) > 30.0;
  }
  EXPECT_EQ(tested, 1500);
  // The sweep really covers the corners it claims to.
  EXPECT_GT(nadir_like, 20);
  EXPECT_GT(wrapped_heading, 50);
  EXPECT_GT(far, 50);
  EXPECT_GT(large_install, 100);
  EXPECT_GT(rolled, 400);
}

// Level platform looking north, pod pointed 10° down: a simple scene for sign tests.
Observation levelScene() {
  Observation o;
  o.ins = {38.0, 121.0, 500.0, 0.0, 0.0, 0.0};
  // Reference installation (ψ_i = 180°): pan 180° looks forward (north).
  o.pod = {180.0, -10.0, 50.0};
  o.pixel = {320.0, 256.0};
  return o;
}

double bearing(const InsPose& from, const Geolocation& to) {
  double azimuth, azimuth2, s12;
  GeographicLib::Geodesic::WGS84().Inverse(from.lat_deg, from.lon_deg, to.lat_deg, to.lon_deg, s12, azimuth,
                                           azimuth2);
  return azimuth;
}

TEST(Signs, CentrePixelOfLevelSceneLooksAlongTheAxis) {
  const Geolocator locator{test::ellipsoidConfig(), loadGeoidGrids(test::ellipsoidConfig())};
  const Observation o = levelScene();
  const Geolocation r = locator.locate(o);
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(bearing(o.ins, r), 0.0, 1e-6);
  // 500 m above the sea, 10° down: flat earth says 500/tan(10°) = 2835.6 m; the sea
  // drops d²/2R ≈ 0.63 m below the tangent plane there, which the ray meets
  // 0.63/tan(10°) ≈ 3.6 m later. Half a metre covers R varying with direction.
  const double flat = 500.0 / std::tan(deg2rad(10.0));
  EXPECT_NEAR(r.ground_range_m, flat + flat * flat / (2 * 6.37e6) / std::tan(deg2rad(10.0)), 0.5);
  EXPECT_NEAR(r.rayElevationDeg(), -10.0, 1e-9);
}

TEST(Signs, PixelBelowCentreLandsNearer) {
  const Geolocator locator{test::ellipsoidConfig(), loadGeoidGrids(test::ellipsoidConfig())};
  Observation o = levelScene();
  const double centre = locator.locate(o).ground_range_m;
  o.pixel.v = 400.0;
  const double below = locator.locate(o).ground_range_m;
  o.pixel.v = 100.0;
  const double above = locator.locate(o).ground_range_m;
  EXPECT_LT(below, centre - 100.0);
  EXPECT_GT(above, centre + 100.0);
}

TEST(Signs, PixelRightOfCentreLandsRightOfTheLineOfSight) {
  const Geolocator locator{test::ellipsoidConfig(), loadGeoidGrids(test::ellipsoidConfig())};
  Observation o = levelScene();
  const double centre = bearing(o.ins, locator.locate(o));
  o.pixel.u = 500.0;
  const double right = bearing(o.ins, locator.locate(o));
  // Clockwise is to the right when looking along the line of sight.
  EXPECT_GT(wrapDeg180(right - centre), 1.0);
}

TEST(Signs, PositivePanTurnsCounterClockwiseAndPositiveTiltLooksUp) {
  const Geolocator locator{test::ellipsoidConfig(), loadGeoidGrids(test::ellipsoidConfig())};
  Observation o = levelScene();
  const Geolocation base = locator.locate(o);
  o.pod.pan_deg += 5.0;  // ccw seen from above: the bearing decreases
  EXPECT_NEAR(wrapDeg180(bearing(o.ins, locator.locate(o)) - bearing(o.ins, base)), -5.0, 1e-3);
  o = levelScene();
  o.pod.tilt_deg += 2.0;  // up: lands farther
  EXPECT_GT(locator.locate(o).ground_range_m, base.ground_range_m + 500.0);
}

TEST(Signs, HeadingIsClockwiseAndRollRightWingDown) {
  const Geolocator locator{test::ellipsoidConfig(), loadGeoidGrids(test::ellipsoidConfig())};
  Observation o = levelScene();
  o.ins.heading_deg = 90.0;  // nose east → the forward-looking pod looks east
  EXPECT_NEAR(bearing(o.ins, locator.locate(o)), 90.0, 1e-6);
  // Pod looking right (pan 90° cw from forward = 90° here since ψ_i = 180° flips it):
  o = levelScene();
  o.pod.pan_deg = 90.0;  // pod zero azimuth is aft; +90° ccw from aft is right
  o.pod.tilt_deg = 0.0;
  o.ins.roll_deg = 10.0;  // right wing down tips a right-looking level pod 10° down
  const Geolocation r = locator.locate(o);
  ASSERT_TRUE(r.ok()) << r.detail;
  EXPECT_NEAR(r.rayElevationDeg(), -10.0, 1e-9);
  EXPECT_NEAR(bearing(o.ins, r), 90.0, 1e-6);
}

// docs/frames.md: positive gimbal roll turns the camera clockwise about its optical axis as
// seen from behind it (MISB ST 0601's sensor relative roll), so the image's right edge
// dips: a pixel right of centre then looks lower and lands nearer, a pixel above the
// centre swings right. The centre pixel does not move.
TEST(Signs, PositiveGimbalRollIsClockwiseSeenFromBehind) {
  const Geolocator locator{test::ellipsoidConfig(), loadGeoidGrids(test::ellipsoidConfig())};
  Observation o = levelScene();
  const Geolocation centre = locator.locate(o);
  o.pixel.u = 500.0;
  const double right_level = locator.locate(o).ground_range_m;
  o.pod.roll_deg = 10.0;
  const double right_rolled = locator.locate(o).ground_range_m;
  EXPECT_LT(right_rolled, right_level - 100.0);
  o.pod.roll_deg = -10.0;
  EXPECT_GT(locator.locate(o).ground_range_m, right_level + 100.0);
  o = levelScene();
  o.pod.roll_deg = 10.0;
  EXPECT_LT(distance(locator.locate(o).ecef, centre.ecef), 1e-6);
  // 56 px above the centre is 0.96° above the axis (0.84 mm at 50 mm); rolled 10° it
  // swings 0.96°·sin 10° = 0.17° to the right (0.17° of bearing at 10° depression).
  o.pixel.v = 200.0;
  EXPECT_NEAR(wrapDeg180(bearing(o.ins, locator.locate(o)) - bearing(o.ins, centre)), 0.167, 0.01);
  o.pod.roll_deg = -10.0;
  EXPECT_NEAR(wrapDeg180(bearing(o.ins, locator.locate(o)) - bearing(o.ins, centre)), -0.167, 0.01);
  o.pod.roll_deg = 10.0;
  // A pod that counts roll counter-clockwise, fed the negated angle, lands the same.
  Config ccw = test::ellipsoidConfig();
  ccw.pod.roll = -1.0;
  Observation negated = o;
  negated.pod.roll_deg = -10.0;
  EXPECT_LT(distance(Geolocator{ccw, loadGeoidGrids(ccw)}.locate(negated).ecef, locator.locate(o).ecef), 1e-6);
}

TEST(Signs, ConfiguredConventionsAreHonoured) {
  // A pod that reports pan clockwise and tilt positive down, fed the negated angles,
  // must give the same answer as the reference pod.
  Config flipped = test::ellipsoidConfig();
  flipped.pod.pan = -1.0;
  flipped.pod.tilt = -1.0;
  const Geolocator reference{test::ellipsoidConfig(), loadGeoidGrids(test::ellipsoidConfig())}, other{flipped, loadGeoidGrids(flipped)};
  Observation o = test::workedExample();
  const Geolocation a = reference.locate(o);
  o.pod.pan_deg = -o.pod.pan_deg;
  o.pod.tilt_deg = -o.pod.tilt_deg;
  const Geolocation b = other.locate(o);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_LT(distance(a.ecef, b.ecef), 1e-6);
  // And without negating, they disagree by kilometres: the setting is not ignored.
  o = test::workedExample();
  EXPECT_FALSE(other.locate(o).ok() && distance(other.locate(o).ecef, a.ecef) < 100.0);
}

TEST(Intersection, RayAboveHorizonHasNoIntersection) {
  const Geolocator locator{test::ellipsoidConfig(), loadGeoidGrids(test::ellipsoidConfig())};
  Observation o = levelScene();
  o.pod.tilt_deg = 5.0;
  const Geolocation r = locator.locate(o);
  EXPECT_EQ(r.status, Status::NoIntersection);
  EXPECT_STRNE(r.detail, "");
  // Horizontal at the platform is above the horizon too.
  o.pod.tilt_deg = 0.0;
  EXPECT_EQ(locator.locate(o).status, Status::NoIntersection);
}

// Along a grazing ray every point before the returned one must be above the surface:
// the result is the first crossing, never the far one.
TEST(Intersection, GrazingRaysReturnTheFirstCrossing) {
  const Geolocator locator{test::ellipsoidConfig(), loadGeoidGrids(test::ellipsoidConfig())};
  const InsPose ins{10.0, 20.0, 1000.0, 33.0, 0.0, 0.0};
  const Eigen::Vector3d q = ecefFromGeodetic(ins.lat_deg, ins.lon_deg, ins.height_m);
  const PoseGeometry pose = locator.prepare(ins, {0.0, 0.0, 50.0});
  // Geometric horizon dip from 1000 m ≈ 1.015°.
  int hits = 0, misses = 0;
  for (double dip = 0.90; dip <= 1.10; dip += 0.002) {
    const Eigen::Vector3d enu(0.0, std::cos(deg2rad(dip)), -std::sin(deg2rad(dip)));
    const Eigen::Vector3d d = pose.ecef_from_enu * enu;
    const Intersection hit = locator.intersect(q, d, std::nullopt);
    if (!hit.hit) {
      ++misses;
      continue;
    }
    ++hits;
    EXPECT_GT(hit.range_m, 0.0);
    EXPECT_NEAR(hit.height_m, 0.0, 1e-3);
    for (int i = 1; i < 200; ++i) {
      const Eigen::Vector3d p = q + hit.range_m * (i / 200.0) * d;
      double lat, lon, h;
      GeographicLib::Geocentric::WGS84().Reverse(p.x(), p.y(), p.z(), lat, lon, h);
      ASSERT_GT(h, -1e-3) << "dip " << dip << ": crossed the surface before the returned point";
    }
  }
  EXPECT_GT(hits, 10);
  EXPECT_GT(misses, 10);
}

TEST(Intersection, NearRootOfEllipsoidNotTheFarOne) {
  const Geolocator locator{test::ellipsoidConfig(), loadGeoidGrids(test::ellipsoidConfig())};
  const Geolocation r = locator.locate(levelScene());
  ASSERT_TRUE(r.ok());
  EXPECT_LT(r.slant_range_m, 3000.0);  // the far crossing is on the other side of the Earth
  EXPECT_GT(r.slant_range_m, 2800.0);
}

TEST(Intersection, FromBelowASurveyedHeightLooksUp) {
  // A surveyed point on a hill at 300 m seen from a boat: the only forward crossing
  // ascends.
  const Geolocator locator{test::ellipsoidConfig(), loadGeoidGrids(test::ellipsoidConfig())};
  Observation o = levelScene();
  o.ins.height_m = 10.0;
  o.pod.tilt_deg = 5.0;
  o.surface_height_m = 300.0;
  const Geolocation r = locator.locate(o);
  ASSERT_TRUE(r.ok()) << r.detail;
  EXPECT_NEAR(r.height_m, 300.0, 1e-3);
  // Rising 290 m at 5°: 3314.7 m on a flat earth; the curved surface falls away by
  // d²/2R ≈ 0.86 m, so the ray gets there 0.86/tan(5°) ≈ 9.8 m sooner.
  const double flat = 290.0 / std::tan(deg2rad(5.0));
  EXPECT_NEAR(r.ground_range_m, flat - flat * flat / (2 * 6.37e6) / std::tan(deg2rad(5.0)), 0.5);
  o.pod.tilt_deg = -5.0;  // looking down from below it: never reaches it
  EXPECT_EQ(locator.locate(o).status, Status::NoIntersection);
}

// On the ellipsoid itself the intersection takes a closed form instead of the
// iterative ECEF → geodetic conversion. Its point must be what GeographicLib makes of
// it (lat/lon to 1e-11° ≈ 1 µm, height 0 to 10 nm), and raising the surface by
// 0.1 µm sends the same rays down the general path, which must agree to its own
// Newton tolerance (0.1 mm along the ray) and give the same uncertainty to 1 µm (or 1e-8 of it).
TEST(Intersection, ClosedFormOnTheEllipsoidEqualsTheGeneralPath) {
  Config raised = test::ellipsoidConfig();
  raised.surface.offset_m = 1e-7;
  const Geolocator closed{test::ellipsoidConfig(), loadGeoidGrids(test::ellipsoidConfig())}, general{raised, loadGeoidGrids(raised)};
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int located = 0;
  for (int i = 0; i < 2000; ++i) {
    Observation o = levelScene();
    o.ins.lat_deg = -88.0 + 176.0 * unit(rng);
    o.ins.lon_deg = -180.0 + 360.0 * unit(rng);
    o.ins.height_m = 50.0 + 3000.0 * unit(rng);
    o.ins.heading_deg = 360.0 * unit(rng);
    o.pod.pan_deg = -180.0 + 360.0 * unit(rng);
    o.pod.tilt_deg = -89.0 + 88.0 * unit(rng);
    o.pixel = {640.0 * unit(rng), 512.0 * unit(rng)};
    const Geolocation a = closed.locate(o), b = general.locate(o);
    ASSERT_EQ(a.status, b.status) << i;
    if (!a.ok()) continue;
    ++located;
    double lat, lon, h;
    GeographicLib::Geocentric::WGS84().Reverse(a.ecef.x(), a.ecef.y(), a.ecef.z(), lat, lon, h);
    EXPECT_NEAR(a.lat_deg, lat, 1e-11) << i;
    EXPECT_NEAR(a.lon_deg, lon, 1e-11) << i;
    EXPECT_NEAR(h, 0.0, 1e-8) << i;
    EXPECT_LT(distance(a.ecef, b.ecef), 1e-4) << i;
    EXPECT_NEAR(a.ground_range_m, b.ground_range_m, 1e-4);
    // (near the horizon the circle is kilometres wide: 1 µm or 1e-8 of it)
    EXPECT_NEAR(a.sigma_east_m, b.sigma_east_m, 1e-6 + 1e-8 * b.sigma_east_m);
    EXPECT_NEAR(a.sigma_north_m, b.sigma_north_m, 1e-6 + 1e-8 * b.sigma_north_m);
    EXPECT_NEAR(a.cep95_m, b.cep95_m, 1e-6 + 1e-8 * b.cep95_m);
  }
  EXPECT_GT(located, 1500);
}

// Flat earth has no horizon. A ray just below the horizontal met its plane
// thousands of km away with a height of 1e304 and CEP95 0, all "OK".
TEST(Aop, PastTheHorizonThereIsNoFlatEarthAnswer) {
  const Geolocator locator{test::ellipsoidConfig(), loadGeoidGrids(test::ellipsoidConfig())};
  Observation o = levelScene();
  o.ins.height_m = 100.0;  // horizon at 35.7 km
  for (double depression_deg : {0.001, 0.05, 0.1}) {
    o.pod.tilt_deg = -depression_deg;
    const Geolocation flat = locator.locate(o, Model::Aop);
    EXPECT_EQ(flat.status, Status::NoIntersection) << depression_deg;
    EXPECT_STREQ(flat.detail, "flat-earth intersection beyond the horizon");
  }
  o.pod.tilt_deg = -0.2;  // 28.6 km: inside the horizon
  const Geolocation near = locator.locate(o, Model::Aop);
  ASSERT_TRUE(near.ok());
  // The tangent plane there is d²/2R = 64 m above the sea: wrong, as AOP is, but finite.
  EXPECT_NEAR(near.height_m, 28.6e3 * 28.6e3 / (2 * 6.371e6), 2.0);
  EXPECT_GT(near.cep95_m, 0.0);
}

TEST(Aop, AgreesAtShortRangeAndDivergesWithRange) {
  const Geolocator locator{test::ellipsoidConfig(), loadGeoidGrids(test::ellipsoidConfig())};
  Observation o = levelScene();
  o.ins.height_m = 150.0;
  double previous = 0.0;
  for (double range : {500.0, 1000.0, 2000.0, 4000.0, 8000.0}) {
    o.pod.tilt_deg = -rad2deg(std::atan(150.0 / range));
    const Geolocation exact = locator.locate(o, Model::Iesi);
    const Geolocation flat = locator.locate(o, Model::Aop);
    ASSERT_TRUE(exact.ok() && flat.ok());
    const double diff = geodesicDistance(exact.lat_deg, exact.lon_deg, flat.lat_deg, flat.lon_deg);
    // Flat earth ignores the drop d²/2R of the sea below the tangent plane, so it
    // lands short by about drop/tan(depression): 0.07 m at 500 m, 34 m at 4 km.
    const double expected = range * range / (2 * 6.37e6) / (150.0 / range);
    EXPECT_LT(flat.ground_range_m, exact.ground_range_m);
    EXPECT_GT(diff, previous);
    // (first order in drop/height: good to 5 % up to 4 km from 150 m)
    if (range <= 4000.0) {
      EXPECT_NEAR(diff, expected, 0.05 * expected + 0.01) << "range " << range;
    }
    if (range == 500.0) {
      EXPECT_LT(diff, 0.2);
    }
    previous = diff;
  }
}

TEST(GroundRange, LocateReportsTheGeodesicFromPlatformToTarget) {
  const Geolocator locator{test::ellipsoidConfig(), loadGeoidGrids(test::ellipsoidConfig())};
  Observation o = test::workedExample();
  for (double tilt : {-60.0, -5.0, 1.82}) {
    o.pod.tilt_deg = tilt;
    const Geolocation r = locator.locate(o);
    ASSERT_TRUE(r.ok()) << r.detail;
    EXPECT_NEAR(r.ground_range_m, geodesicDistance(o.ins.lat_deg, o.ins.lon_deg, r.lat_deg, r.lon_deg), 1e-6)
        << "tilt " << tilt;
  }
}

TEST(BadInput, InvalidPoseAndPixelGiveInvalidInputWithoutNaN) {
  const Geolocator locator{test::ellipsoidConfig(), loadGeoidGrids(test::ellipsoidConfig())};
  auto expect_invalid = [&](Observation o, const char* what) {
    const Geolocation r = locator.locate(o);
    EXPECT_EQ(r.status, Status::InvalidInput) << what;
    EXPECT_STRNE(r.detail, "") << what;
    for (double v : {r.lat_deg, r.lon_deg, r.height_m, r.slant_range_m, r.sigma_east_m, r.cep95_m}) {
      EXPECT_TRUE(std::isfinite(v)) << what;
    }
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  Observation o = test::workedExample();
  o.ins.lat_deg = 95.0;
  expect_invalid(o, "latitude 95");
  o = test::workedExample();
  o.ins.heading_deg = nan;
  expect_invalid(o, "NaN heading");
  o = test::workedExample();
  o.ins.height_m = inf;
  expect_invalid(o, "inf height");
  o = test::workedExample();
  o.pod.focal_mm = 0.0;
  expect_invalid(o, "focal 0");
  o = test::workedExample();
  o.pod.focal_mm = -50.0;
  expect_invalid(o, "negative focal");
  o = test::workedExample();
  o.pixel.u = 641.0;
  expect_invalid(o, "pixel right of the image");
  o = test::workedExample();
  o.pixel.v = -0.5;
  expect_invalid(o, "pixel above the image");
  o = test::workedExample();
  o.pixel.v = nan;
  expect_invalid(o, "NaN pixel");
  o = test::workedExample();
  o.pod.tilt_deg = 200.0;
  expect_invalid(o, "tilt out of range");
  o = test::workedExample();
  o.surface_height_m = nan;
  expect_invalid(o, "NaN surface height");
}

TEST(BadInput, PixelOnTheImageBorderIsValid) {
  const Geolocator locator{test::ellipsoidConfig(), loadGeoidGrids(test::ellipsoidConfig())};
  Observation o = levelScene();
  o.pixel = {0.0, 512.0};
  EXPECT_TRUE(locator.locate(o).ok());
  o.pixel = {640.0, 0.0};
  EXPECT_TRUE(locator.locate(o).ok());
}

}  // namespace
}  // namespace sea_target_geolocation
