/**
 * @file geodesy.h
 * @brief Points on WGS-84 and the distances between them: geodetic ↔ ECEF, the local
 * ENU frame and tangent planes, geodesics (GeographicLib; a short-line form exact to
 * 1 µm). The package's one facade over GeographicLib (docs/architecture.md).
 */
#pragma once

// The one place GeographicLib is included (besides the geoid grids of surface.h):
// every geodetic computation of the package goes through these.
#include <GeographicLib/AzimuthalEquidistant.hpp>
#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/Geodesic.hpp>
#include <GeographicLib/LocalCartesian.hpp>
#include <Eigen/Core>

#include <vector>

namespace sea_target_geolocation {

/// A surveyed position (geodetic height).
struct GeodeticPoint {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double height_m = 0.0;
};

/// ECEF ← ENU at a geodetic point (ellipsoidal height), and the point itself in ECEF
/// (GeographicLib Geocentric): the one place this is computed.
Eigen::Matrix3d ecefFromEnu(double lat_deg, double lon_deg, double height_m, Eigen::Vector3d& ecef);

/// The geodetic point (ellipsoidal height) of an ECEF position (GeographicLib Geocentric).
GeodeticPoint geodeticFromEcef(const Eigen::Vector3d& ecef);

/// A geodetic point with the local ENU basis there: ecef_from_enu's columns are east,
/// north and up in ECEF.
struct GeodeticFrame {
  double lat_deg, lon_deg, height_m;
  Eigen::Matrix3d ecef_from_enu;
};

/**
 * @brief ECEF → geodetic with the ENU basis, as every ray sample of the locator needs
 * it. Within kFastGeodeticHeight_m of the ellipsoid and away from the polar axis it
 * iterates on the latitude (tan φ = z / (ρ·(1 − e²·N/(N + h))), starting from h = 0),
 * square roots only, one pass below 500 m and two above (each pass shrinks the
 * latitude error by about e²·h/(N + h)); tested equal to GeographicLib's Reverse
 * within 0.1 µm. Elsewhere GeographicLib's Reverse. With @p near, a frame within a
 * few kilometres, latitude and longitude are taken as differences from it (no atan2):
 * Newton's samples along one ray are metres apart.
 */
GeodeticFrame geodeticFrameFromEcef(const Eigen::Vector3d& ecef, const GeodeticFrame* near = nullptr);
constexpr double kFastGeodeticHeight_m = 100e3;

/// WGS-84's equatorial radius (m) and flattening, as GeographicLib defines them.
inline double wgs84EquatorialRadius() { return GeographicLib::Geocentric::WGS84().EquatorialRadius(); }
inline double wgs84Flattening() { return GeographicLib::Geocentric::WGS84().Flattening(); }

/// ECEF of a geodetic point (GeographicLib Geocentric).
inline void ecefFromGeodetic(double lat_deg, double lon_deg, double height_m, Eigen::Vector3d& ecef) {
  GeographicLib::Geocentric::WGS84().Forward(lat_deg, lon_deg, height_m, ecef.x(), ecef.y(), ecef.z());
}

/// The same from radian trigonometry (a fifth of the cost of GeographicLib's exact
/// degree reduction), within 10 nm of it (tested): for comparisons in which nanometres do
/// not matter, such as the tracker's association.
Eigen::Vector3d ecefFromGeodeticQuick(double lat_deg, double lon_deg, double height_m);

/// East, north, up metres on the tangent plane at a geodetic point, and back
/// (GeographicLib LocalCartesian: exact, not a flat-earth approximation).
class TangentPlane {
 public:
  TangentPlane() = default;
  TangentPlane(double lat_deg, double lon_deg, double height_m) : plane_(lat_deg, lon_deg, height_m) {}
  explicit TangentPlane(const GeodeticPoint& origin) : TangentPlane(origin.lat_deg, origin.lon_deg, origin.height_m) {}
  void forward(double lat_deg, double lon_deg, double height_m, double& east, double& north, double& up) const {
    plane_.Forward(lat_deg, lon_deg, height_m, east, north, up);
  }
  void reverse(double east, double north, double up, double& lat_deg, double& lon_deg, double& height_m) const {
    plane_.Reverse(east, north, up, lat_deg, lon_deg, height_m);
  }

