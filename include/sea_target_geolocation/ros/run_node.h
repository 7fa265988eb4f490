/**
 * @file run_node.h
 * @brief Each nodelet's job also runs as a plain node: the same class, constructed on
 * the node's handles, spun on one thread (like a nodelet's single-threaded queue).
 */
#pragma once

#include <ros/ros.h>

#include <exception>
#include <memory>

namespace sea_target_geolocation {

template <typename Job>
int runNode(int argc, char** argv, const char* default_name) {
  ros::init(argc, argv, default_name);
  ros::NodeHandle nh, pnh("~");
  std::unique_ptr<Job> job;
  try {
    job = std::make_unique<Job>(nh, pnh, ros::this_node::getName());
  } catch (const std::exception& e) {
    ROS_FATAL("%s: %s", ros::this_node::getName().c_str(), e.what());
    return 1;
  }
  ros::spin();
  return 0;
}

}  // namespace sea_target_geolocation
