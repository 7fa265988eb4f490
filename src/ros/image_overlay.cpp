#include "sea_target_geolocation/ros/image_overlay.h"

#include <cv_bridge/cv_bridge.h>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>

#include "sea_target_geolocation/geometry/geolocator.h"
#include "sea_target_geolocation/reporting/image_annotation.h"
#include "sea_target_geolocation/bag/conversions.h"
#include "sea_target_geolocation/core/timeline.h"
#include "sea_target_geolocation/estimation/time_matching.h"

namespace sea_target_geolocation {

namespace {
constexpr std::size_t kMaxWaiting = 30;       // images (1 s at 30 Hz)
constexpr double kResultsKept_s = 5.0;
}  // namespace

ImageOverlay::ImageOverlay(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name)
    : name_(name),
      transport_(nh),
      updater_(nh, pnh),
      images_in_("image", 1.0),
      results_in_("geolocations", 1.0),
      overlay_out_("image_overlay", 1.0) {
  pnh.param("wait_s", wait_s_, wait_s_);
  pnh.param("box_px", box_px_, box_px_);
  pnh.param("match_tolerance_s", tolerance_s_, tolerance_s_);
  double stale_s = 1.0;
  pnh.param("stale_s", stale_s, stale_s);
  for (StreamMonitor* m : {&images_in_, &results_in_, &overlay_out_}) m->setStaleAfter(stale_s);
  overlay_pub_ = transport_.advertise("image_overlay", 2);
  image_sub_ = transport_.subscribe("image", 5, &ImageOverlay::onImage, this);
  results_sub_ = nh.subscribe("geolocations", 100, &ImageOverlay::onResults, this);
  timer_ = nh.createWallTimer(ros::WallDuration(0.02), &ImageOverlay::onTimer, this);
  updater_.setHardwareID("sea_target_geolocation");
  updater_.add(name_ + " image overlay", this, &ImageOverlay::diagnose);
  diagnostics_timer_ = diagnosticsTimer(nh, updater_);
}

void ImageOverlay::restartIfTimeWentBack(double t, Input input) {
  if (!clock_.jumpedBack(t, static_cast<std::size_t>(input))) return;
  // A looped bag: results of the old time would meet the new images of the same stamps.
  for (const Waiting& w : waiting_) publish(w.image, match(*w.image, nullptr));
  waiting_.clear();
  results_.clear();
}

void ImageOverlay::onResults(const TargetGeolocationArray::ConstPtr& results) {
  results_in_.tick();
  const double t = results->header.stamp.toSec();
  restartIfTimeWentBack(t, Input::Results);
  results_[t] = results;
  while (!results_.empty() && results_.begin()->first + kResultsKept_s < t) results_.erase(results_.begin());
  release(false);
}

void ImageOverlay::onImage(const sensor_msgs::ImageConstPtr& image) {
  images_in_.tick();
  restartIfTimeWentBack(image->header.stamp.toSec(), Input::Images);
  waiting_.push_back({image, ros::WallTime::now()});
  while (waiting_.size() > kMaxWaiting) {
    bool final = false;
    publish(waiting_.front().image, match(*waiting_.front().image, &final));
    waiting_.pop_front();
  }
  release(false);
}

void ImageOverlay::onTimer(const ros::WallTimerEvent&) {
  release(true);
}

const TargetGeolocationArray* ImageOverlay::match(const sensor_msgs::Image& image, bool* final) const {
  const double t = image.header.stamp.toSec();
  const auto it = timeline::nearestWithin(results_, t, tolerance_s_, final);
  return it == results_.end() ? nullptr : it->second.get();
}

void ImageOverlay::release(bool timed_out) {
  const ros::WallTime now = ros::WallTime::now();
  while (!waiting_.empty()) {
    bool final = false;
    const TargetGeolocationArray* results = match(*waiting_.front().image, &final);
    const bool waited = (now - waiting_.front().arrived).toSec() >= wait_s_;
    if (!final && !(timed_out && waited)) break;  // images go out in the order they came
    if (!final) ++timed_out_;
    publish(waiting_.front().image, results);
    waiting_.pop_front();
  }
}

void ImageOverlay::diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) {
  status.summary(diagnostic_msgs::DiagnosticStatus::OK, "OK");
  images_in_.report(status);
  results_in_.report(status);
  overlay_out_.report(status);
  status.add("drawn with results", drawn_);
  status.add("not located (no results within the tolerance)", unmatched_);
  status.add("sent after waiting wait_s", timed_out_);
  status.add("match tolerance (s)", tolerance_s_);
  status.add("largest image/results stamp offset drawn (s)", largest_offset_s_);
  if (images_in_.count() > 0 && drawn_ == 0 && unmatched_ > 0) {
    raise(status, diagnostic_msgs::DiagnosticStatus::WARN,
          "no image has met its results: are images and detections stamped by the same clock?");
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
  if (!results) {
    ++unmatched_;
    drawBanner(m, {"not located (no results for this image)"});
  } else {
    ++drawn_;
    largest_offset_s_ = std::max(largest_offset_s_, std::abs((results->header.stamp - image->header.stamp).toSec()));
    std::vector<ImageMark> marks;
    for (const TargetGeolocation& t : results->targets) {
      ImageMark mark;
      mark.u_px = t.u_px;
      mark.v_px = t.v_px;
      mark.ok = t.status == TargetGeolocation::OK;
      mark.title = std::to_string(t.target_id);
      mark.detail = mark.ok ? positionLine(t.lat_deg, t.lon_deg, t.cep95_m) : statusText(t.status);
      marks.push_back(mark);
    }
    drawImageMarks(m, marks, box_px_);
  }
  overlay_pub_.publish(cv->toImageMsg());
  overlay_out_.tick();
}

}  // namespace sea_target_geolocation
