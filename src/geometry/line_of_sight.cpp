#include "sea_target_geolocation/geometry/line_of_sight.h"

#include <Eigen/Geometry>

#include "sea_target_geolocation/geometry/chain.h"

namespace sea_target_geolocation {

Eigen::Matrix3d enuFromCamera(const Config& config, const InsPose& ins, const PodAngles& pod) {
  return enuFromCameraRotation(rayChain(config, ins, pod));
}

LosAttitude losAttitudeFromRotation(const Eigen::Matrix3d& r) {
  const auto hpr = headingPitchRollFromRotation(r);
  return {rad2deg(hpr.heading_rad), rad2deg(hpr.pitch_rad), rad2deg(hpr.roll_rad)};
}

Eigen::Matrix3d rotationFromLosAttitude(const LosAttitude& a) {
  return rotationFromHeadingPitchRoll(deg2rad(a.heading_deg), deg2rad(a.pitch_deg), deg2rad(a.roll_deg));
}

LosAttitude interpolateLos(const LosAttitude& a, const LosAttitude& b, double w) {
  const Eigen::Quaterniond qa(rotationFromLosAttitude(a)), qb(rotationFromLosAttitude(b));
  return losAttitudeFromRotation(qa.slerp(w, qb).toRotationMatrix());
}

}  // namespace sea_target_geolocation
