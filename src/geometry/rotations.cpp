#include "sea_target_geolocation/geometry/rotations.h"

#include <algorithm>
#include <cmath>

namespace sea_target_geolocation {

HeadingPitchRoll headingPitchRollFromRotation(const Eigen::Matrix3d& r) {
  // R = Az(−ψ)Ax(θ)Ay(φ). Its second column is the image of the forward axis:
  // (sinψ cosθ, cosψ cosθ, sinθ); its third row is (−cosθ sinφ, sinθ, cosθ cosφ).
  HeadingPitchRoll out;
  out.pitch_rad = std::asin(std::clamp(r(2, 1), -1.0, 1.0));
  out.heading_rad = std::atan2(r(0, 1), r(1, 1));
  if (out.heading_rad < 0.0) out.heading_rad += 2.0 * kPi;
  out.roll_rad = std::atan2(-r(2, 0), r(2, 2));
  return out;
}

double wrapDeg180(double deg) {
  double w = std::fmod(deg, 360.0);
  if (w <= -180.0) w += 360.0;
  if (w > 180.0) w -= 360.0;
  return w;
}

double wrapDeg360(double deg) {
  double w = std::fmod(deg, 360.0);
  if (w < 0.0) w += 360.0;
  if (w >= 360.0) w -= 360.0;
  return w;
}

}  // namespace sea_target_geolocation
