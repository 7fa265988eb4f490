#include "sea_target_geolocation/ros/frame_chain.h"

#include <tf2_eigen/tf2_eigen.h>

namespace sea_target_geolocation {

geometry_msgs::TransformStamped transformMessage(const Eigen::Isometry3d& t, const char* parent, const char* child,
                                                 const ros::Time& stamp) {
  geometry_msgs::TransformStamped m = tf2::eigenToTransform(t);
  m.header.frame_id = parent;
  m.header.stamp = stamp;
  m.child_frame_id = child;
  return m;
}

std::vector<geometry_msgs::TransformStamped> staticTransforms(const FrameChain& c) {
  const ros::Time zero(0, 0);
  return {transformMessage(c.earth_from_map, frames::kEarth, frames::kMap, zero),
          transformMessage(c.base_link_from_pod_base, frames::kBaseLink, frames::kPodBase, zero),
          transformMessage(c.pod_camera_from_optical, frames::kPodCamera, frames::kPodCameraOptical, zero)};
}

std::vector<geometry_msgs::TransformStamped> movingTransforms(const FrameChain& c, const ros::Time& stamp) {
  return {transformMessage(c.map_from_base_link, frames::kMap, frames::kBaseLink, stamp),
          transformMessage(c.pod_base_from_pod_pan, frames::kPodBase, frames::kPodPan, stamp),
          transformMessage(c.pod_pan_from_pod_camera, frames::kPodPan, frames::kPodCamera, stamp)};
}

std::optional<Eigen::Isometry3d> latestMapFromEarth(const tf2_ros::Buffer& tf, std::string& error) {
  try {
    return tf2::transformToEigen(tf.lookupTransform(frames::kMap, frames::kEarth, ros::Time(0)));
  } catch (const tf2::TransformException& e) {
    error = e.what();
    return std::nullopt;
  }
}

}  // namespace sea_target_geolocation
