/**
 * @file geodesy.h
 * @brief Points on WGS-84 and the distances between them: geodetic ↔ ECEF, the local
 * ENU frame, geodesic distances (GeographicLib; a short-line form exact to 1 µm).
 */
#pragma once

#include <Eigen/Core>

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

}  // namespace sea_target_geolocation
