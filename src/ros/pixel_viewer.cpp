#include "sea_target_geolocation/ros/pixel_viewer.h"

#include <cv_bridge/cv_bridge.h>
#include <geometry_msgs/PointStamped.h>

#include "sea_target_geolocation/bag/conversions.h"

namespace sea_target_geolocation {

namespace {
constexpr std::size_t kMarksKept = 20;
}  // namespace

PixelViewer::PixelViewer(ros::NodeHandle nh, ros::NodeHandle /*pnh*/) : transport_(nh) {
  image_sub_ = transport_.subscribe("image", 2, &PixelViewer::onImage, this);
  answer_sub_ = nh.subscribe("pixel_geolocations", 10, &PixelViewer::onAnswer, this);
  click_pub_ = nh.advertise<geometry_msgs::PointStamped>("clicked_pixel", 10);
}

void PixelViewer::onImage(const sensor_msgs::ImageConstPtr& image) {
  cv_bridge::CvImagePtr cv;
  try {
    cv = cv_bridge::toCvCopy(image, "bgr8");
  } catch (const cv_bridge::Exception& e) {
    ROS_WARN_THROTTLE(5, "pixel viewer: image not drawable (%s): %s", image->encoding.c_str(), e.what());
    return;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  image_ = cv->image;
  image_stamp_ = image->header.stamp;
}

bool PixelViewer::click(double u, double v) {
  geometry_msgs::PointStamped p;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (image_.empty()) return false;
    p.header.stamp = image_stamp_;
  }
  p.point.x = u;
  p.point.y = v;
  click_pub_.publish(p);
  return true;
}

void PixelViewer::onAnswer(const TargetGeolocationArray::ConstPtr& answer) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const TargetGeolocation& t : answer->targets) {
    const bool ok = t.status == TargetGeolocation::OK;
    const std::string detail =
        ok ? positionLine(t.lat_deg, t.lon_deg, t.cep95_m) : std::string(statusText(t.status)) + ": " + t.detail;
    marks_.push_back({t.u_px, t.v_px, "click", detail, ok, true});
    ++answers_;
  }
  while (marks_.size() > kMarksKept) marks_.pop_front();
}

cv::Mat PixelViewer::frame() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (image_.empty()) return cv::Mat();
  cv::Mat out = image_.clone();
  drawImageMarks(out, {marks_.begin(), marks_.end()});
  drawBanner(out, {"click a pixel to locate it (the answer is drawn where you clicked); q: quit"});
  return out;
}

std::size_t PixelViewer::answers() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return answers_;
}

}  // namespace sea_target_geolocation
