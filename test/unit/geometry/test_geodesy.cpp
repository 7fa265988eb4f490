// The geodesy facade against GeographicLib: the fast ECEF → geodetic frame and the
// short-line geodesic.
#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/Geodesic.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "sea_target_geolocation/geometry/geodesy.h"

namespace sea_target_geolocation {
namespace {

GeodeticEcefPoint pointAt(double lat, double lon, double h) { return geodeticEcefPoint(lat, lon, h); }

// The short-line geodesic against GeographicLib, everywhere on the globe (a tenth of
// the draws within 1° of a pole), both points off the ellipsoid as the platform and
// a raised sea are. Its own error is 0.26 µm at 100 km and falls as s⁵; the 1 µm
// tolerance is above that and the nanometres of Direct/Inverse round-off, and a
// thousand times below the 1 mm that results.csv prints.
TEST(Geodesy, ShortLineGeodesicEqualsGeographicLibToOneMicrometre) {
  const auto& geodesic = GeographicLib::Geodesic::WGS84();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (double longest : {10.0, 1e3, 1e4, 5e4, 0.999 * kShortGeodesicChord_m}) {
    double worst = 0.0;
    for (int i = 0; i < 20000; ++i) {
      double lat1 = -89.9 + 179.8 * unit(rng);
      if (i % 10 == 0) lat1 = (unit(rng) < 0.5 ? -1.0 : 1.0) * (89.0 + unit(rng));
      const double lon1 = -180.0 + 360.0 * unit(rng);
      const double s = longest * (0.5 + 0.5 * unit(rng));
      double lat2, lon2;
      geodesic.Direct(lat1, lon1, 360.0 * unit(rng), s, lat2, lon2);
      double reference;
      geodesic.Inverse(lat1, lon1, lat2, lon2, reference);
      const double fast = geodesicDistance(pointAt(lat1, lon1, 3000.0 * unit(rng)), pointAt(lat2, lon2, -50.0 + 100.0 * unit(rng)));
      worst = std::max(worst, std::abs(fast - reference));
    }
    EXPECT_LT(worst, 1e-6) << "lines up to " << longest << " m";
  }
  // Coincident footpoints (looking straight down) are 0, not NaN.
  EXPECT_EQ(geodesicDistance(pointAt(38.9, 121.6, 300.0), pointAt(38.9, 121.6, 0.0)), 0.0);
  // Past the short-line limit GeographicLib answers: across the antimeridian too.
  for (const auto& [lat2, lon2] : {std::pair{10.0, 179.5}, std::pair{-45.0, -170.0}, std::pair{80.0, 0.0}}) {
    double reference;
    geodesic.Inverse(10.0, -179.5, lat2, lon2, reference);
    EXPECT_EQ(geodesicDistance(pointAt(10.0, -179.5, 100.0), pointAt(lat2, lon2, 0.0)), reference);
  }
}

// Every ray sample goes ECEF → geodetic: the locator's own fast form must be
// GeographicLib's answer, alone and next to an earlier sample. 0.1 µm in position and 1e-12 in the basis are a hundred
// times above the double round-off of 6.4e6 m coordinates (≈ 1 nm) and ten thousand
// times below the millimetre results.csv prints; heights from 2 km under the sea to
// 100 km, every latitude up to the axis, where the library takes over.
TEST(Geodesy, FastGeodeticFrameEqualsGeographicLib) {
  const auto& earth = GeographicLib::Geocentric::WGS84();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double worst_position = 0.0, worst_height = 0.0, worst_basis = 0.0;
  for (int i = 0; i < 200000; ++i) {
    double lat = -90.0 + 180.0 * unit(rng);
    if (i % 10 == 0) lat = (unit(rng) < 0.5 ? -1.0 : 1.0) * (89.9 + 0.1 * unit(rng));
    const double lon = -180.0 + 360.0 * unit(rng);
    const double h = i % 3 == 0 ? -2000.0 + 12000.0 * unit(rng) : -2e3 + 1.2e5 * unit(rng);
    std::vector<double> m(9);
    double x, y, z;
    earth.Forward(lat, lon, h, x, y, z, m);
    const Eigen::Vector3d p(x, y, z);
    double ref_lat, ref_lon, ref_h;
    earth.Reverse(x, y, z, ref_lat, ref_lon, ref_h, m);
    // Every other point as a Newton sample is: next to an earlier one (up to 5 km off).
    GeodeticFrame near;
    const Eigen::Vector3d offset = 5e3 * Eigen::Vector3d(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5);
    if (i % 2 == 1) near = geodeticFrameFromEcef(p + offset);
    const GeodeticFrame fast = geodeticFrameFromEcef(p, i % 2 == 1 ? &near : nullptr);
    const double radius = 6.4e6;
    const double dlon = std::remainder(fast.lon_deg - ref_lon, 360.0);
    worst_position = std::max({worst_position, std::abs(fast.lat_deg - ref_lat) * M_PI / 180.0 * radius,
                               std::abs(dlon) * M_PI / 180.0 * radius * std::cos(ref_lat * M_PI / 180.0)});
    worst_height = std::max(worst_height, std::abs(fast.height_m - ref_h));
    const Eigen::Matrix3d reference = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(m.data());
    worst_basis = std::max(worst_basis, (fast.ecef_from_enu - reference).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst_position, 1e-7);
  EXPECT_LT(worst_height, 1e-7);
  EXPECT_LT(worst_basis, 1e-12);
  // On the axis and far out the library answers (the same numbers exactly).
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.0, 0.0, 6356852.0), Eigen::Vector3d(3e7, 1e7, 2e7),
                                  Eigen::Vector3d(20.0, -10.0, -6356700.0)}) {
    double lat, lon, h;
    earth.Reverse(p.x(), p.y(), p.z(), lat, lon, h);
    const GeodeticFrame g = geodeticFrameFromEcef(p);
    EXPECT_EQ(g.lat_deg, lat);
    EXPECT_EQ(g.lon_deg, lon);
    EXPECT_EQ(g.height_m, h);
  }
}

TEST(Geodesy, QuickEcefIsGeographicLibsWithinTenNanometres) {
  // Every latitude and longitude (the poles, the antimeridian, whole degrees included)
  // and heights from below the sea to an aircraft's.
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> lat(-90.0, 90.0), lon(-180.0, 180.0), h(-100.0, 12000.0);
  double worst = 0.0;
  for (int k = 0; k < 200000; ++k) {
    const double la = k < 180 ? k - 90.0 : lat(rng), lo = k < 360 ? k - 180.0 : lon(rng), he = h(rng);
    Eigen::Vector3d exact;
    ecefFromGeodetic(la, lo, he, exact);
    worst = std::max(worst, (ecefFromGeodeticQuick(la, lo, he) - exact).norm());
  }
  EXPECT_LT(worst, 1e-8);
}

}  // namespace
}  // namespace sea_target_geolocation
