/**
 * @file chain.h
 * @brief The ray chain (docs/frames.md) as data: nine elementary rotations, each an axis,
 * a sense and an angle, from ENU down to the camera. Every use of the chain derives from
 * this one table: the camera pose and its Jacobian (Geolocator::prepare), the line of
 * sight's attitude, the TF tree (frame_chain), the KLV sensor angles, calibration's
 * vectors, and the inverse that points the pod (gimbal.h).
 *
 *     C_enu←camera = [Az(−ψ)·Ax(θ)·Ay(φ)]_INS · [Az(−ψ)·Ax(θ)·Ay(φ)]_installation
 *                    · [Az(s_pan·pan)·Ax(s_tilt·tilt)·Ay(s_roll·roll)]_gimbal
 */
#pragma once

#include <array>

#include <Eigen/Core>

#include "sea_target_geolocation/core/config.h"
#include "sea_target_geolocation/core/pose.h"
#include "sea_target_geolocation/geometry/rotations.h"
#include "sea_target_geolocation/geometry/uncertainty.h"

namespace sea_target_geolocation {

/// One elementary rotation of the chain: Axis rotation by sense·angle.
struct ChainStep {
  Axis axis;
  double sense;
  double angle_rad;
  Eigen::Matrix3d rotation() const { return elementaryRotation(axis, sense * angle_rad); }
};

/// The chain's steps, in order from ENU to the camera, one per chain angle of the
/// uncertainty inputs (kInsHeading … kPodRoll).
using Chain = std::array<ChainStep, kChainAngles>;

/// The three stages of the chain, as half-open ranges of steps.
struct ChainStage {
  int begin, end;
};
constexpr ChainStage kInsStage{0, 3};           ///< ENU ← body (INS attitude)
constexpr ChainStage kInstallationStage{3, 6};  ///< body ← pod_base (installation)
constexpr ChainStage kGimbalStage{6, 9};        ///< pod_base ← camera (pan, tilt, roll)
constexpr ChainStage kWholeChain{0, 9};

/// The gimbal's axes: pan about the pod's up axis, tilt about its right axis, then the
/// roll about the optical axis (+y). Their senses come from the configured signs.
constexpr std::array<Axis, 3> kGimbalAxes{Axis::Z, Axis::X, Axis::Y};

/// The chain for an INS attitude, an installation and pod angles with their signs.
Chain rayChain(const InstallConfig& install, const GimbalSigns& signs, const InsPose& ins, const PodAngles& pod);
/// The chain of a configuration (its installation and gimbal signs).
inline Chain rayChain(const Config& config, const InsPose& ins, const PodAngles& pod) {
  return rayChain(config.install, config.pod, ins, pod);
}

/// The product of a stage's rotations, left to right.
Eigen::Matrix3d stageRotation(const Chain& chain, ChainStage stage);

/// C_enu←camera of the whole chain: the three stage rotations multiplied.
Eigen::Matrix3d enuFromCameraRotation(const Chain& chain);

/// The gimbal stage alone (pod_base ← camera), no INS needed.
Eigen::Matrix3d podBaseFromCameraRotation(const GimbalSigns& signs, const PodAngles& pod);

/// ENU ← pod_base: the INS attitude and the installation.
Eigen::Matrix3d enuFromPodBase(const InstallConfig& install, const InsPose& ins);

/**
 * @brief The inverse of the gimbal stage: the pan and tilt (with the configured signs,
 * roll zero) that put the camera's optical axis (+y) along @p direction_pod_base. The
 * gimbal's first two steps are Az then Ax (checked at compile time), so the optical
 * axis Az(a)·Ax(b)·ŷ = (−sin a·cos b, cos a·cos b, sin b).
 */
void gimbalAnglesToward(const GimbalSigns& signs, const Eigen::Vector3d& direction_pod_base, double& pan_deg,
                        double& tilt_deg);

}  // namespace sea_target_geolocation
