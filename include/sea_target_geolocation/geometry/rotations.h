/**
 * @file rotations.h
 * @brief Elementary rotations and the heading/pitch/roll Euler form (docs/frames.md),
 * defined once.
 *
 * Ax, Ay, Az are active right-handed rotations: they turn a vector counter-clockwise
 * as seen from the tip of the axis. Angles are radians here; degrees live only at the
 * interfaces (CSV, YAML, CLI).
 */
#pragma once

#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>


namespace sea_target_geolocation {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
constexpr double kRadToDeg = 180.0 / kPi;

inline double deg2rad(double deg) { return deg * kDegToRad; }
inline double rad2deg(double rad) { return rad * kRadToDeg; }

/// The three coordinate axes, used to name an elementary rotation.
enum class Axis { X = 0, Y = 1, Z = 2 };

/// @brief Active rotation by @p angle_rad about @p axis.
inline Eigen::Matrix3d elementaryRotation(Axis axis, double angle_rad) {
  // Same as Eigen::AngleAxisd(angle, unit axis).toRotationMatrix(), without the
  // general Rodrigues arithmetic (this is on the per-observation path).
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  Eigen::Matrix3d r;
  switch (axis) {
    case Axis::X: r << 1, 0, 0, 0, c, -s, 0, s, c; break;
    case Axis::Y: r << c, 0, s, 0, 1, 0, -s, 0, c; break;
    case Axis::Z: r << c, -s, 0, s, c, 0, 0, 0, 1; break;
  }
  return r;
}
inline Eigen::Matrix3d Ax(double a) { return elementaryRotation(Axis::X, a); }
inline Eigen::Matrix3d Ay(double a) { return elementaryRotation(Axis::Y, a); }
inline Eigen::Matrix3d Az(double a) { return elementaryRotation(Axis::Z, a); }

/**
 * @brief The heading/pitch/roll Euler form shared by the INS attitude and the
 * installation rotation (docs/frames.md): `Az(−ψ) · Ax(θ) · Ay(φ)`.
 *
 * Heading ψ is clockwise from north (hence the minus: Az is counter-clockwise), pitch
 * θ is nose-up about the right axis x, roll φ is right-wing-down about the forward
 * axis y. For the INS this is C_enu←body with body = (right, forward, up).
 */
constexpr std::array<Axis, 3> kHeadingPitchRollAxes{Axis::Z, Axis::X, Axis::Y};
constexpr std::array<double, 3> kHeadingPitchRollSense{-1, +1, +1};
inline Eigen::Matrix3d rotationFromHeadingPitchRoll(double heading_rad, double pitch_rad,
                                                    double roll_rad) {
  return elementaryRotation(kHeadingPitchRollAxes[0], kHeadingPitchRollSense[0] * heading_rad) *
         elementaryRotation(kHeadingPitchRollAxes[1], kHeadingPitchRollSense[1] * pitch_rad) *
         elementaryRotation(kHeadingPitchRollAxes[2], kHeadingPitchRollSense[2] * roll_rad);
}

/// Heading (clockwise from y, [0, 2π)), pitch and roll recovered from a rotation
/// built by rotationFromHeadingPitchRoll. Pitch is in [−π/2, π/2].
struct HeadingPitchRoll {
  double heading_rad = 0.0;
  double pitch_rad = 0.0;
  double roll_rad = 0.0;
};
HeadingPitchRoll headingPitchRollFromRotation(const Eigen::Matrix3d& rotation);

/// Wraps an angle in degrees to (−180, 180].
double wrapDeg180(double deg);
/// Wraps an angle in degrees to [0, 360).
double wrapDeg360(double deg);

}  // namespace sea_target_geolocation
