/**
 * @file rotations.h
 * @brief The frames and Euler forms of SPEC §2, defined once.
 *
 * Ax, Ay, Az are active right-handed rotations: they turn a vector counter-clockwise
 * as seen from the tip of the axis. Angles are radians here; degrees live only at the
 * interfaces (CSV, YAML, CLI).
 */
#pragma once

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
 * @brief The seed's heading/pitch/roll Euler form, shared by the INS attitude and the
 * installation rotation (SPEC §2): `Az(−ψ) · Ax(θ) · Ay(φ)`.
 *
 * Heading ψ is clockwise from north (hence the minus: Az is counter-clockwise), pitch
 * θ is nose-up about the right axis x, roll φ is right-wing-down about the forward
 * axis y. For the INS this is C_enu←body with body = (right, forward, up).
 */
inline Eigen::Matrix3d rotationFromHeadingPitchRoll(double heading_rad, double pitch_rad,
                                                    double roll_rad) {
  return Az(-heading_rad) * Ax(pitch_rad) * Ay(roll_rad);
}

/// Heading (clockwise from y, [0, 2π)), pitch and roll recovered from a rotation
/// built by rotationFromHeadingPitchRoll. Pitch is in [−π/2, π/2].
struct HeadingPitchRoll {
  double heading_rad = 0.0;
  double pitch_rad = 0.0;
  double roll_rad = 0.0;
};
HeadingPitchRoll headingPitchRollFromRotation(const Eigen::Matrix3d& rotation);

/// Sign of the pan, tilt and roll angles as reported by a pod (`pod.pan_positive`,
/// `pod.tilt_positive`, `pod.roll_positive`). +1 is the reference pod: pan
/// counter-clockwise seen from above, tilt up, roll clockwise about the optical axis
/// seen from behind the camera (MISB ST 0601's sensor relative roll).
struct GimbalSigns {
  double pan = +1.0;
  double tilt = +1.0;
  double roll = +1.0;
};

/// @brief C_pod_base←camera = Az(s_pan·pan) · Ax(s_tilt·tilt) · Ay(s_roll·roll) (SPEC §2,
/// §10): the roll turns the camera about its optical axis (+y), last.
inline Eigen::Matrix3d podBaseFromCamera(double pan_rad, double tilt_rad, double roll_rad,
                                         const GimbalSigns& signs) {
  return Az(signs.pan * pan_rad) * Ax(signs.tilt * tilt_rad) * Ay(signs.roll * roll_rad);
}

/// Wraps an angle in degrees to (−180, 180].
double wrapDeg180(double deg);
/// Wraps an angle in degrees to [0, 360).
double wrapDeg360(double deg);

}  // namespace sea_target_geolocation
