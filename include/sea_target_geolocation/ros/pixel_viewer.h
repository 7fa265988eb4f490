/**
 * @file pixel_viewer.h
 * @brief The clickable viewer's job (the node pixel_viewer_node puts it in an OpenCV
 * window): the newest image of `image` (the overlay by default), a click publishes the
 * pixel on `clicked_pixel` (geometry_msgs/PointStamped: x = u, y = v, stamp = the
 * image's), and the Geolocator's answer on `pixel_geolocations` is drawn on the image
 * where it was clicked (a cross, green with its position, red with its status).
 */
#pragma once

#include <image_transport/image_transport.h>
#include <opencv2/core.hpp>
#include <ros/ros.h>

#include <deque>
#include <mutex>
#include <string>

#include "sea_target_geolocation/TargetGeolocationArray.h"
#include "sea_target_geolocation/reporting/image_annotation.h"

namespace sea_target_geolocation {

class PixelViewer {
 public:
  PixelViewer(ros::NodeHandle nh, ros::NodeHandle pnh);

  /// The pixel (u, v) of the image shown: published; false before the first image.
  bool click(double u, double v);
  /// The newest image with the answers drawn (empty before the first image).
  cv::Mat frame() const;
  std::size_t answers() const;

 private:
  void onImage(const sensor_msgs::ImageConstPtr& image);
  void onAnswer(const TargetGeolocationArray::ConstPtr& answer);

  image_transport::ImageTransport transport_;
  image_transport::Subscriber image_sub_;
  ros::Subscriber answer_sub_;
  ros::Publisher click_pub_;
  mutable std::mutex mutex_;
  cv::Mat image_;
  ros::Time image_stamp_;
  std::deque<ImageMark> marks_;  ///< the last answers, newest last
  std::size_t answers_ = 0;
};

}  // namespace sea_target_geolocation
