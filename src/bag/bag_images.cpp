#include "sea_target_geolocation/bag/bag_images.h"

#include <rosbag/view.h>
#include <sensor_msgs/Image.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <set>

#include "sea_target_geolocation/core/streams.h"

namespace sea_target_geolocation {

cv::Mat imageToBgr(const std::string& encoding, std::uint32_t width, std::uint32_t height, std::uint32_t step,
                   const std::vector<std::uint8_t>& data, std::string& why) {
  struct Layout {
    const char* name;
    int type;
    int conversion;  ///< to BGR; -1: none
  };
  static const Layout layouts[] = {{"mono8", CV_8UC1, cv::COLOR_GRAY2BGR}, {"mono16", CV_16UC1, cv::COLOR_GRAY2BGR},
                                   {"bgr8", CV_8UC3, -1},                   {"rgb8", CV_8UC3, cv::COLOR_RGB2BGR},
                                   {"bgra8", CV_8UC4, cv::COLOR_BGRA2BGR},  {"rgba8", CV_8UC4, cv::COLOR_RGBA2BGR}};
  const auto layout = std::find_if(std::begin(layouts), std::end(layouts),
                                   [&](const Layout& l) { return encoding == l.name; });
  if (layout == std::end(layouts)) {
    why = "image encoding " + encoding + " is not shown (mono8, mono16, bgr8, rgb8, bgra8, rgba8 are)";
    return cv::Mat();
  }
  const std::size_t row = static_cast<std::size_t>(width) * CV_ELEM_SIZE(layout->type);
  if (width == 0 || height == 0 || step < row || data.size() < static_cast<std::size_t>(step) * height) {
    why = "image data shorter than its size says";
    return cv::Mat();
  }
  const cv::Mat wrapped(static_cast<int>(height), static_cast<int>(width), layout->type,
                        const_cast<std::uint8_t*>(data.data()), step);
  cv::Mat eight = wrapped;
  if (layout->type == CV_16UC1) {
    double lo = 0, hi = 0;
    cv::minMaxLoc(wrapped, &lo, &hi);
    wrapped.convertTo(eight, CV_8UC1, hi > lo ? 255.0 / (hi - lo) : 1.0, hi > lo ? -lo * 255.0 / (hi - lo) : 0.0);
  }
  cv::Mat out;
  if (layout->conversion < 0) {
    out = eight.clone();
  } else {
    cv::cvtColor(eight, out, layout->conversion);
  }
  return out;
}

namespace {
std::set<std::string> imageTopics(const rosbag::Bag& bag) {
  std::set<std::string> topics;
  rosbag::View all(bag);
  for (const rosbag::ConnectionInfo* c : all.getConnections()) {
    if (c->datatype == "sensor_msgs/Image") topics.insert(c->topic);
  }
  return topics;
}
std::string joined(const std::set<std::string>& topics) {
  std::string list;
  for (const std::string& t : topics) list += (list.empty() ? "" : ", ") + t;
  return list;
}
}  // namespace

BagImages::BagImages(const std::string& path, const std::string& topic) : bag_(new rosbag::Bag), topic_(topic) {
  try {
    bag_->open(path, rosbag::bagmode::Read);
    if (topic_.empty()) {
      const std::set<std::string> topics = imageTopics(*bag_);
      if (topics.size() != 1) {
        throw InputError(path + ": " + (topics.empty() ? std::string("no sensor_msgs/Image topic")
                                                       : "several image topics (" + joined(topics) +
                                                             "): choose one with --image-topic"));
      }
      topic_ = *topics.begin();
    }
    rosbag::View view(*bag_, rosbag::TopicQuery(topic_));
    for (const rosbag::MessageInstance& m : view) {
      if (m.getDataType() != ros::message_traits::DataType<sensor_msgs::Image>::value()) continue;
      const auto image = m.instantiate<sensor_msgs::Image>();
      if (image) stamps_.emplace_back(image->header.stamp.toSec(), m.getTime());
    }
  } catch (const rosbag::BagException& e) {
    throw InputError(path + ": not a readable bag (" + e.what() + ")");
  } catch (const ros::Exception& e) {
    throw InputError(path + ": " + e.what());
  }
  if (stamps_.empty()) {
    const std::string list = joined(imageTopics(*bag_));
    throw InputError(path + ": no sensor_msgs/Image on " + topic_ +
                     (list.empty() ? std::string(" (the bag has no image topic)") : " (image topics: " + list + ")"));
  }
  std::stable_sort(stamps_.begin(), stamps_.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
}

cv::Mat BagImages::bgr(std::size_t i, std::string& why) const {
  const ros::Time at = stamps_[i].second;
  rosbag::View view(*bag_, rosbag::TopicQuery(topic_), at, at);
  for (const rosbag::MessageInstance& m : view) {
    try {
      const auto image = m.instantiate<sensor_msgs::Image>();
      if (image && image->header.stamp.toSec() == stamps_[i].first) {
        return imageToBgr(image->encoding, image->width, image->height, image->step, image->data, why);
      }
    } catch (const ros::Exception& e) {
      why = std::string("image message does not decode: ") + e.what();
      return cv::Mat();
    }
  }
  why = "image not found again in the bag";
  return cv::Mat();
}

}  // namespace sea_target_geolocation
