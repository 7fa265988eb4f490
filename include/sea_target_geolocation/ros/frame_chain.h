/**
 * @file frame_chain.h
 * @brief The core's frame chain (sea_target_geolocation/frame_chain.h) as TF messages.
 */
#pragma once

#include <geometry_msgs/TransformStamped.h>
#include <tf2_ros/buffer.h>

#include <optional>
#include <string>
#include <vector>

#include "sea_target_geolocation/geometry/frame_chain.h"

namespace sea_target_geolocation {

/// The static transforms (earth→map, base_link→pod_base, pod_camera→optical) and the
/// moving ones (map→base_link, pod_base→pod_pan, pod_pan→pod_camera) as messages.
std::vector<geometry_msgs::TransformStamped> staticTransforms(const FrameChain& chain);
std::vector<geometry_msgs::TransformStamped> movingTransforms(const FrameChain& chain, const ros::Time& stamp);

/// One parent ← child transform as a message.
geometry_msgs::TransformStamped transformMessage(const Eigen::Isometry3d& transform, const char* parent,
                                                 const char* child, const ros::Time& stamp);

/// The newest map ← earth (the datum) that @p tf holds, for drawing in `map`; nothing,
/// and the reason in @p error, before the FrameChain has published it.
std::optional<Eigen::Isometry3d> latestMapFromEarth(const tf2_ros::Buffer& tf, std::string& error);

}  // namespace sea_target_geolocation
