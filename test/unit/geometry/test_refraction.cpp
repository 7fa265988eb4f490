// The refracted line of sight: the arc against an independent numerical ray trace
// through air layered by height, the refracted horizon, the inverse, the Jacobian.
#include <GeographicLib/Geocentric.hpp>
#include <gtest/gtest.h>

#include <cmath>

#include "sea_target_geolocation/geometry/geolocator.h"
#include "sea_target_geolocation/geometry/gimbal.h"
#include "sea_target_geolocation/geometry/refraction.h"
#include "sea_target_geolocation/io/geoid_files.h"
#include "ray_trace.h"
#include "support.h"

namespace sea_target_geolocation {
namespace {

constexpr double kLat = 38.86, kLon = 121.64;
using test::RayTrace;

/// ECEF position and the unit direction at @p azimuth_deg, @p elevation_deg there.
void startAt(double height_m, double azimuth_deg, double elevation_deg, Eigen::Vector3d& q, Eigen::Vector3d& d,
             Eigen::Vector3d& up) {
  const Eigen::Matrix3d m = ecefFromEnu(kLat, kLon, height_m, q);
  const double az = deg2rad(azimuth_deg), el = deg2rad(elevation_deg);
  d = m * Eigen::Vector3d(std::sin(az) * std::cos(el), std::cos(az) * std::cos(el), std::sin(el));
  up = m.col(2);
}

// The arc's height along 20 km against the traced ray's, at grazing angles from a mast
// and from an aircraft: the goal is 1 cm (measured: 0.1 mm at most). The arc keeps the curvature and vertical plane
// of its start; the trace follows the air, whose normal turns by s/R along the way.
TEST(Refraction, ArcFollowsTheTracedRayWithinOneCentimetreOverTwentyKilometres) {
  for (double k : {0.13, 0.5, -0.3}) {
    for (double height : {30.0, 200.0, 1000.0}) {
      for (double azimuth : {0.0, 45.0, 90.0, 200.0}) {
        for (double elevation : {-0.5, -0.1, 0.0, 0.3}) {
          Eigen::Vector3d q, d, up;
          startAt(height, azimuth, elevation, q, d, up);
          const SightArc arc = sightArc(q, d, up, k);
          RayTrace trace(q, d, k);
          double worst = 0.0;
          for (int i = 0; i < 4000; ++i) {
            trace.step(5.0);
            worst = std::max(worst, std::abs(trace.heightOf(arc.at(trace.arc())) - trace.heightOf(trace.position())));
          }
          EXPECT_LT(worst, 0.01) << "k " << k << " from " << height << " m, azimuth " << azimuth << ", elevation " << elevation;
        }
      }
    }
  }
}

TEST(Refraction, CoefficientsAreContinuousAndTheirDerivativesTrue) {
  Eigen::Vector3d q, d, up;
  startAt(30.0, 10.0, -0.2, q, d, up);
  for (double s : {1e3, 1e4, 1e5, 1e6}) {
    // Either side of the switch to the series, and the derivative against a difference.
    for (double x : {0.0099999, 0.0100001, 0.3}) {
      SightArc arc = sightArc(q, d, up, 1.0);
      arc.curvature = x / s;
      double a, b, da, db;
      arc.coefficients(s, a, b);
      arc.coefficientsPerCurvature(s, da, db);
      EXPECT_NEAR(a, std::sin(x) / arc.curvature, 1e-12 * s);
      EXPECT_NEAR(b, (1 - std::cos(x)) / arc.curvature, 1e-9 * s * x);
      const double h = 1e-6 * arc.curvature;
      SightArc plus = arc, minus = arc;
      plus.curvature += h;
      minus.curvature -= h;
      double ap, bp, am, bm;
      plus.coefficients(s, ap, bp);
      minus.coefficients(s, am, bm);
      EXPECT_NEAR(da, (ap - am) / (2 * h), 1e-6 * std::abs(da) + 1e-3 * s * s * x * x);
      EXPECT_NEAR(db, (bp - bm) / (2 * h), 1e-6 * std::abs(db));
    }
  }
}

Config refracted(double k) {
  Config config = test::ellipsoidConfig();
  config.atmosphere.refraction_k = k;
  config.sigmas.refraction_k = 0.05;
  return config;
}

/// The observation of the image centre looking along (@p azimuth, @p elevation) from a
/// level platform at @p height.
Observation looking(const Config& config, double height, double azimuth, double elevation) {
  Observation o;
  o.ins = {kLat, kLon, height, 0.0, 0.0, 0.0};
  const double az = deg2rad(azimuth), el = deg2rad(elevation);
  o.pod = podAnglesToward(config, o.ins, Eigen::Vector3d(std::sin(az) * std::cos(el), std::cos(az) * std::cos(el), std::sin(el)), 50.0);
  o.pixel = {config.camera.principalU(), config.camera.principalV()};
  return o;
}

/// The depression (degrees) of the line of sight that lands @p ground_m out, by bisection
/// on the traced ray.
double depressionFor(double height, double ground_m, double k) {
  double lo = 0.0, hi = 10.0;
  for (int i = 0; i < 50; ++i) {
    const double mid = 0.5 * (lo + hi);
    Eigen::Vector3d q, d, up;
    startAt(height, 30.0, -mid, q, d, up);
    RayTrace trace(q, d, k);
    const bool landed = trace.landOn(0.0, 3.0 * ground_m, 20.0);
    const Eigen::Vector3d foot = trace.position();
    double lat, lon, h;
    GeographicLib::Geocentric::WGS84().Reverse(foot.x(), foot.y(), foot.z(), lat, lon, h);
    ((landed && geodesicDistance(kLat, kLon, lat, lon) < ground_m) ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

// The goal: noise-free, with the configuration's k the air's, the located point within
// 0.1 % of the range of where the traced ray meets the sea, out to 0.9 × the refracted
// horizon √(2Rh/(1 − k)), from 30 m and from 200 m. Measured: 2.3 cm at 19 km from 30 m
// and 0.40 m at 49 km from 200 m, 1e-5 of range at most (the arc and the trace differ by
// a tenth of a millimetre in height, which grazing stretches along the sea); the test
// holds 1e-4 of range, ten times inside the goal.
TEST(Refraction, LocatedWhereTheTracedRayMeetsTheSea) {
  const double k = 0.13;
  const Config config = refracted(k);
  const Geolocator locator{config, loadGeoidGrids(config)};
  const Geolocator straight{test::ellipsoidConfig(), loadGeoidGrids(test::ellipsoidConfig())};
  for (double height : {30.0, 200.0}) {
    const double horizon = std::sqrt(2.0 * kRefractionEarthRadius_m * height / (1.0 - k));
    for (double fraction : {0.1, 0.3, 0.5, 0.7, 0.8, 0.9}) {
      const double elevation = -depressionFor(height, fraction * horizon, k);
      Eigen::Vector3d q, d, up;
      startAt(height, 30.0, elevation, q, d, up);
      RayTrace trace(q, d, k);
      ASSERT_TRUE(trace.landOn(0.0, 2.0 * horizon, 1.0));
      const Geolocation r = locator.locate(looking(config, height, 30.0, elevation));
      ASSERT_TRUE(r.ok()) << r.detail;
      const double range = (trace.position() - q).norm();
      EXPECT_LT((r.ecef - trace.position()).norm(), 1e-4 * range) << height << " m, " << fraction << " of the horizon";
      // ... where the straight ray misses by far more (or misses the sea altogether).
      const Geolocation s = straight.locate(looking(config, height, 30.0, elevation));
      if (s.ok() && fraction >= 0.5) {
        EXPECT_GT((s.ecef - trace.position()).norm(), 5e-3 * range);
      }
    }
  }
}

// NO_INTERSECTION only past the refracted horizon: from 30 m the straight ray's horizon
// is 19.6 km, the refracted one 21.0 km (k = 0.13).
TEST(Refraction, ReachesTheSeaOutToTheRefractedHorizonOnly) {
  const double k = 0.13, height = 30.0;
  const Config config = refracted(k);
  const Geolocator locator{config, loadGeoidGrids(config)};
  // The horizon's dip for the arc over a sphere of the ellipsoid's curvature ρ along
  // azimuth 30° (Euler's formula): cos(dip) = R_e / (R_e + h), 1/R_e = 1/ρ − k/R.
  const double f = wgs84Flattening(), e2 = f * (2 - f), w2 = 1 - e2 * std::pow(std::sin(deg2rad(kLat)), 2);
  const double meridian = wgs84EquatorialRadius() * (1 - e2) / std::pow(w2, 1.5), normal = wgs84EquatorialRadius() / std::sqrt(w2);
  const double c2 = std::pow(std::cos(deg2rad(30.0)), 2);
  const double effective = 1.0 / (c2 / meridian + (1 - c2) / normal - k / kRefractionEarthRadius_m);
  const double dip = rad2deg(std::acos(effective / (effective + height)));
  const Geolocation inside = locator.locate(looking(config, height, 30.0, -dip * 1.001));
  ASSERT_TRUE(inside.ok()) << inside.detail;
  EXPECT_GT(inside.ground_range_m, 19.7e3);  // past the straight ray's horizon
  EXPECT_LT(inside.ground_range_m, 21.2e3);
  const Geolocation outside = locator.locate(looking(config, height, 30.0, -dip * 0.999));
  EXPECT_EQ(outside.status, Status::NoIntersection);
  EXPECT_NE(std::string(outside.detail).find("refracted horizon"), std::string::npos) << outside.detail;
}

// project() is locate() backwards along the same arc: a point 15 km out, its pixel,
// located again, to a millimetre; and the pixel moves by what refraction lifts it.
TEST(Refraction, ProjectIsTheInverseOfLocate) {
  const Config config = refracted(0.13);
  const Geolocator locator{config, loadGeoidGrids(config)};
  Observation o = looking(config, 30.0, 30.0, -0.1);
  const PoseGeometry pose = locator.prepare(o.ins, o.pod);
  for (double ground : {2e3, 8e3, 15e3}) {
    GeodeticPoint target;
    geodesicDirect(kLat, kLon, 30.3, ground, target.lat_deg, target.lon_deg);
    Eigen::Vector3d ecef;
    ecefFromGeodetic(target.lat_deg, target.lon_deg, 0.0, ecef);
    const auto pixel = locator.project(pose, ecef);
    ASSERT_TRUE(pixel);
    const Geolocation r = locator.locate(pose, *pixel);
    ASSERT_TRUE(r.ok()) << r.detail;
    EXPECT_LT((r.ecef - ecef).norm(), 1e-3) << ground;
  }
}

// The first-order sensitivities on the arc against central differences of locate(): the
// linearisation error at these steps is below 1 % of each column.
TEST(Refraction, JacobianOnTheArcMatchesDifferences) {
  for (double k : {0.13, 0.0}) {
    Config config = refracted(k);
    config.install = {30.0, 2.0, -3.0, std::nullopt};
    const Geolocator locator{config, loadGeoidGrids(config)};
    Observation o = looking(config, 30.0, 70.0, -0.3);
    o.pixel = {400.0, 300.0};
    const auto j = locator.positionJacobian(o);
    ASSERT_TRUE(j);
    const Geolocation nominal = locator.locate(o);
    ASSERT_TRUE(nominal.ok());
    const TangentPlane local(nominal.lat_deg, nominal.lon_deg, nominal.height_m);
    auto en = [&](const Geolocation& r) {
      double e, n, u;
      local.forward(r.lat_deg, r.lon_deg, r.height_m, e, n, u);
      return Eigen::Vector2d(e, n);
    };
    struct Case { int input; double step; };
    for (const Case c : {Case{kInsHeading, 1e-4}, Case{kPodTilt, 1e-5}, Case{kPixelV, 0.05}, Case{kInsUp, 0.1},
                         Case{kRefractionK, 0.01}, Case{kSurfaceHeight, 0.1}}) {
      auto moved = [&](double sign) {
        Observation p = o;
        Config drawn = config;
        const double step = sign * c.step;
        if (c.input == kInsHeading) p.ins.heading_deg += rad2deg(step);
        if (c.input == kPodTilt) p.pod.tilt_deg += rad2deg(step);
        if (c.input == kPixelV) p.pixel.v += step;
        if (c.input == kInsUp) p.ins.height_m += step;
        if (c.input == kRefractionK) drawn.atmosphere.refraction_k += step;
        if (c.input == kSurfaceHeight) p.surface_height_m = step;
        const Geolocation r = Geolocator(drawn, loadGeoidGrids(drawn)).locate(p);
        EXPECT_TRUE(r.ok());
        return en(r);
      };
      const Eigen::Vector2d numeric = (moved(+1) - moved(-1)) / (2 * c.step);
      EXPECT_LT((numeric - j->col(c.input)).norm(), 0.01 * numeric.norm() + 1e-6)
          << "k " << k << " input " << uncertaintyInputName(c.input) << ": " << numeric.transpose() << " vs "
          << j->col(c.input).transpose();
    }
  }
}

// k = 0 is the straight ray, and a vanishing k tends to it.
TEST(Refraction, VanishingCoefficientIsTheStraightRay) {
  const Config straight = refracted(0.0);
  const Config tiny = refracted(1e-9);
  const Geolocator a{straight, loadGeoidGrids(straight)}, b{tiny, loadGeoidGrids(tiny)};
  const Observation o = looking(straight, 30.0, 30.0, -0.25);
  const Geolocation ra = a.locate(o), rb = b.locate(o);
  ASSERT_TRUE(ra.ok() && rb.ok());
  EXPECT_LT((ra.ecef - rb.ecef).norm(), 1e-4);
  EXPECT_NEAR(ra.cep95_m, rb.cep95_m, 1e-4 * ra.cep95_m);
}

// In a duct (k > 1 here: the ray curves faster than the sea) a level ray comes down.
TEST(Refraction, DuctBringsALevelRayDown) {
  const Config config = refracted(1.5);
  const Geolocator locator{config, loadGeoidGrids(config)};
  const Geolocation r = locator.locate(looking(config, 30.0, 30.0, -0.001));
  ASSERT_TRUE(r.ok()) << r.detail;
  EXPECT_GT(r.ground_range_m, 25e3);
}

}  // namespace
}  // namespace sea_target_geolocation
