// The surface: targets on the geoid plus the offset, the geoid at low depression, MSL
// INS heights converted with ins.geoid whatever the surface, per-observation heights.
#include <gtest/gtest.h>

#include "sea_target_geolocation/geometry/geolocator.h"
#include "sea_target_geolocation/geometry/surface.h"
#include "sea_target_geolocation/io/geoid_files.h"
#include "support.h"

namespace sea_target_geolocation {
namespace {

TEST(Surface, TargetsLieExactlyOnTheGeoidPlusOffset) {
  Config config = test::egm96Config();
  config.surface.offset_m = 0.7;  // tide
  const Geolocator locator{config, loadGeoidGrids(config)};
  const auto geoid = makeGeoidModel("egm96");
  Observation o = test::workedExample();
  for (double u : {10.0, 320.0, 600.0}) {
    for (double v : {400.0, 450.0, 500.0}) {  // v = 300 is above the horizon here
      o.pixel = {u, v};
      const Geolocation r = locator.locate(o);
      ASSERT_TRUE(r.ok()) << r.detail;
      // N is evaluated at the intersection itself (docs/frames.md): the height there equals
      // N(lat, lon) + offset to 1 mm.
      EXPECT_NEAR(r.height_m, geoid->undulation(r.lat_deg, r.lon_deg) + 0.7, 0.001);
    }
  }
}

TEST(Surface, GeoidMattersAtLowDepression) {
  // A 150 m platform over a sea 9 m above the ellipsoid: ignoring N puts it 6 % too
  // high, and a ray 3° down lands ~6 % too far.
  Observation o;
  o.ins = {38.8786, 121.6032, 150.0 + 9.04, 90.0, 0.0, 0.0};
  o.pod = {180.0, -3.0, 50.0};
  o.pixel = {320, 256};
  const Geolocation with = Geolocator{test::egm96Config(), loadGeoidGrids(test::egm96Config())}.locate(o);
  const Geolocation without = Geolocator{test::ellipsoidConfig(), loadGeoidGrids(test::ellipsoidConfig())}.locate(o);
  ASSERT_TRUE(with.ok() && without.ok());
  EXPECT_NEAR(without.ground_range_m / with.ground_range_m, 159.04 / 150.0, 0.01);
}

TEST(Surface, MslHeightReferenceIsConvertedWithTheSameGeoid) {
  Config msl = test::egm96Config();
  msl.ins_height_reference = HeightReference::Msl;
  const Geolocator locator_msl{msl, loadGeoidGrids(msl)}, locator_ellipsoid{test::egm96Config(), loadGeoidGrids(test::egm96Config())};
  const auto geoid = makeGeoidModel("egm96");
  Observation o = test::workedExample();
  const double n = geoid->undulation(o.ins.lat_deg, o.ins.lon_deg);
  const Geolocation from_msl = locator_msl.locate(o);
  Observation shifted = o;
  shifted.ins.height_m += n;  // the same platform given as ellipsoidal height
  const Geolocation from_ellipsoid = locator_ellipsoid.locate(shifted);
  ASSERT_TRUE(from_msl.ok() && from_ellipsoid.ok());
  EXPECT_LT(test::distance(from_msl.ecef, from_ellipsoid.ecef), 0.001);
  // And the conversion is not a no-op: read as ellipsoidal the platform is 9 m lower.
  const Geolocation unshifted = locator_ellipsoid.locate(o);
  ASSERT_TRUE(unshifted.ok());
  EXPECT_GT(test::distance(unshifted.ecef, from_msl.ecef), 100.0);
}

// Found on real MISB data: an MSL INS height with the ellipsoid as the
// surface was taken as ellipsoidal, 9 m (at Dalian) too low. It is converted with
// ins.geoid whatever the surface (docs/frames.md).
TEST(Surface, MslHeightsAreConvertedEvenOverTheEllipsoid) {
  Config msl = test::ellipsoidConfig();
  msl.ins_height_reference = HeightReference::Msl;
  const Geolocator locator_msl{msl, loadGeoidGrids(msl)}, locator_ellipsoid{test::ellipsoidConfig(), loadGeoidGrids(test::ellipsoidConfig())};
  Observation o = test::workedExample();
  const double n = makeGeoidModel("egm96")->undulation(o.ins.lat_deg, o.ins.lon_deg);
  EXPECT_NEAR(n, 9.2, 0.1);  // EGM96 at the platform of the worked example
  EXPECT_NEAR(locator_msl.prepare(o.ins, o.pod).height_m, o.ins.height_m + n, 1e-9);
  Observation shifted = o;
  shifted.ins.height_m += n;
  const Geolocation a = locator_msl.locate(o), b = locator_ellipsoid.locate(shifted);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_LT(test::distance(a.ecef, b.ecef), 0.001);
}

TEST(Surface, PerObservationHeightOverridesTheModel) {
  const Geolocator locator{test::egm96Config(), loadGeoidGrids(test::egm96Config())};
  Observation o = test::workedExample();
  o.surface_height_m = 25.0;
  const Geolocation r = locator.locate(o);
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r.height_m, 25.0, 0.001);
}

}  // namespace
}  // namespace sea_target_geolocation
