/**
 * @file live_tracker.h
 * @brief The Tracker job (docs/formats.md): the Geolocator's located targets, in the order
 * they come, into the core's TargetTracker — `seageo process`'s own tracks — published
 * as a TargetTrackArray on `tracks` (every tracking.output_interval_s of image time, or
 * per detection used when it is 0), a sensor_msgs/NavSatFix per track
 * (`tracks/<id>/fix`) and rviz markers in `map` (`track_markers`: latest position,
 * 95 % ellipse, drift arrow, the last `history_s` of the track; a north arrow and a
 * scale bar), and TF `map → tracks_centre`, the tracks' centroid, which the shipped rviz
 * view follows. Diagnostics count the
 * tracks, the outliers of the gate and the detections that came too late to use.
 *
 * Both `process` and this job put the detections back in time order with the core's
 * TimeOrderWindow (tracking.reorder_s): live they come in the order the Geolocator
 * answers, which is the order the detector's messages arrived. An array waits until
 * one reorder_s newer (image time) has come, or reorder_s of wall time without any; one
 * older than what the tracker has already taken is counted late (its detections unused).
 */
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>

#include "sea_target_geolocation/estimation/calibration_health.h"
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include <deque>
#include <map>
#include <string>

#include "sea_target_geolocation/TargetGeolocationArray.h"
#include "sea_target_geolocation/TargetTrackArray.h"
#include "sea_target_geolocation/core/config.h"
#include "sea_target_geolocation/geometry/geodesy.h"
#include "sea_target_geolocation/ros/fix_topics.h"
#include "sea_target_geolocation/ros/stream_monitor.h"
#include "sea_target_geolocation/core/stream_clock.h"
#include "sea_target_geolocation/estimation/target_tracker.h"

namespace sea_target_geolocation {

class LiveTracker {
 public:
  /// Subscribes `geolocations` on @p nh; publishes `tracks`, `tracks/<id>/fix`,
  /// `track_markers`. Throws ConfigError on a bad configuration.
  LiveTracker(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name);
  LiveTracker(const LiveTracker&) = delete;
  LiveTracker& operator=(const LiveTracker&) = delete;

  std::uint64_t outliers() const { return outliers_; }
  std::uint64_t late() const { return tracker_.late(); }

 private:
  void onGeolocations(const TargetGeolocationArray::ConstPtr& msg);
  void track(const TargetGeolocationArray& msg);
  void publishRows(const ros::Time& stamp);
  void publishMarkers(const TargetTrackArray& tracks);
  /// map → tracks_centre at the confirmed tracks' centroid (the operator's view follows it).
  void publishCentre(const TargetTrackArray& tracks);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status);
  /// The `calibration` diagnostic: the health check (calibration_health.h).
  void diagnoseCalibration(diagnostic_updater::DiagnosticStatusWrapper& status);

  std::string name_;
  Config config_;
  TargetTracker tracker_;
  CalibrationMonitor health_;
  double history_s_ = 120.0;
  TimeOrderWindow<TargetGeolocationArray::ConstPtr> window_;
  LiveClock clock_;  ///< a stamp going back resets the tracks
  std::uint64_t jumps_reported_ = 0, capped_reported_ = 0;
  ros::WallTimer flush_;
  double marker_scale_ = 1.0;
  bool markers_ = true;
  std::vector<TrackState> rows_;  ///< of the output time being gathered
  std::map<std::int64_t, std::deque<std::pair<double, GeodeticPoint>>> history_;

  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener listener_;
  tf2_ros::TransformBroadcaster broadcaster_;
  ros::NodeHandle nh_;
  ros::Subscriber sub_;
  ros::Publisher tracks_pub_, markers_pub_;
  FixTopics fixes_;
  diagnostic_updater::Updater updater_;
  ros::WallTimer diagnostics_timer_;  ///< publishes the diagnostics (wall clock)
  StreamMonitor in_, out_;
  std::uint64_t outliers_ = 0, restarts_ = 0, started_ = 0;
  std::string last_tf_error_;
};

}  // namespace sea_target_geolocation
