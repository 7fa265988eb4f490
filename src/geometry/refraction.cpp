#include "sea_target_geolocation/geometry/refraction.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace sea_target_geolocation {

namespace {

// Below this κs the series are used: their first omitted terms are x⁸/8! relative,
// under 1e-16 for x < 0.01 (a ray of 500 km at k = 1).
constexpr double kSeriesBelow = 1e-2;
// The series' coefficients as products (a division by a constant stays a division).
constexpr double k1_2 = 1.0 / 2, k1_3 = 1.0 / 3, k1_6 = 1.0 / 6, k1_8 = 1.0 / 8, k1_12 = 1.0 / 12, k1_20 = 1.0 / 20,
                 k1_30 = 1.0 / 30, k1_42 = 1.0 / 42, k1_56 = 1.0 / 56, k1_144 = 1.0 / 144, k1_840 = 1.0 / 840;

}  // namespace

void SightArc::coefficients(double s, double& a, double& b) const {
  const double x = curvature * s;
  if (std::abs(x) < kSeriesBelow) {
    const double x2 = x * x;
    a = s * (1.0 - x2 * k1_6 * (1.0 - x2 * k1_20 * (1.0 - x2 * k1_42)));
    b = s * x * k1_2 * (1.0 - x2 * k1_12 * (1.0 - x2 * k1_30 * (1.0 - x2 * k1_56)));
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
    da = s2 * x * (-k1_3 + x2 * (k1_30 - x2 * k1_840));
    db = s2 * (k1_2 - x2 * (k1_8 - x2 * k1_144));
    return;
  }
  da = s2 * (x * std::cos(x) - std::sin(x)) / (x * x);
  db = s2 * (x * std::sin(x) - (1.0 - std::cos(x))) / (x * x);
}

SightArc::Motion SightArc::motionAt(double s) const {
  Motion m;
  coefficients(s, m.a, m.b);
  double da, db;
  coefficientsPerCurvature(s, da, db);
  m.per_curvature = da * direction + db * down;
  // With δd ⊥ d, down·δv = (up·d)·(down·δd), so a·δd + b·δn + ∂p/∂κ·δκ is
  // (a + b·ud/sin z)·δd + (b/sin z)·(up·δd)·d + (down·δd)·(k/R·ud·∂p/∂κ − b·ud/sin z·down).
  m.turn_along = m.a;
  if (sin_zenith > 1e-12) {
    const double ud = up.dot(direction), b_over = m.b / sin_zenith;
    m.turn_along += b_over * ud;
    m.turn_up = b_over;
    m.turn_down = k / kRefractionEarthRadius_m * ud * m.per_curvature - b_over * ud * down;
  }
  return m;
}

Eigen::Vector3d SightArc::turned(const Motion& m, const Eigen::Vector3d& dd) const {
  return m.turn_along * dd + (m.turn_up * up.dot(dd)) * direction + down.dot(dd) * m.turn_down;
}

Eigen::Vector3d SightArc::at(double s) const {
  double a, b;
  coefficients(s, a, b);
  return start + a * direction + b * down;
}

Eigen::Vector3d SightArc::tangent(double s) const {
  const double x = curvature * s;
  if (std::abs(x) < kSeriesBelow) {  // cos and sin by their series, as a and b
    const double x2 = x * x;
    return (1.0 - x2 * k1_2 * (1.0 - x2 * k1_12 * (1.0 - x2 * k1_30))) * direction +
           x * (1.0 - x2 * k1_6 * (1.0 - x2 * k1_20 * (1.0 - x2 * k1_42))) * down;
  }
  return std::cos(x) * direction + std::sin(x) * down;
}

SightArc sightArc(const Eigen::Vector3d& start, const Eigen::Vector3d& direction, const Eigen::Vector3d& up, double k) {
  SightArc arc;
  arc.start = start;
  arc.direction = direction;
  arc.up = up;
  arc.k = k;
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
