// The shapes the maps and rviz draw: rings at the right distances, the 95 % ellipse on
// its Mahalanobis contour, the camera footprint at the image corners.
#include <GeographicLib/Geodesic.hpp>
#include <GeographicLib/LocalCartesian.hpp>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "sea_target_geolocation/geometry/gimbal.h"
#include "sea_target_geolocation/geometry/map_shapes.h"
#include "sea_target_geolocation/io/geoid_files.h"
#include "support.h"

namespace sea_target_geolocation {
namespace {

const GeodeticPoint kCentre{38.9, 121.6, 2.5};

double distanceTo(const GeodeticPoint& a, const GeodeticPoint& b) {
  return geodesicDistance(a.lat_deg, a.lon_deg, b.lat_deg, b.lon_deg);
}

TEST(MapShapes, CircleIsAClosedRingAtItsRadiusCounterClockwiseFromNorth) {
  const auto ring = circleAround(kCentre, 37.5);
  ASSERT_EQ(ring.size(), 37u);
  EXPECT_EQ(ring.front().lat_deg, ring.back().lat_deg);
  EXPECT_EQ(ring.front().lon_deg, ring.back().lon_deg);
  for (std::size_t k = 0; k < ring.size(); ++k) {
    EXPECT_NEAR(distanceTo(kCentre, ring[k]), 37.5, 1e-6) << k;  // GeographicLib's direct problem: µm
    EXPECT_EQ(ring[k].height_m, kCentre.height_m);
    double s12, azi1, azi2;
    GeographicLib::Geodesic::WGS84().Inverse(kCentre.lat_deg, kCentre.lon_deg, ring[k].lat_deg, ring[k].lon_deg, s12,
                                             azi1, azi2);
    EXPECT_NEAR(std::remainder(azi1 + 10.0 * static_cast<double>(k), 360.0), 0.0, 1e-6) << k;  // 1 µm across at 37 m
  }
  // RFC 7946 §3.1.6 and KML: an outer ring runs counter-clockwise, a positive shoelace
  // area in (lon, lat). The same test fails for the clockwise ring (negative area).
  double twice_area = 0.0;
  for (std::size_t k = 0; k + 1 < ring.size(); ++k) {
    twice_area += ring[k].lon_deg * ring[k + 1].lat_deg - ring[k + 1].lon_deg * ring[k].lat_deg;
  }
  EXPECT_GT(twice_area, 0.0);
  const auto ellipse = errorEllipse95(kCentre, 30.0, 10.0, 0.6);
  twice_area = 0.0;
  for (std::size_t k = 0; k + 1 < ellipse.size(); ++k) {
    twice_area += ellipse[k].lon_deg * ellipse[k + 1].lat_deg - ellipse[k + 1].lon_deg * ellipse[k].lat_deg;
  }
  EXPECT_GT(twice_area, 0.0);
}

/// The ENU offset (east, north) of @p p from the centre.
Eigen::Vector2d offset(const GeodeticPoint& p) {
  const GeographicLib::LocalCartesian local(kCentre.lat_deg, kCentre.lon_deg, kCentre.height_m);
  double e, n, u;
  local.Forward(p.lat_deg, p.lon_deg, p.height_m, e, n, u);
  return {e, n};
}

TEST(MapShapes, EllipseLiesOnThe95PercentContourOfItsCovariance) {
  const double se = 30.0, sn = 10.0, rho = 0.6;
  Eigen::Matrix2d cov;
  cov << se * se, rho * se * sn, rho * se * sn, sn * sn;
  const Eigen::Matrix2d info = cov.inverse();
  const auto ring = errorEllipse95(kCentre, se, sn, rho);
  ASSERT_EQ(ring.size(), 37u);
  const double k2 = -2.0 * std::log(0.05);
  for (const auto& p : ring) {
    const Eigen::Vector2d x = offset(p);
    // The tangent plane is 0.3 mm below the ring 75 m out: 1e-5 of the radius.
    EXPECT_NEAR(x.dot(info * x) / k2, 1.0, 1e-4);
  }
  // The longest radius is the major semi-axis, k·√λmax, within the 10° sampling.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  double longest = 0.0;
  for (const auto& p : ring) longest = std::max(longest, offset(p).norm());
  EXPECT_LE(longest, std::sqrt(k2 * eig.eigenvalues()(1)) + 1e-3);
  EXPECT_GE(longest, 0.95 * std::sqrt(k2 * eig.eigenvalues()(1)));
}

TEST(MapShapes, IsotropicEllipseIsTheCircleOfKSigma) {
  const auto ring = errorEllipse95(kCentre, 12.0, 12.0, 0.0);
  for (const auto& p : ring) EXPECT_NEAR(distanceTo(kCentre, p), kEllipse95Scale * 12.0, 1e-3);
  EXPECT_NEAR(kEllipse95Scale, 2.4477, 1e-4);
}

TEST(MapShapes, DegenerateCovarianceDrawsAThinEllipse) {
  for (const auto& ring : {errorEllipse95(kCentre, 20.0, 0.0, 0.0), errorEllipse95(kCentre, 20.0, 20.0, 1.0),
                           errorEllipse95(kCentre, 0.0, 0.0, 0.0)}) {
    ASSERT_EQ(ring.size(), 37u);
    for (const auto& p : ring) {
      EXPECT_TRUE(std::isfinite(p.lat_deg) && std::isfinite(p.lon_deg));
      EXPECT_LE(distanceTo(kCentre, p), kEllipse95Scale * 20.0 * std::sqrt(2.0) + 1e-3);
    }
  }
  // σ north 0: east and west at k·σe, north and south at k·1 mm (the floor).
  const auto flat = errorEllipse95(kCentre, 20.0, 0.0, 0.0);
  EXPECT_NEAR(distanceTo(kCentre, flat[9]), kEllipse95Scale * 20.0, 1e-3);
  EXPECT_NEAR(distanceTo(kCentre, flat[0]), kEllipse95Scale * 1e-3, 1e-5);
}

TEST(MapShapes, FootprintRingImagesToTheImageBorder) {
  const Config config = test::ellipsoidConfig();
  const Geolocator locator(config, loadGeoidGrids(config));
  const InsPose ins{38.9, 121.6, 1000.0, 30.0, 2.0, -1.0};
  const PoseGeometry down =
      locator.prepare(ins, podAnglesToward(config, ins, Eigen::Vector3d(0.2, 0.1, -1.0).normalized(), 50.0));
  const Footprint footprint = cameraFootprint(locator, down, 4);
  ASSERT_EQ(footprint.ring.size(), 17u);  // 4 an edge, closed
  EXPECT_TRUE(footprint.horizon.empty());
  const double w = config.camera.width_px, h = config.camera.height_px;
  const Pixel corners[] = {{0, 0}, {w, 0}, {w, h}, {0, h}, {0, 0}};
  for (std::size_t c = 0; c < 5; ++c) {
    const GeodeticPoint& p = footprint.ring[4 * c];
    Eigen::Vector3d ecef;
    ecefFromEnu(p.lat_deg, p.lon_deg, p.height_m, ecef);
    const auto pixel = locator.project(down, ecef);
    ASSERT_TRUE(pixel);
    EXPECT_NEAR(pixel->u, corners[c].u, 1e-3) << c;  // (the corners are located to the mm)
    EXPECT_NEAR(pixel->v, corners[c].v, 1e-3) << c;
    EXPECT_NEAR(p.height_m, 0.0, 1e-3);
  }
}

TEST(MapShapes, FootprintAboveTheHorizonIsClosedByTheHorizon) {
  const Config config = test::ellipsoidConfig();
  const Geolocator locator(config, loadGeoidGrids(config));
  const InsPose ins{38.9, 121.6, 150.0, 0.0, 0.0, 0.0};
  // The optical axis 1° down: the image's top edge (v = 0) looks above the horizon.
  const Eigen::Vector3d axis(0.0, std::cos(deg2rad(1.0)), -std::sin(deg2rad(1.0)));
  const PoseGeometry pose = locator.prepare(ins, podAnglesToward(config, ins, axis, 50.0));
  const Footprint footprint = cameraFootprint(locator, pose, 8);
  ASSERT_EQ(footprint.ring.size(), 33u);
  EXPECT_EQ(footprint.ring.front().lat_deg, footprint.ring.back().lat_deg) << "closed";
  ASSERT_GE(footprint.horizon.size(), 9u) << "the top edge at least";
  // The horizon from 150 m is √(2 R h) ≈ 43.7 km away (refraction aside); the points
  // the bisection finds graze the sea just short of it.
  const double horizon_m = std::sqrt(2.0 * 6.371e6 * 150.0);
  for (const GeodeticPoint& p : footprint.horizon) {
    const double d = geodesicDistance(ins.lat_deg, ins.lon_deg, p.lat_deg, p.lon_deg);
    EXPECT_GT(d, 0.9 * horizon_m);
    EXPECT_LT(d, 1.01 * horizon_m);
  }
  // The horizon is one stretch at the end of the ring (before the closing point).
  const GeodeticPoint& last_on_horizon = footprint.horizon.back();
  const GeodeticPoint& before_close = footprint.ring[footprint.ring.size() - 2];
  EXPECT_EQ(last_on_horizon.lat_deg, before_close.lat_deg);
  EXPECT_TRUE(cameraFootprint(locator, PoseGeometry{}).ring.empty());
  // Looking at the sky: nothing of the image is on the sea.
  const Eigen::Vector3d up(0.0, std::cos(deg2rad(20.0)), std::sin(deg2rad(20.0)));
  EXPECT_TRUE(cameraFootprint(locator, locator.prepare(ins, podAnglesToward(config, ins, up, 50.0))).ring.empty());
}

// Through the standard atmosphere the footprint reaches the refracted horizon,
// √(2 R h / (1 − k)) ≈ 46.9 km from 150 m, past the straight ray's 43.7 km.
TEST(MapShapes, TheRefractedFootprintReachesTheRefractedHorizon) {
  Config config = test::ellipsoidConfig();
  config.atmosphere.refraction_k = 0.13;
  const Geolocator locator(config, loadGeoidGrids(config));
  const InsPose ins{38.9, 121.6, 150.0, 0.0, 0.0, 0.0};
  const Eigen::Vector3d axis(0.0, std::cos(deg2rad(1.0)), -std::sin(deg2rad(1.0)));
  const Footprint footprint = cameraFootprint(locator, locator.prepare(ins, podAnglesToward(config, ins, axis, 50.0)), 8);
  ASSERT_GE(footprint.horizon.size(), 9u);
  const double straight_m = std::sqrt(2.0 * 6.371e6 * 150.0), refracted_m = straight_m / std::sqrt(1.0 - 0.13);
  for (const GeodeticPoint& p : footprint.horizon) {
    const double d = geodesicDistance(ins.lat_deg, ins.lon_deg, p.lat_deg, p.lon_deg);
    EXPECT_GT(d, 1.02 * straight_m);
    EXPECT_LT(d, 1.01 * refracted_m);
  }
}

}  // namespace
}  // namespace sea_target_geolocation
