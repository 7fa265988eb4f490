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

}  // namespace sea_target_geolocation
