#include "sea_target_geolocation/geometry/refraction.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace sea_target_geolocation {

namespace {

// Below this κs the series are used: their first omitted terms are x⁸/8! relative,
// under 1e-16 for x < 0.01 (a ray of 500 km at k = 1).
constexpr double kSeriesBelow = 1e-2;

}  // namespace

void SightArc::coefficients(double s, double& a, double& b) const {
  const double x = curvature * s;
  if (std::abs(x) < kSeriesBelow) {
    const double x2 = x * x;
    a = s * (1.0 - x2 / 6.0 * (1.0 - x2 / 20.0 * (1.0 - x2 / 42.0)));
    b = s * x / 2.0 * (1.0 - x2 / 12.0 * (1.0 - x2 / 30.0 * (1.0 - x2 / 56.0)));
    return;
  }
  a = std::sin(x) / curvature;
  const double half = std::sin(0.5 * x);
  b = 2.0 * half * half / curvature;
}

void SightArc::coefficientsPerCurvature(double s, double& da, double& db) const {
  const double x = curvature * s, s2 = s * s;
  if (std::abs(x) < kSeriesBelow) {
    // d/dκ of the series above: s²·(−x/3 + x³/30 − x⁵/840), s²·(1/2 − x²/8 + x⁴/144).
    const double x2 = x * x;
    da = s2 * x * (-1.0 / 3.0 + x2 * (1.0 / 30.0 - x2 / 840.0));
    db = s2 * (0.5 - x2 * (1.0 / 8.0 - x2 / 144.0));
    return;
  }
  da = s2 * (x * std::cos(x) - std::sin(x)) / (x * x);
  db = s2 * (x * std::sin(x) - (1.0 - std::cos(x))) / (x * x);
}

Eigen::Vector3d SightArc::at(double s) const {
  double a, b;
  coefficients(s, a, b);
  return start + a * direction + b * down;
}

Eigen::Vector3d SightArc::tangent(double s) const {
  const double x = curvature * s;
  return std::cos(x) * direction + std::sin(x) * down;
}

SightArc sightArc(const Eigen::Vector3d& start, const Eigen::Vector3d& direction, const Eigen::Vector3d& up, double k) {
  SightArc arc;
  arc.start = start;
  arc.direction = direction;
  // The horizontal part of the direction, reversed: away from up, perpendicular to d.
  const Eigen::Vector3d horizontal_up = up - up.dot(direction) * direction;
  arc.sin_zenith = horizontal_up.norm();
  // Straight down (or up) there is no vertical plane, and no bending either.
  if (!(arc.sin_zenith > 1e-12)) return arc;
  arc.down = -horizontal_up / arc.sin_zenith;
  arc.per_k = arc.sin_zenith / kRefractionEarthRadius_m;
  arc.curvature = k * arc.per_k;
  return arc;
}

Eigen::Vector3d departureToward(const Eigen::Vector3d& chord, const Eigen::Vector3d& up, double k) {
  const double length = chord.norm();
  if (k == 0.0 || !(length > 0.0)) return chord / length;
  const Eigen::Vector3d c = chord / length;
  const Eigen::Vector3d lift = up - up.dot(c) * c;  // in the vertical plane, perpendicular to the chord
  const double lift_norm = lift.norm();
  if (!(lift_norm > 1e-12)) return c;
  const Eigen::Vector3d m = lift / lift_norm;
  Eigen::Vector3d d = c;
  for (int pass = 0; pass < 3; ++pass) {
    const double sin_zenith = (up - up.dot(d) * d).norm();
    const double half_angle = std::asin(std::clamp(0.5 * k * sin_zenith / kRefractionEarthRadius_m * length, -1.0, 1.0));
    d = std::cos(half_angle) * c + std::sin(half_angle) * m;
  }
  return d;
}

}  // namespace sea_target_geolocation
