/**
 * @file image_overlay.h
 * @brief The image overlay (docs/ros.md): each camera image with its located detections
 * drawn on it (a box around the pixel, the target id, latitude/longitude and CEP95,
 * or the status when the detection was not located), published through
 * image_transport as `image_overlay`. An image meets the results whose stamp is nearest
 * to its own within `match_tolerance_s` (default half a frame at 30 Hz: a camera driver
 * and a detector rarely stamp the same image identically, and an LCM microsecond stamp
 * never equals a ROS camera's nanoseconds) — timeline::nearestWithin, the core's rule. An
 * image waits at most `wait_s` (wall) for its results and then goes out marked "not
 * located". Diagnostics: images in, drawn, not located, the largest stamp offset used.
 */
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <image_transport/image_transport.h>
#include <ros/ros.h>

#include <deque>

#include "sea_target_geolocation/core/config.h"
#include "sea_target_geolocation/core/stream_clock.h"
#include <map>
#include <string>

#include "sea_target_geolocation/TargetGeolocationArray.h"
#include "sea_target_geolocation/ros/stream_monitor.h"

namespace sea_target_geolocation {

class ImageOverlay {
 public:
  /// Subscribes `image` (any image_transport) and `geolocations`; publishes
  /// `image_overlay`. Private parameters: `wait_s`, `box_px` (box size),
  /// `match_tolerance_s`, `stale_s`.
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
  enum class Input : std::size_t { Images, Results };  ///< LiveClock's inputs
  void restartIfTimeWentBack(double t, Input input);
  /// Publishes the waiting images whose match is decided (or, with @p timed_out, the
  /// oldest ones that waited wait_s), in arrival order.
  void release(bool timed_out);
  /// The results for @p image, if any; @p final: no later result could be nearer.
  const TargetGeolocationArray* match(const sensor_msgs::Image& image, bool* final) const;
  void publish(const sensor_msgs::ImageConstPtr& image, const TargetGeolocationArray* results);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status);

  std::string name_;
  double wait_s_ = 0.3;
  int box_px_ = 24;
  double tolerance_s_ = 0.5 / 30.0;
  image_transport::ImageTransport transport_;
  image_transport::Subscriber image_sub_;
  image_transport::Publisher overlay_pub_;
  ros::Subscriber results_sub_;
  ros::WallTimer timer_;
  std::map<double, TargetGeolocationArray::ConstPtr> results_;  ///< recent, by stamp (s)
  std::deque<Waiting> waiting_;
  LiveClock clock_{clock_tolerance::detections(TrackingConfig().reorder_s)};
  diagnostic_updater::Updater updater_;
  ros::WallTimer diagnostics_timer_;  ///< publishes the diagnostics (wall clock)
  StreamMonitor images_in_, results_in_, overlay_out_;
  std::uint64_t drawn_ = 0, unmatched_ = 0, timed_out_ = 0;
  double largest_offset_s_ = 0.0;
};

}  // namespace sea_target_geolocation
