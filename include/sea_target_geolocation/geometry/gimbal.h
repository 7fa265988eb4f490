/**
 * @file gimbal.h
 * @brief The gimbal inverted (SPEC §2): the pan and tilt that point the optical axis
 * along a direction.
 */
#pragma once

#include <Eigen/Core>
#include "sea_target_geolocation/config.h"
#include "sea_target_geolocation/pose.h"

namespace sea_target_geolocation {

/**
 * @brief Pan and tilt (in the configured sign convention, pan in (−180, 180]) that
 * put the optical axis along @p direction_enu for this INS attitude and the
 * configured installation. The inverse of the gimbal part of SPEC §2.
 */
PodAngles podAnglesToward(const Config& config, const InsPose& ins, const Eigen::Vector3d& direction_enu,
                        double focal_mm);

}  // namespace sea_target_geolocation
