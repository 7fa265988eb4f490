#include "sea_target_geolocation/geometry/chain.h"

#include <algorithm>
#include <cmath>

namespace sea_target_geolocation {

namespace {

void setEuler(Chain& chain, ChainStage stage, double heading_deg, double pitch_deg, double roll_deg) {
  const std::array<double, 3> angle{heading_deg, pitch_deg, roll_deg};
  for (int i = 0; i < 3; ++i) {
    chain[stage.begin + i] = {kHeadingPitchRollAxes[i], kHeadingPitchRollSense[i], deg2rad(angle[i])};
  }
}

void setGimbal(Chain& chain, const GimbalSigns& signs, const PodAngles& pod) {
  const std::array<double, 3> sense{signs.pan, signs.tilt, signs.roll};
  const std::array<double, 3> angle{pod.pan_deg, pod.tilt_deg, pod.roll_deg};
  for (int i = 0; i < 3; ++i) chain[kGimbalStage.begin + i] = {kGimbalAxes[i], sense[i], deg2rad(angle[i])};
}

}  // namespace

Chain rayChain(const InstallConfig& install, const GimbalSigns& signs, const InsPose& ins, const PodAngles& pod) {
  Chain chain{};
  setEuler(chain, kInsStage, ins.heading_deg, ins.pitch_deg, ins.roll_deg);
  setEuler(chain, kInstallationStage, install.heading_deg, install.pitch_deg, install.roll_deg);
  setGimbal(chain, signs, pod);
  return chain;
}

Eigen::Matrix3d stageRotation(const Chain& chain, ChainStage stage) {
  Eigen::Matrix3d r = chain[stage.begin].rotation();
  for (int k = stage.begin + 1; k < stage.end; ++k) r = r * chain[k].rotation();
  return r;
}

Eigen::Matrix3d enuFromCameraRotation(const Chain& chain) {
  return stageRotation(chain, kInsStage) * stageRotation(chain, kInstallationStage) *
         stageRotation(chain, kGimbalStage);
}

Eigen::Matrix3d podBaseFromCameraRotation(const GimbalSigns& signs, const PodAngles& pod) {
  Chain chain{};
  setGimbal(chain, signs, pod);
  return stageRotation(chain, kGimbalStage);
}

Eigen::Matrix3d enuFromPodBase(const InstallConfig& install, const InsPose& ins) {
  const Chain chain = rayChain(install, GimbalSigns{}, ins, PodAngles{});
  return stageRotation(chain, kInsStage) * stageRotation(chain, kInstallationStage);
}

void gimbalAnglesToward(const GimbalSigns& signs, const Eigen::Vector3d& direction_pod_base, double& pan_deg,
                        double& tilt_deg) {
  static_assert(kGimbalAxes[0] == Axis::Z && kGimbalAxes[1] == Axis::X && kGimbalAxes[2] == Axis::Y,
                "the inverse below is that of pan about z, then tilt about x, roll about the optical axis y");
  const Eigen::Vector3d d = direction_pod_base.normalized();
  const double tilt = std::asin(std::clamp(d.z(), -1.0, 1.0));
  const double pan = std::atan2(-d.x(), d.y());
  pan_deg = rad2deg(pan) * signs.pan;
  tilt_deg = rad2deg(tilt) * signs.tilt;
}

}  // namespace sea_target_geolocation
