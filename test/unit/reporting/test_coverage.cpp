// The area searched: footprints clipped to the detection band, unions per interval and
// for the flight, geodesic areas in km² against the geometry they must have.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sea_target_geolocation/reporting/coverage.h"

namespace sea_target_geolocation {
namespace {

const GeodeticPoint kPlatform{38.85, 121.64, 300.0};

/// A footprint whose ring is the rectangle [x0, x1] × [y0, y1] km east/north of @p centre.
Footprint rectangle(double x0, double x1, double y0, double y1, const GeodeticPoint& centre = kPlatform) {
  const EquidistantPlane plane(centre);
  Footprint f;
  // Clockwise from the top-left, as cameraFootprint gives an image's border.
  for (const auto& [x, y] : {std::pair{x0, y1}, {x1, y1}, {x1, y0}, {x0, y0}, {x0, y1}}) {
    f.ring.push_back(plane.reverse(1000.0 * x, 1000.0 * y));
  }
  return f;
}

CoverageConfig band(double near_m, double far_m) {
  CoverageConfig c;
  c.detect_range_m = {near_m, far_m};
  c.sample_s = 0.5;
  c.interval_s = 60.0;
  return c;
}

/// Twice the signed area of a ring in lon/lat: positive counter-clockwise.
double shoelace(const CoverageRing& ring) {
  double s = 0.0;
  for (std::size_t i = 0; i + 1 < ring.size(); ++i) {
    s += ring[i].lon_deg * ring[i + 1].lat_deg - ring[i + 1].lon_deg * ring[i].lat_deg;
  }
  return s;
}

TEST(Coverage, AFootprintInsideTheBandIsItsArea) {
  CoverageAccumulator c(band(0.0, 3000.0));
  c.add(0.0, rectangle(-0.5, 0.5, 1.0, 2.0), kPlatform);
  c.finish();
  // 1 km² on the plane; the projection's scale at 2 km is 1 − 5e-8: 0.05 % allowed for
  // the plane's corners and the geodesic edges.
  EXPECT_NEAR(c.totalKm2(), 1.0, 5e-4);
  ASSERT_EQ(c.intervals().size(), 1u);
  EXPECT_NEAR(c.intervals()[0].area_km2, 1.0, 5e-4);
  const CoverageArea total = c.total();
  ASSERT_EQ(total.size(), 1u);
  const CoverageRing& ring = total[0].rings[0];
  EXPECT_GT(shoelace(ring), 0.0) << "RFC 7946: the outer ring counter-clockwise";
  EXPECT_EQ(ring.front().lat_deg, ring.back().lat_deg);
  EXPECT_EQ(ring.front().lon_deg, ring.back().lon_deg);
}

TEST(Coverage, TheBandCutsWhatIsTooNearOrTooFar) {
  // The square 0.1–1.1 km north, minus the 500 m circle under the platform: 1 km² less
  // the circle's segment beyond y = 0.1 km, r² acos(d/r) − d √(r² − d²) = 0.29337 km²
  // (the circle's 72 chords make it 0.0004 km² smaller: 0.002 km² allowed).
  CoverageAccumulator near(band(500.0, 3000.0));
  near.add(0.0, rectangle(-0.5, 0.5, 0.1, 1.1), kPlatform);
  near.finish();
  EXPECT_NEAR(near.totalKm2(), 1.0 - 0.29337, 2e-3);
  ASSERT_EQ(near.total().size(), 1u);
  // Beyond the band: 4-5 km out with a 3 km band is no sea searched.
  CoverageAccumulator far(band(0.0, 3000.0));
  far.add(0.0, rectangle(-0.5, 0.5, 4.0, 5.0), kPlatform);
  far.finish();
  EXPECT_EQ(far.totalKm2(), 0.0);
  EXPECT_EQ(far.empty(), 1u);
  // A footprint looking at the sky (no ring) counts as empty too.
  far.add(1.0, Footprint{}, kPlatform);
  EXPECT_EQ(far.empty(), 2u);
}

TEST(Coverage, OverlapsCountOnceAndEachIntervalSaysWhatIsNew) {
  CoverageAccumulator c(band(0.0, 3000.0));
  c.add(0.0, rectangle(-0.5, 0.5, 1.0, 2.0), kPlatform);
  c.add(10.0, rectangle(0.0, 1.0, 1.0, 2.0), kPlatform);   // half over the first
  c.add(70.0, rectangle(-0.5, 0.5, 1.0, 2.0), kPlatform);  // seen before: nothing new
  c.add(130.0, rectangle(-0.5, 0.5, -2.0, -1.0), kPlatform);  // new sea behind
  c.finish();
  ASSERT_EQ(c.intervals().size(), 3u);
  EXPECT_NEAR(c.intervals()[0].area_km2, 1.5, 1e-3);
  EXPECT_NEAR(c.intervals()[1].area_km2, 0.0, 1e-6);
  EXPECT_NEAR(c.intervals()[2].area_km2, 1.0, 1e-3);
  EXPECT_NEAR(c.totalKm2(), 2.5, 1e-3);
  EXPECT_EQ(c.intervals()[2].start, 120.0);
  EXPECT_EQ(c.total().size(), 2u);  // two pieces of sea
}

TEST(Coverage, AHoleRunsClockwiseAndSubtracts) {
  // A ring of four footprints around an unseen square in the middle.
  CoverageAccumulator c(band(0.0, 3000.0));
  c.add(0.0, rectangle(-1.5, 1.5, 1.0, 1.5), kPlatform);
  c.add(1.0, rectangle(-1.5, 1.5, 2.5, 3.0 - 1e-3), kPlatform);
  c.add(2.0, rectangle(-1.5, -1.0, 1.0, 2.9), kPlatform);
  c.add(3.0, rectangle(1.0, 1.5, 1.0, 2.9), kPlatform);
  c.finish();
  const CoverageArea total = c.total();
  ASSERT_EQ(total.size(), 1u);
  ASSERT_EQ(total[0].rings.size(), 2u);
  EXPECT_GT(shoelace(total[0].rings[0]), 0.0);
  EXPECT_LT(shoelace(total[0].rings[1]), 0.0);
  // The hole 2 km × 1 km, and the 3 km band trims the far corners (x beyond ±1.5 km is
  // not reached): at most 3 × 1.999 − 2 km², less the corners beyond 3 km.
  EXPECT_LT(c.totalKm2(), 3.0 * 1.999 - 2.0);
  EXPECT_GT(c.totalKm2(), 3.0);
}

TEST(Coverage, TakesAFootprintEverySampleInterval) {
  CoverageAccumulator c(band(0.0, 3000.0));
  EXPECT_TRUE(c.due(0.0));
  c.add(0.0, rectangle(-0.5, 0.5, 1.0, 2.0), kPlatform);
  EXPECT_FALSE(c.due(0.3));
  EXPECT_TRUE(c.due(0.5));
}

TEST(Coverage, FilesCarryTheIntervalsAndTheFlight) {
  CoverageAccumulator c(band(0.0, 3000.0));
  c.add(1682906400.0, rectangle(-0.5, 0.5, 1.0, 2.0), kPlatform);
  c.add(1682906470.0, rectangle(-0.5, 0.5, -2.0, -1.0), kPlatform);
  c.finish();
  const std::string g = coverageGeojson(c);
  EXPECT_NE(g.find("\"kind\":\"interval\",\"start\":\"2023-05-01T02:00:00.0Z\""), std::string::npos) << g;
  EXPECT_NE(g.find("\"kind\":\"flight\""), std::string::npos);
  EXPECT_NE(g.find("\"detect_range_m\":[0.0,3000.0]"), std::string::npos);
  const std::string k = coverageKml(c);
  EXPECT_NE(k.find("<TimeSpan><begin>2023-05-01T02:01:00.0Z</begin>"), std::string::npos) << k;
  EXPECT_NE(k.find("area searched, whole flight (2.000 km2"), std::string::npos);
}

}  // namespace
}  // namespace sea_target_geolocation
