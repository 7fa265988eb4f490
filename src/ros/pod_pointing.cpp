#include "sea_target_geolocation/ros/pod_pointing.h"

#include <tf2_eigen/tf2_eigen.h>

#include <cmath>
#include <utility>

#include "sea_target_geolocation/PodState.h"
#include "sea_target_geolocation/bag/conversions.h"
#include "sea_target_geolocation/geometry/frame_chain.h"
#include "sea_target_geolocation/geometry/geodesy.h"

namespace sea_target_geolocation {

PodPointing::PodPointing(ros::NodeHandle& nh, std::string name, const tf2_ros::Buffer& tf, PointFor point_for,
                         NewestInsStamp newest_ins)
    : name_(std::move(name)), tf_(tf), point_for_(std::move(point_for)), newest_ins_(std::move(newest_ins)) {
  service_ = nh.advertiseService("point_pod", &PodPointing::onPointPod, this);
  pub_ = nh.advertise<PodState>("pod_pointing", 10);
  sub_ = nh.subscribe("point_at", 10, &PodPointing::onPointTopic, this);
}

bool PodPointing::onPointPod(PointPod::Request& request, PointPod::Response& response) {
  const std::optional<double> height = std::isfinite(request.height_m) ? std::optional<double>(request.height_m)
                                                                         : std::nullopt;
  const Pointing p = point_for_(seconds(request.stamp), request.lat_deg, request.lon_deg, height);
  response.status = static_cast<std::uint8_t>(p.status);
  response.detail = p.detail;
  if (p.ok()) {
    response.pan_deg = p.pod.pan_deg;
    response.tilt_deg = p.pod.tilt_deg;
    response.focal_mm = p.pod.focal_mm;
  }
  response.slant_range_m = p.slant_range_m;
  response.depression_deg = p.depression_deg;
  return true;
}

void PodPointing::onPointTopic(const geometry_msgs::PointStamped::ConstPtr& msg) {
  try {
    const Eigen::Isometry3d earth_from_frame =
        tf2::transformToEigen(tf_.lookupTransform(frames::kEarth, msg->header.frame_id, msg->header.stamp));
    const GeodeticPoint target =
        geodeticFromEcef(earth_from_frame * Eigen::Vector3d(msg->point.x, msg->point.y, msg->point.z));
    // A point clicked on the scene is on the sea: its height is the surface's.
    const Pointing p = point_for_(0.0, target.lat_deg, target.lon_deg, std::nullopt);
    if (!p.ok()) {
      ROS_WARN_NAMED(name_, "%s: cannot point at %.6f %.6f: %s: %s", name_.c_str(), target.lat_deg, target.lon_deg,
                     statusName(p.status), p.detail);
      return;
    }
    auto out = boost::make_shared<PodState>();
    const std::optional<double> newest = newest_ins_();
    out->header.stamp = newest ? rosTime(*newest) : msg->header.stamp;
    out->header.frame_id = frames::kPodBase;
    out->pan_deg = p.pod.pan_deg;
    out->tilt_deg = p.pod.tilt_deg;
    out->focal_mm = p.pod.focal_mm;
    pub_.publish(out);
    ROS_INFO_NAMED(name_, "%s: to see %.6f %.6f (%.0f m away): pan %.3f°, tilt %.3f°", name_.c_str(), target.lat_deg,
                   target.lon_deg, p.slant_range_m, p.pod.pan_deg, p.pod.tilt_deg);
  } catch (const tf2::TransformException& e) {
    ROS_WARN_NAMED(name_, "%s: point_at: no transform earth ← %s: %s", name_.c_str(), msg->header.frame_id.c_str(),
                   e.what());
  }
}

}  // namespace sea_target_geolocation
