#include "sea_target_geolocation/geometry/gimbal.h"

#include "sea_target_geolocation/geometry/chain.h"

namespace sea_target_geolocation {

PodAngles podAnglesToward(const Config& config, const InsPose& ins, const Eigen::Vector3d& direction_enu,
                          double focal_mm) {
  PodAngles pod;
  gimbalAnglesToward(config.pod, enuFromPodBase(config.install, ins).transpose() * direction_enu, pod.pan_deg,
                     pod.tilt_deg);
  pod.focal_mm = focal_mm;
  return pod;
}

}  // namespace sea_target_geolocation
