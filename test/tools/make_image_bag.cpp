// Test helper: a bag of sensor_msgs/Image (bgr8) on TOPIC from a folder of images
// named by their stamps, as a camera driver would record them. The helper of cli_view.
// Usage: make_image_bag DIR OUT.bag TOPIC
#include <rosbag/bag.h>
#include <sensor_msgs/Image.h>

#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <iostream>

#include "sea_target_geolocation/core/numbers.h"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: make_image_bag DIR OUT.bag TOPIC\n";
    return 2;
  }
  rosbag::Bag bag(argv[2], rosbag::bagmode::Write);
  int written = 0;
  for (const auto& entry : std::filesystem::directory_iterator(argv[1])) {
    const auto stamp = sea_target_geolocation::parseStamp(entry.path().stem().string());
    const cv::Mat image = cv::imread(entry.path().string(), cv::IMREAD_COLOR);
    if (!stamp || image.empty()) continue;
    sensor_msgs::Image m;
    m.header.stamp = ros::Time(*stamp);
    m.header.frame_id = "pod_camera_optical";
    m.encoding = "bgr8";
    m.width = static_cast<std::uint32_t>(image.cols);
    m.height = static_cast<std::uint32_t>(image.rows);
    m.step = static_cast<std::uint32_t>(image.step);
    m.data.assign(image.datastart, image.dataend);
    bag.write(argv[3], m.header.stamp, m);
    ++written;
  }
  bag.close();
  std::cout << written << " images → " << argv[2] << "\n";
  return written > 0 ? 0 : 1;
}
