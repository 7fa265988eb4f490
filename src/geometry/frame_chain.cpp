#include "sea_target_geolocation/geometry/frame_chain.h"


#include <stdexcept>

#include "sea_target_geolocation/core/validation.h"

#include "sea_target_geolocation/geometry/chain.h"
#include "sea_target_geolocation/geometry/rotations.h"

namespace sea_target_geolocation {

Eigen::Matrix3d rfuFromFlu() {
  // FLU x (forward) is RFU y; FLU y (left) is RFU −x; z is shared.
  Eigen::Matrix3d m;
  m << 0, -1, 0,
       1, 0, 0,
       0, 0, 1;
  return m;
}

HeadingPitchRoll insAttitudeFromEnuOrientation(const Eigen::Quaterniond& enu_from_base_link) {
  // ENU ← RFU body = (ENU ← FLU base_link) · (FLU ← RFU).
  const Eigen::Matrix3d enu_from_body = enu_from_base_link.normalized().toRotationMatrix() * rfuFromFlu().transpose();
  return headingPitchRollFromRotation(enu_from_body);
}

Eigen::Matrix3d opticalFromCamera() {
  Eigen::Matrix3d m;
  m << 1, 0, 0,
       0, 0, -1,
       0, 1, 0;
  return m;
}


namespace {

Eigen::Isometry3d pose(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation = Eigen::Vector3d::Zero()) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = rotation;
  t.translation() = translation;
  return t;
}

}  // namespace


FrameChain frameChain(const Config& config, const GeodeticPoint& datum, const InsPose& ins, const PodAngles& pod) {
  if (invalidIns(ins) || invalidPod(pod)) throw std::invalid_argument("INS pose or pod angles out of range");
  const Eigen::Matrix3d flu = rfuFromFlu();
  const Chain chain = rayChain(config, ins, pod);
  FrameChain c;
  Eigen::Vector3d datum_ecef, platform_ecef;
  const Eigen::Matrix3d ecef_from_datum_enu = ecefFromEnu(datum.lat_deg, datum.lon_deg, datum.height_m, datum_ecef);
  const Eigen::Matrix3d ecef_from_platform_enu = ecefFromEnu(ins.lat_deg, ins.lon_deg, ins.height_m, platform_ecef);
  c.earth_from_map = pose(ecef_from_datum_enu, datum_ecef);
  // The INS attitude is relative to the ENU at the platform, which is turned from the
  // map's ENU by the difference of the two positions on the ellipsoid.
  const Eigen::Matrix3d map_from_platform_enu = ecef_from_datum_enu.transpose() * ecef_from_platform_enu;
  c.map_from_base_link = pose(map_from_platform_enu * stageRotation(chain, kInsStage) * flu,
                              ecef_from_datum_enu.transpose() * (platform_ecef - datum_ecef));
  // Every other frame is the FLU twin of its RFU frame in the core: R_flu = Fᵀ·R_rfu·F.
  c.base_link_from_pod_base = pose(flu.transpose() * stageRotation(chain, kInstallationStage) * flu);
  gimbalTransforms(config, pod, c.pod_base_from_pod_pan, c.pod_pan_from_pod_camera);
  // Optical: x right = −y_flu, y down = −z_flu, z forward = x_flu.
  Eigen::Matrix3d optical;
  optical << 0, 0, 1,
             -1, 0, 0,
             0, -1, 0;
  c.pod_camera_from_optical = pose(optical);
  return c;
}

void gimbalTransforms(const Config& config, const PodAngles& pod, Eigen::Isometry3d& pod_base_from_pod_pan,
                      Eigen::Isometry3d& pod_pan_from_pod_camera) {
  const Eigen::Matrix3d flu = rfuFromFlu();
  const Chain chain = rayChain(config, InsPose{}, pod);
  // pod_pan is the frame after the pan step; the tilt and the gimbal roll (which turns
  // the camera about its own forward axis) fold into pod_pan → pod_camera, so that the
  // frame names stay those of the TF tree (docs/ros.md).
  pod_base_from_pod_pan = pose(flu.transpose() * chain[kGimbalStage.begin].rotation() * flu);
  Eigen::Matrix3d pan_from_camera = flu.transpose();
  for (int k = kGimbalStage.begin + 1; k < kGimbalStage.end; ++k) pan_from_camera = pan_from_camera * chain[k].rotation();
  pod_pan_from_pod_camera = pose(pan_from_camera * flu);
}

Eigen::Vector3d opticalRay(const CameraModel& camera, const Pixel& pixel, double focal_mm) {
  // The core's camera ray (x right, y forward, z up) in optical axes (x right, y down,
  // z forward).
  const Eigen::Vector3d c = camera.rayFromPixel(pixel, focal_mm);
  return Eigen::Vector3d(c.x(), -c.z(), c.y()).normalized();
}

Eigen::Matrix3d enuFromCamera(const Eigen::Matrix3d& ecef_from_enu, const Eigen::Matrix3d& earth_from_optical) {
  return ecef_from_enu.transpose() * earth_from_optical * opticalFromCamera();
}

}  // namespace sea_target_geolocation
