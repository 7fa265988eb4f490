/**
 * @file image_overlay.h
 * @brief The image overlay (SPEC §6): each camera image with its located detections
 * drawn on it (a box around the pixel, the target id, latitude/longitude and CEP95,
 * or the status when the detection was not located), published through
 * image_transport as `image_overlay`. Images and results meet by stamp (the detector
 * stamps its detections with the image time); an image waits at most `wait_s` (wall)
 * for its results and then goes out marked "not located".
 */
#pragma once

#include <image_transport/image_transport.h>
#include <ros/ros.h>

#include <deque>
#include <map>
#include <string>

#include "sea_target_geolocation/TargetGeolocationArray.h"

namespace sea_target_geolocation {

class ImageOverlay {
 public:
  /// Subscribes `image` (any image_transport) and `geolocations`; publishes
  /// `image_overlay`. Private parameters: `wait_s`, `box_px` (box size).
  ImageOverlay(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name);

  std::uint64_t drawn() const { return drawn_; }
  std::uint64_t unmatched() const { return unmatched_; }

 private:
  struct Waiting {
    sensor_msgs::ImageConstPtr image;
    ros::WallTime arrived;
  };
  void onImage(const sensor_msgs::ImageConstPtr& image);
  void onResults(const TargetGeolocationArray::ConstPtr& results);
  void onTimer(const ros::WallTimerEvent&);
  void publish(const sensor_msgs::ImageConstPtr& image, const TargetGeolocationArray* results);

  std::string name_;
  double wait_s_ = 0.3;
  int box_px_ = 24;
  image_transport::ImageTransport transport_;
  image_transport::Subscriber image_sub_;
  image_transport::Publisher overlay_pub_;
  ros::Subscriber results_sub_;
  ros::WallTimer timer_;
  std::map<ros::Time, TargetGeolocationArray::ConstPtr> results_;  ///< recent, by stamp
  std::deque<Waiting> waiting_;
  std::uint64_t drawn_ = 0, unmatched_ = 0;
};

}  // namespace sea_target_geolocation
