// A camera for the tests of a replayed flight: for each image of a detections CSV, the
// simulator's picture of it (app/simulator.h syntheticPicture: the image's detections as
// warm spots) published as mono8 on `image` when the ROS clock (the bag's, use_sim_time)
// reaches the image's time. Parameters: ~detections (CSV), ~config_files (the camera).
// Usage: rosrun sea_target_geolocation test_camera_node _detections:=… (in the graph's ns)
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/image_encodings.h>

#include <map>

#include "sea_target_geolocation/app/simulator.h"
#include "sea_target_geolocation/geometry/frame_chain.h"
#include "sea_target_geolocation/io/config_yaml.h"
#include "sea_target_geolocation/io/stream_csv.h"

using namespace sea_target_geolocation;

int main(int argc, char** argv) {
  ros::init(argc, argv, "test_camera");
  ros::NodeHandle nh, pnh("~");
  std::string csv;
  std::vector<std::string> config_files;
  pnh.getParam("detections", csv);
  pnh.getParam("config_files", config_files);
  const CameraConfig camera = loadConfig(config_files).camera;
  std::map<double, std::vector<Detection>> images;
  for (const DetectionRecord& r : readDetectionsCsv(csv)) {
    if (r.parsed()) images[r.detection.stamp].push_back(r.detection);
  }
  ros::Publisher pub = nh.advertise<sensor_msgs::Image>("image", 5);
  auto next = images.begin();
  std::vector<std::uint8_t> luma;
  ros::Rate poll(200);
  while (ros::ok() && next != images.end()) {
    const double now = ros::Time::now().toSec();
    if (now == 0.0 || now + 1.0 < next->first) {  // (no clock yet, or the bag is not there yet)
      poll.sleep();
      continue;
    }
    while (next != images.end() && next->first <= now) {
      if (now - next->first < 0.1) {  // (an image the clock passed long ago is not sent late)
        syntheticPicture(camera, next->second, luma);
        sensor_msgs::Image image;
        image.header.stamp = ros::Time(next->first);
        image.header.frame_id = frames::kPodCameraOptical;
        image.width = static_cast<std::uint32_t>(camera.width_px);
        image.height = static_cast<std::uint32_t>(camera.height_px);
        image.encoding = sensor_msgs::image_encodings::MONO8;
        image.step = image.width;
        image.data = luma;
        pub.publish(image);
      }
      ++next;
    }
    poll.sleep();
  }
  return 0;
}
