/**
 * @file geolocator_markers.h
 * @brief What the Geolocator shows in rviz (docs/ros.md, `markers`): the newest image's
 * targets, lines of sight, camera footprint and labels, drawn by a timer of their own
 * (`marker_rate_hz`) so that building them never delays a result; the platform's track
 * (`track_length` points); a clicked pixel at once. Everything is drawn in `map`, through
 * the FrameChain's datum in TF.
 */
#pragma once

#include <ros/ros.h>
#include <tf2_ros/buffer.h>

#include <cstdint>
#include <deque>
#include <string>

#include "sea_target_geolocation/TargetGeolocationArray.h"
#include "sea_target_geolocation/geometry/geolocator.h"

namespace sea_target_geolocation {

class GeolocatorMarkers {
 public:
  /// Reads `markers`, `marker_scale`, `labels`, `marker_rate_hz`, `track_length` from
  /// @p pnh; publishes `markers` on @p nh.
  GeolocatorMarkers(ros::NodeHandle& nh, const ros::NodeHandle& pnh, const Geolocator& locator,
                    const tf2_ros::Buffer& tf);

  /// The newest image located (drawn on the next tick) and its platform position.
  void image(const TargetGeolocationArray::ConstPtr& results, const PoseGeometry& pose);
  /// A clicked pixel's result, drawn at once.
  void pixel(const ros::Time& stamp, const TargetGeolocation& result);
  /// The platform's track starts again (ROS time went back).
  void clearTrack() { track_ecef_.clear(); }
  const std::string& lastTfError() const { return last_tf_error_; }

 private:
  void onTimer(const ros::WallTimerEvent&);
  void publish(const ros::Time& stamp, const PoseGeometry& pose, const TargetGeolocationArray& out);

  const Geolocator& locator_;
  const tf2_ros::Buffer& tf_;
  bool enabled_ = true;
  double scale_ = 1.0;  ///< sizes are for the operator's view (markers.cpp, 2 px a metre)
  bool labels_ = true;  ///< false when the Tracker labels the targets
  std::size_t track_length_ = 2000;
  std::deque<Eigen::Vector3d> track_ecef_;
  ros::Publisher pub_;
  ros::WallTimer timer_;
  struct Latest {
    TargetGeolocationArray::ConstPtr results;
    PoseGeometry pose;
    std::uint64_t sequence = 0;
  } latest_;
  std::uint64_t drawn_sequence_ = 0;
  std::string last_tf_error_;
};

}  // namespace sea_target_geolocation
