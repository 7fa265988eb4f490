#include "sea_target_geolocation/geometry/geodesy.h"

#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/Geodesic.hpp>
#include <GeographicLib/PolygonArea.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <vector>

namespace sea_target_geolocation {

namespace {

const GeographicLib::Geocentric& earth() { return GeographicLib::Geocentric::WGS84(); }

}  // namespace

Eigen::Vector3d ecefFromGeodeticQuick(double lat_deg, double lon_deg, double height_m) {
  static const double a = wgs84EquatorialRadius(), f = wgs84Flattening(), e2 = f * (2.0 - f);
  constexpr double kRad = 3.14159265358979323846 / 180.0;
  const double phi = lat_deg * kRad, lambda = lon_deg * kRad;
  const double sphi = std::sin(phi), cphi = std::cos(phi);
  const double n = a / std::sqrt(1.0 - e2 * sphi * sphi);
  const double r = (n + height_m) * cphi;
  return {r * std::cos(lambda), r * std::sin(lambda), (n * (1.0 - e2) + height_m) * sphi};
}

Eigen::Matrix3d ecefFromEnu(double lat_deg, double lon_deg, double height_m, Eigen::Vector3d& ecef) {
  thread_local std::vector<double> rotation(9);
  earth().Forward(lat_deg, lon_deg, height_m, ecef.x(), ecef.y(), ecef.z(), rotation);
  // GeographicLib stores M row-major: ecef = M · enu.
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(rotation.data());
}

namespace {

GeodeticFrame geographicLibFrame(const Eigen::Vector3d& p) {
  thread_local std::vector<double> rotation(9);
  GeodeticFrame g;
  earth().Reverse(p.x(), p.y(), p.z(), g.lat_deg, g.lon_deg, g.height_m, rotation);
  g.ecef_from_enu = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(rotation.data());
  return g;
}

}  // namespace

namespace {

/// asin(y) for |y| ≤ 1e-3, where the series' next term (5y⁷/112) is below 1e-22.
double smallAsin(double y) {
  const double y2 = y * y;
  return y * (1.0 + y2 * (1.0 / 6.0 + y2 * (3.0 / 40.0)));
}

}  // namespace

GeodeticFrame geodeticFrameFromEcef(const Eigen::Vector3d& p, const GeodeticFrame* near) {
  const double a = earth().EquatorialRadius();
  const double f = earth().Flattening();
  const double e2 = f * (2.0 - f);
  const double rho = std::sqrt(p.x() * p.x() + p.y() * p.y());
  // Near the axis east is ill-defined and the fixed point slows down: the library.
  if (!(rho > 1e3)) return geographicLibFrame(p);
  // (c, s) ∝ (cos φ, sin φ); on the ellipsoid (h = 0) tan φ = z / ((1 − e²)·ρ) exactly.
  double c = (1.0 - e2) * rho, s = p.z();
  double inverse_norm = 1.0 / std::sqrt(c * c + s * s);
  c *= inverse_norm;
  s *= inverse_norm;
  // One pass is at rounding (3 nm) for |h| < 150 m and 11 nm at 1 km; two are at
  // rounding up to 100 km (measured against GeographicLib at 200 000 points per band).
  int passes = 1;
  for (int pass = 0; pass < passes; ++pass) {
    const double w = std::sqrt(1.0 - e2 * s * s);
    // The height along the normal at φ: stationary in φ, so exact to second order.
    const double h = rho * c + p.z() * s - a * w;
    if (pass == 0) {
      if (!(std::abs(h) < kFastGeodeticHeight_m)) return geographicLibFrame(p);
      if (std::abs(h) > 500.0) passes = 2;
    }
    // tan φ = z / (ρ·(1 − e²·N/(N + h))) with N = a/w.
    c = rho * (1.0 - e2 * a / (a + h * w));
    s = p.z();
    inverse_norm = 1.0 / std::sqrt(c * c + s * s);
    c *= inverse_norm;
    s *= inverse_norm;
  }
  GeodeticFrame g;
  g.height_m = rho * c + p.z() * s - a * std::sqrt(1.0 - e2 * s * s);
  const double inverse_rho = 1.0 / rho;
  const double cl = p.x() * inverse_rho, sl = p.y() * inverse_rho;
  // Next to a known frame the angles are that frame's plus the sines of the small
  // differences (their rounding, 1e-16 rad, is 1 nm), two atan2 fewer.
  const double sin_dlat = near ? s * near->ecef_from_enu(2, 1) - c * near->ecef_from_enu(2, 2) : 1.0;
  const double sin_dlon = near ? sl * near->ecef_from_enu(1, 0) + cl * near->ecef_from_enu(0, 0) : 1.0;
  if (near && std::abs(sin_dlat) <= 1e-3 && std::abs(sin_dlon) <= 1e-3 && std::abs(near->lon_deg) < 179.0) {
    g.lat_deg = near->lat_deg + smallAsin(sin_dlat) * (180.0 / M_PI);
    g.lon_deg = near->lon_deg + smallAsin(sin_dlon) * (180.0 / M_PI);
  } else {
    g.lat_deg = std::atan2(s, c) * (180.0 / M_PI);
    g.lon_deg = std::atan2(p.y(), p.x()) * (180.0 / M_PI);
  }
  g.ecef_from_enu << -sl, -s * cl, c * cl,
                      cl, -s * sl, c * sl,
                     0.0, c, s;
  return g;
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

Eigen::Vector2d EquidistantPlane::forward(const GeodeticPoint& p) const {
  double x, y, azimuth, scale;
  projection_.Forward(origin_.lat_deg, origin_.lon_deg, p.lat_deg, p.lon_deg, x, y, azimuth, scale);
  return {x, y};
}

GeodeticPoint EquidistantPlane::reverse(double x_m, double y_m) const {
  double lat, lon, azimuth, scale;
  projection_.Reverse(origin_.lat_deg, origin_.lon_deg, x_m, y_m, lat, lon, azimuth, scale);
  return {lat, lon, 0.0};
}

double geodesicRingArea(const std::vector<GeodeticPoint>& ring) {
  GeographicLib::PolygonArea polygon(GeographicLib::Geodesic::WGS84());
  std::size_t n = ring.size();
  if (n > 1 && ring.front().lat_deg == ring.back().lat_deg && ring.front().lon_deg == ring.back().lon_deg) --n;
  for (std::size_t i = 0; i < n; ++i) polygon.AddPoint(ring[i].lat_deg, ring[i].lon_deg);
  double perimeter = 0.0, area = 0.0;
  polygon.Compute(false, true, perimeter, area);
  return area;
}

}  // namespace sea_target_geolocation
