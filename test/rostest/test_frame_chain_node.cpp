// Under rostest: publish an INS solution and a pod state, look the camera up in TF,
// and compare with the frame chain computed directly (docs/frames.md, docs/ros.md).
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/transform_listener.h>

#include "sea_target_geolocation/InsSolution.h"
#include "sea_target_geolocation/PodState.h"
#include "sea_target_geolocation/geometry/geolocator.h"
#include "sea_target_geolocation/ros/frame_chain.h"
#include "sea_target_geolocation/io/geoid_files.h"

namespace sea_target_geolocation {
namespace {

TEST(FrameChainNodelet, PublishesTheTreeTheCoreAgreesWith) {
  ros::NodeHandle nh;
  ros::Publisher ins_pub = nh.advertise<InsSolution>("ins", 10, true);
  ros::Publisher pod_pub = nh.advertise<PodState>("pod", 10, true);
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);

  const ros::Time stamp(1682906400, 500000000);
  InsSolution ins;
  ins.header.stamp = stamp;
  ins.lat_deg = 38.864295959;
  ins.lon_deg = 121.640563965;
  ins.height_m = 86.9;
  ins.heading_deg = 246.54;
  ins.pitch_deg = -0.22;
  ins.roll_deg = 2.09;
  PodState pod;
  pod.header.stamp = stamp;
  pod.pan_deg = 36.88;
  pod.tilt_deg = 1.82;
  pod.focal_mm = 50.0;

  geometry_msgs::TransformStamped found;
  bool ok = false;
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(20.0);
  while (ros::ok() && ros::WallTime::now() < deadline && !ok) {
    pod_pub.publish(pod);  // pod first: the INS message then carries the gimbal angles
    ros::WallDuration(0.05).sleep();
    ins_pub.publish(ins);
    ros::WallDuration(0.2).sleep();
    try {
      found = buffer.lookupTransform(frames::kEarth, frames::kPodCameraOptical, stamp);
      ok = true;
    } catch (const tf2::TransformException&) {
    }
  }
  ASSERT_TRUE(ok) << "no TF earth → pod_camera_optical within 20 s";

  const Config config;
  const FrameChain chain = frameChain(config, {ins.lat_deg, ins.lon_deg, 0.0},
                                      {ins.lat_deg, ins.lon_deg, ins.height_m, ins.heading_deg, ins.pitch_deg, ins.roll_deg},
                                      {pod.pan_deg, pod.tilt_deg, pod.focal_mm});
  const Eigen::Isometry3d expected = chain.earth_from_map * chain.map_from_base_link * chain.base_link_from_pod_base *
                                     chain.pod_base_from_pod_pan * chain.pod_pan_from_pod_camera *
                                     chain.pod_camera_from_optical;
  const Eigen::Isometry3d got = tf2::transformToEigen(found);
  EXPECT_LT((got.linear() - expected.linear()).norm(), 1e-9);
  EXPECT_LT((got.translation() - expected.translation()).norm(), 1e-6);
  // The optical axis is the core's line of sight of the image centre.
  const Geolocator locator(config, loadGeoidGrids(config));
  const PoseGeometry pose = locator.prepare({ins.lat_deg, ins.lon_deg, ins.height_m, ins.heading_deg, ins.pitch_deg,
                                             ins.roll_deg},
                                            {pod.pan_deg, pod.tilt_deg, pod.focal_mm});
  EXPECT_LT((got.linear() * Eigen::Vector3d::UnitZ() - pose.ecef_from_camera.col(1)).norm(), 1e-9);
}

}  // namespace
}  // namespace sea_target_geolocation

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_frame_chain_node");
  ros::AsyncSpinner spinner(1);
  spinner.start();
  return RUN_ALL_TESTS();
}
