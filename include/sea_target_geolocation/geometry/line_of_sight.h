/**
 * @file line_of_sight.h
 * @brief The camera's line-of-sight attitude in ENU (what the filter of docs/cli.md
 * smooths): the camera frame's heading, pitch and roll, composed from the INS, the
 * installation and the gimbal (docs/frames.md), or given by the filter.
 */
#pragma once

#include <Eigen/Core>

#include "sea_target_geolocation/core/config.h"
#include "sea_target_geolocation/geometry/rotations.h"
#include "sea_target_geolocation/core/pose.h"

namespace sea_target_geolocation {

/// Camera (line-of-sight) attitude in ENU, degrees, in the Euler form of docs/frames.md:
/// C_enu←camera = Az(−heading)·Ax(pitch)·Ay(roll) with the camera's y the optical axis.
struct LosAttitude {
  double heading_deg = 0.0;
  double pitch_deg = 0.0;
  double roll_deg = 0.0;
};

/// A line-of-sight attitude at a time (seconds, image clock): the filter's output.
struct LosSample {
  double stamp = 0.0;
  LosAttitude attitude;
};

LosAttitude losAttitudeFromRotation(const Eigen::Matrix3d& enu_from_camera);
Eigen::Matrix3d rotationFromLosAttitude(const LosAttitude& attitude);
/// The camera attitude the INS, the installation and the gimbal compose (docs/frames.md):
/// what the filter measures.
Eigen::Matrix3d enuFromCamera(const Config& config, const InsPose& ins, const PodAngles& pod);
/// Between two attitudes by slerp (w in [0, 1]).
LosAttitude interpolateLos(const LosAttitude& a, const LosAttitude& b, double w);

}  // namespace sea_target_geolocation