 private:
  GeographicLib::LocalCartesian plane_{0.0, 0.0, 0.0};
};

/// The point @p distance_m from (lat1, lon1) along the geodesic leaving at azimuth
/// @p azimuth_deg (clockwise from north), on WGS-84 (GeographicLib Geodesic::Direct).
inline void geodesicDirect(double lat1_deg, double lon1_deg, double azimuth_deg, double distance_m, double& lat2_deg,
                           double& lon2_deg) {
  GeographicLib::Geodesic::WGS84().Direct(lat1_deg, lon1_deg, azimuth_deg, distance_m, lat2_deg, lon2_deg);
}

/// Distance and azimuths (at each end) of the geodesic between two points
/// (GeographicLib Geodesic::Inverse).
inline void geodesicInverse(double lat1_deg, double lon1_deg, double lat2_deg, double lon2_deg, double& distance_m,
                            double& azimuth1_deg, double& azimuth2_deg) {
  GeographicLib::Geodesic::WGS84().Inverse(lat1_deg, lon1_deg, lat2_deg, lon2_deg, distance_m, azimuth1_deg,
                                           azimuth2_deg);
}

/// Geodesic distance on WGS-84 (GeographicLib Geodesic).
double geodesicDistance(double lat1_deg, double lon1_deg, double lat2_deg, double lon2_deg);

/// A point known both ways, as the locator has them: geodetic coordinates, ECEF
/// position and the ellipsoid normal there (the ENU up vector in ECEF).
struct GeodeticEcefPoint {
  double lat_deg, lon_deg, height_m;
  Eigen::Vector3d ecef, up;
};

/**
 * @brief The same geodesic distance between the footpoints (height 0) of @p a and
 * @p b, from their ECEF positions: for footpoints up to kShortGeodesicChord_m apart the
 * chord plus the curvature of the normal section at the midpoint (Euler's formula),
 * s = c·(1 + κ²c²/24 + 3κ⁴c⁴/640), which agrees with GeographicLib to 1 µm (tested
 * from 10 m to 100 km at every latitude and azimuth) at a thirtieth of the cost;
 * longer lines go to GeographicLib.
 */
double geodesicDistance(const GeodeticEcefPoint& a, const GeodeticEcefPoint& b);
constexpr double kShortGeodesicChord_m = 100e3;
/// A geodetic point with its ECEF position and normal (GeographicLib Geocentric).
GeodeticEcefPoint geodeticEcefPoint(double lat_deg, double lon_deg, double height_m);

/**
 * @brief A plane for polygon work on the sea: the azimuthal equidistant projection about
 * @p origin (GeographicLib), x east and y north in metres; distances and azimuths from the
 * origin are exact, and the scale elsewhere is within 1e-5 of 1 up to 50 km from it.
 */
class EquidistantPlane {
 public:
  explicit EquidistantPlane(const GeodeticPoint& origin) : origin_(origin) {}
  Eigen::Vector2d forward(const GeodeticPoint& p) const;
  /// The point at (x, y), at height 0.
  GeodeticPoint reverse(double x_m, double y_m) const;

 private:
  GeodeticPoint origin_;
  GeographicLib::AzimuthalEquidistant projection_{GeographicLib::Geodesic::WGS84()};
};

/// The signed geodesic area (m²) of the polygon through @p ring's points on WGS-84
/// (GeographicLib's PolygonArea; the ring's last point, when it repeats the first, is
/// not taken twice): positive when the ring runs counter-clockwise seen from above.
double geodesicRingArea(const std::vector<GeodeticPoint>& ring);

}  // namespace sea_target_geolocation
