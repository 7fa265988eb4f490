#include "sea_target_geolocation/ros/geolocator_markers.h"

#include <algorithm>

#include "sea_target_geolocation/geometry/map_shapes.h"
#include "sea_target_geolocation/ros/frame_chain.h"
#include "sea_target_geolocation/ros/markers.h"

namespace sea_target_geolocation {

GeolocatorMarkers::GeolocatorMarkers(ros::NodeHandle& nh, const ros::NodeHandle& pnh, const Geolocator& locator,
                                     const tf2_ros::Buffer& tf)
    : locator_(locator), tf_(tf) {
  pnh.param("markers", enabled_, true);
  pnh.param("marker_scale", scale_, 1.0);
  pnh.param("labels", labels_, labels_);
  double rate_hz = 10.0;
  pnh.param("marker_rate_hz", rate_hz, rate_hz);
  int track = 2000;
  pnh.param("track_length", track, track);
  track_length_ = static_cast<std::size_t>(std::max(2, track));
  pub_ = nh.advertise<visualization_msgs::MarkerArray>("markers", 10);
  if (enabled_ && rate_hz > 0) timer_ = nh.createWallTimer(ros::WallDuration(1.0 / rate_hz), &GeolocatorMarkers::onTimer, this);
}

void GeolocatorMarkers::image(const TargetGeolocationArray::ConstPtr& results, const PoseGeometry& pose) {
  if (pose.ok()) {
    track_ecef_.push_back(pose.ecef);
    while (track_ecef_.size() > track_length_) track_ecef_.pop_front();
  }
  latest_ = Latest{results, pose, latest_.sequence + 1};
}

void GeolocatorMarkers::pixel(const ros::Time& stamp, const TargetGeolocation& result) {
  const auto map_from_earth = enabled_ ? latestMapFromEarth(tf_, last_tf_error_) : std::nullopt;
  if (map_from_earth) pub_.publish(pixelMarkers(stamp, *map_from_earth, result, scale_));
}

void GeolocatorMarkers::onTimer(const ros::WallTimerEvent&) {
  if (!latest_.results || latest_.sequence == drawn_sequence_) return;
  drawn_sequence_ = latest_.sequence;
  if (pub_.getNumSubscribers() > 0) publish(latest_.results->header.stamp, latest_.pose, *latest_.results);
}

void GeolocatorMarkers::publish(const ros::Time& stamp, const PoseGeometry& pose, const TargetGeolocationArray& out) {
  MarkerScene scene;
  const auto map_from_earth = latestMapFromEarth(tf_, last_tf_error_);
  if (!map_from_earth) return;  // no datum yet: nothing to draw in
  scene.map_from_earth = *map_from_earth;
  scene.stamp = stamp;
  scene.track_ecef = &track_ecef_;
  scene.footprint = cameraFootprint(locator_, pose);
  scene.labels = labels_;
  scene.platform_ecef = pose.ecef;
  scene.results = &out;
  scene.scale = scale_;
  pub_.publish(sceneMarkers(scene));
}

}  // namespace sea_target_geolocation
