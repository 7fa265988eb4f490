#include "sea_target_geolocation/geodesy.h"

#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/Geodesic.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <vector>

namespace sea_target_geolocation {

namespace {

const GeographicLib::Geocentric& earth() { return GeographicLib::Geocentric::WGS84(); }

}  // namespace

Eigen::Matrix3d ecefFromEnu(double lat_deg, double lon_deg, double height_m, Eigen::Vector3d& ecef) {
  thread_local std::vector<double> rotation(9);
  earth().Forward(lat_deg, lon_deg, height_m, ecef.x(), ecef.y(), ecef.z(), rotation);
  // GeographicLib stores M row-major: ecef = M · enu.
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(rotation.data());
}

double geodesicDistance(double lat1, double lon1, double lat2, double lon2) {
  double distance = 0.0;
  GeographicLib::Geodesic::WGS84().Inverse(lat1, lon1, lat2, lon2, distance);
  return distance;
}

GeodeticPoint geodeticFromEcef(const Eigen::Vector3d& ecef) {
  GeodeticPoint p;
  GeographicLib::Geocentric::WGS84().Reverse(ecef.x(), ecef.y(), ecef.z(), p.lat_deg, p.lon_deg, p.height_m);
  return p;
}

GeodeticEcefPoint geodeticEcefPoint(double lat_deg, double lon_deg, double height_m) {
  GeodeticEcefPoint p{lat_deg, lon_deg, height_m, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  p.up = ecefFromEnu(lat_deg, lon_deg, height_m, p.ecef).col(2);
  return p;
}

double geodesicDistance(const GeodeticEcefPoint& a, const GeodeticEcefPoint& b) {
  const Eigen::Vector3d chord = (b.ecef - b.height_m * b.up) - (a.ecef - a.height_m * a.up);
  const double c2 = chord.squaredNorm();
  if (!(c2 <= kShortGeodesicChord_m * kShortGeodesicChord_m)) {
    return geodesicDistance(a.lat_deg, a.lon_deg, b.lat_deg, b.lon_deg);
  }
  // Normal-section curvature in the chord's direction at the midpoint: Euler's
  // formula κ = cos²α/M + sin²α/N with the meridian and prime-vertical radii
  // M = a(1−e²)/W³, N = a/W, W² = 1 − e²sin²φ, so κ = (W/a)·(cos²α·W²/(1−e²) + sin²α).
  // m is the unnormalised mean normal: east = ẑ × m has length |m|·cos φ and
  // north = m × east |m|²·cos φ, which the ratio for cos²α corrects (two divisions
  // in all: this runs once per detection).
  const Eigen::Vector3d m = a.up + b.up;
  const double m2 = m.squaredNorm();
  const Eigen::Vector3d east(-m.y(), m.x(), 0.0);
  const double ce = chord.dot(east), cn = chord.dot(m.cross(east));
  const double ce2m2 = ce * ce * m2, cn2 = cn * cn;
  const double cos2_azimuth = ce2m2 + cn2 > 0.0 ? cn2 / (ce2m2 + cn2) : 1.0;  // at a pole M = N
  const double f = earth().Flattening();
  const double e2 = f * (2.0 - f);
  const double w2 = 1.0 - e2 * m.z() * m.z() / m2;
  const double curvature =
      std::sqrt(w2) / earth().EquatorialRadius() * (cos2_azimuth * w2 / (1.0 - e2) + 1.0 - cos2_azimuth);
  const double k2c2 = curvature * curvature * c2;
  return std::sqrt(c2) * (1.0 + k2c2 / 24.0 + 3.0 * k2c2 * k2c2 / 640.0);
}

}  // namespace sea_target_geolocation
