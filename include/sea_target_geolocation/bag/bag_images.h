/**
 * @file bag_images.h
 * @brief The camera images (sensor_msgs/Image) of one topic of a bag, for `seageo view`:
 * an index of their stamps read once, each image decoded when it is shown (a flight's
 * images do not fit in memory), as 8-bit BGR.
 */
#pragma once

#include <rosbag/bag.h>

#include <opencv2/core.hpp>

#include <memory>
#include <string>
#include <vector>

namespace sea_target_geolocation {

class BagImages {
 public:
  /// Indexes @p topic of the bag @p path (empty: its only sensor_msgs/Image topic).
  /// Throws InputError when the file is not a readable bag, the topic holds no image, or
  /// no topic is given and the bag has none or several (naming them).
  BagImages(const std::string& path, const std::string& topic);

  std::size_t size() const { return stamps_.size(); }
  const std::string& topic() const { return topic_; }
  /// header.stamp of image @p i (ascending).
  double stamp(std::size_t i) const { return stamps_[i].first; }
  /// Image @p i as 8-bit BGR: mono8, mono16 (scaled to its range), bgr8, rgb8, bgra8,
  /// rgba8; empty (with @p why) for another encoding or a message that does not decode.
  cv::Mat bgr(std::size_t i, std::string& why) const;

 private:
  std::unique_ptr<rosbag::Bag> bag_;
  std::string topic_;
  std::vector<std::pair<double, ros::Time>> stamps_;  ///< header stamp, bag time
};

/// sensor_msgs/Image data as 8-bit BGR (see BagImages::bgr); empty with @p why otherwise.
cv::Mat imageToBgr(const std::string& encoding, std::uint32_t width, std::uint32_t height, std::uint32_t step,
                   const std::vector<std::uint8_t>& data, std::string& why);

}  // namespace sea_target_geolocation
