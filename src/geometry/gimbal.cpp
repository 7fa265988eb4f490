#include "sea_target_geolocation/gimbal.h"

#include <algorithm>
#include <cmath>

#include "sea_target_geolocation/rotations.h"

namespace sea_target_geolocation {

PodAngles podAnglesToward(const Config& config, const InsPose& ins, const Eigen::Vector3d& direction_enu,
                        double focal_mm) {
  const Eigen::Matrix3d enu_from_pod =
      rotationFromHeadingPitchRoll(deg2rad(ins.heading_deg), deg2rad(ins.pitch_deg), deg2rad(ins.roll_deg)) *
      rotationFromHeadingPitchRoll(deg2rad(config.install.heading_deg), deg2rad(config.install.pitch_deg),
                                   deg2rad(config.install.roll_deg));
  const Eigen::Vector3d d = (enu_from_pod.transpose() * direction_enu).normalized();
  // Optical axis = Az(a)·Ax(b)·ŷ = (−sin a·cos b, cos a·cos b, sin b).
  const double tilt = std::asin(std::clamp(d.z(), -1.0, 1.0));
  const double pan = std::atan2(-d.x(), d.y());
  PodAngles pod;
  pod.pan_deg = rad2deg(pan) * config.pod.pan;
  pod.tilt_deg = rad2deg(tilt) * config.pod.tilt;
  pod.focal_mm = focal_mm;
  return pod;
}

}  // namespace sea_target_geolocation
