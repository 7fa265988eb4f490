#include "sea_target_geolocation/ros/image_overlay.h"

#include <cv_bridge/cv_bridge.h>
#include <opencv2/imgproc.hpp>

#include <cstdio>

#include "sea_target_geolocation/geolocator.h"

namespace sea_target_geolocation {

namespace {
constexpr std::size_t kMaxWaiting = 30;       // images (1 s at 30 Hz)
constexpr double kResultsKept_s = 5.0;
}  // namespace

ImageOverlay::ImageOverlay(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name)
    : name_(name), transport_(nh) {
  pnh.param("wait_s", wait_s_, wait_s_);
  pnh.param("box_px", box_px_, box_px_);
  overlay_pub_ = transport_.advertise("image_overlay", 2);
  image_sub_ = transport_.subscribe("image", 5, &ImageOverlay::onImage, this);
  results_sub_ = nh.subscribe("geolocations", 100, &ImageOverlay::onResults, this);
  timer_ = nh.createWallTimer(ros::WallDuration(0.02), &ImageOverlay::onTimer, this);
}

void ImageOverlay::onResults(const TargetGeolocationArray::ConstPtr& results) {
  results_[results->header.stamp] = results;
  while (!results_.empty() && results_.begin()->first + ros::Duration(kResultsKept_s) < results->header.stamp) {
    results_.erase(results_.begin());
  }
  // Images waiting for exactly these results go out now.
  for (auto it = waiting_.begin(); it != waiting_.end();) {
    if (it->image->header.stamp == results->header.stamp) {
      publish(it->image, results.get());
      it = waiting_.erase(it);
    } else {
      ++it;
    }
  }
}

void ImageOverlay::onImage(const sensor_msgs::ImageConstPtr& image) {
  const auto it = results_.find(image->header.stamp);
  if (it != results_.end()) return publish(image, it->second.get());
  waiting_.push_back({image, ros::WallTime::now()});
  while (waiting_.size() > kMaxWaiting) {
    publish(waiting_.front().image, nullptr);
    waiting_.pop_front();
  }
}

void ImageOverlay::onTimer(const ros::WallTimerEvent&) {
  const ros::WallTime now = ros::WallTime::now();
  while (!waiting_.empty() && (now - waiting_.front().arrived).toSec() >= wait_s_) {
    publish(waiting_.front().image, nullptr);
    waiting_.pop_front();
  }
}

void ImageOverlay::publish(const sensor_msgs::ImageConstPtr& image, const TargetGeolocationArray* results) {
  cv_bridge::CvImagePtr cv;
  try {
    cv = cv_bridge::toCvCopy(image, "bgr8");  // mono IR images become grey colour
  } catch (const cv_bridge::Exception& e) {
    ROS_WARN_THROTTLE_NAMED(5, name_, "%s: image not drawable (%s): %s", name_.c_str(), image->encoding.c_str(),
                            e.what());
    return;
  }
  cv::Mat& m = cv->image;
  const double font = std::max(0.35, m.cols / 1600.0);
  if (!results) {
    ++unmatched_;
    cv::putText(m, "not located (no results for this image)", {8, 20}, cv::FONT_HERSHEY_SIMPLEX, font,
                {0, 0, 255}, 1, cv::LINE_AA);
  } else {
    ++drawn_;
    for (const TargetGeolocation& t : results->targets) {
      const bool ok = t.status == TargetGeolocation::OK;
      const cv::Scalar colour = ok ? cv::Scalar(0, 255, 0) : cv::Scalar(0, 0, 255);
      const cv::Point centre(static_cast<int>(std::lround(t.u_px)), static_cast<int>(std::lround(t.v_px)));
      const cv::Point half(box_px_ / 2, box_px_ / 2);
      cv::rectangle(m, centre - half, centre + half, colour, 2);
      char line1[64], line2[96];
      std::snprintf(line1, sizeof line1, "%lld", static_cast<long long>(t.target_id));
      if (ok) {
        std::snprintf(line2, sizeof line2, "%.5f %.5f +-%.0f m", t.lat_deg, t.lon_deg, t.cep95_m);
      } else {
        std::snprintf(line2, sizeof line2, "%s", t.status <= TargetGeolocation::INVALID_INPUT
                                                      ? statusName(static_cast<Status>(t.status))
                                                      : "?");
      }
      cv::putText(m, line1, centre + cv::Point(box_px_ / 2 + 3, -4), cv::FONT_HERSHEY_SIMPLEX, font, colour, 1,
                  cv::LINE_AA);
      cv::putText(m, line2, centre + cv::Point(box_px_ / 2 + 3, 12), cv::FONT_HERSHEY_SIMPLEX, font * 0.8, colour, 1,
                  cv::LINE_AA);
    }
  }
  overlay_pub_.publish(cv->toImageMsg());
}

}  // namespace sea_target_geolocation
