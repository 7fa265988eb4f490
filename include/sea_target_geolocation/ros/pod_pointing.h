/**
 * @file pod_pointing.h
 * @brief The Geolocator's reverse question (docs/ros.md, "Pixels and pointing"): the
 * service `point_pod` (PointPod.srv: a lat/lon → the pan and tilt that put it at the
 * image centre, pointing.h) and the topic `point_at` (geometry_msgs/PointStamped in any
 * TF frame — rviz's "Publish Point" gives one in map — for the newest INS pose), whose
 * answer goes out on `pod_pointing` (PodState: the pan/tilt a pod controller should
 * take) and in the log. The INS pose and focal length come from the Geolocator.
 */
#pragma once

#include <geometry_msgs/PointStamped.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>

#include <functional>
#include <optional>
#include <string>

#include "sea_target_geolocation/PointPod.h"
#include "sea_target_geolocation/geometry/pointing.h"

namespace sea_target_geolocation {

class PodPointing {
 public:
  /// The answer for the INS pose at a stamp (≤ 0: the newest INS message) and the newest
  /// focal length: the Geolocator's.
  using PointFor = std::function<Pointing(double t, double lat_deg, double lon_deg, std::optional<double> height_m)>;
  /// The newest INS stamp, if any (the stamp of what `pod_pointing` publishes).
  using NewestInsStamp = std::function<std::optional<double>()>;

  PodPointing(ros::NodeHandle& nh, std::string name, const tf2_ros::Buffer& tf, PointFor point_for,
              NewestInsStamp newest_ins);

 private:
  bool onPointPod(PointPod::Request& request, PointPod::Response& response);
  void onPointTopic(const geometry_msgs::PointStamped::ConstPtr& msg);

  std::string name_;
  const tf2_ros::Buffer& tf_;
  PointFor point_for_;
  NewestInsStamp newest_ins_;
  ros::ServiceServer service_;
  ros::Publisher pub_;
  ros::Subscriber sub_;
};

}  // namespace sea_target_geolocation
