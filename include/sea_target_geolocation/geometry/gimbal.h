/**
 * @file gimbal.h
 * @brief The gimbal inverted (docs/frames.md): the pan and tilt that point the optical
 * axis along a direction.
 */
#pragma once

#include <Eigen/Core>
#include "sea_target_geolocation/core/config.h"
#include "sea_target_geolocation/core/pose.h"

namespace sea_target_geolocation {

/**
 * @brief Pan and tilt (in the configured sign convention, pan in (−180, 180]) that
 * put the optical axis along @p direction_enu for this INS attitude and the
 * configured installation: the inverse of the chain's gimbal stage (chain.h).
 */
PodAngles podAnglesToward(const Config& config, const InsPose& ins, const Eigen::Vector3d& direction_enu,
                          double focal_mm);

}  // namespace sea_target_geolocation
