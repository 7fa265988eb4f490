/**
 * @file standard_inputs.h
 * @brief The StandardInputs job: the standard ROS messages of an INS and a gimbal as
 * the graph's own inputs (docs/ros.md), for drivers that do not publish InsSolution and
 * PodState.
 *
 * * INS: `fix` (sensor_msgs/NavSatFix: latitude, longitude, altitude above the WGS-84
 *   ellipsoid) + `imu` (sensor_msgs/Imu: the orientation of base_link — x forward,
 *   y left, z up — in ENU with true north, REP-103/REP-145) → `ins` (InsSolution) at each
 *   fix's stamp, the orientation slerped between the two Imu messages around it by the
 *   package's time-matching rule (time_matching.max_gap_s; the fix waits, at most
 *   `wait_s` wall, for the Imu message after it). A fix without status
 *   (STATUS_NO_FIX), or without an orientation by that rule, is not passed on and is
 *   counted. The configuration must say `ins.height_reference: ellipsoid`
 *   (NavSatFix altitudes are ellipsoidal): anything else stops the job.
 * * Gimbal: `joint_states` (sensor_msgs/JointState) → `pod` (PodState):
 *   pan_deg = `pan_sign` · degrees(position of `pan_joint`), tilt likewise with
 *   `tilt_joint`, `tilt_sign` (PodState's angles are then read with the configured
 *   pod.pan_positive/tilt_positive); a three-axis gimbal's roll from `roll_joint`,
 *   `roll_sign` when `roll_joint` is set (else 0); focal length `focal_mm` (a fixed
 *   lens, required). Messages without the joints, or with a value that is not finite,
 *   are counted.
 *   `gimbal: false` leaves the gimbal to a driver publishing PodState.
 *
 * The conversion of the orientation is the core's (insAttitudeFromEnuOrientation).
 */
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/NavSatFix.h>

#include <Eigen/Geometry>
#include <deque>

#include "sea_target_geolocation/core/config.h"
#include "sea_target_geolocation/core/stream_clock.h"
#include "sea_target_geolocation/estimation/time_matching.h"
#include <string>

#include "sea_target_geolocation/InsSolution.h"
#include "sea_target_geolocation/PodState.h"
#include "sea_target_geolocation/ros/stream_monitor.h"

namespace sea_target_geolocation {

/// Throws ConfigError when the private parameters @p pnh (gimbal, focal_mm, the signs)
/// and @p config cannot serve the standard inputs (the job and the launch's guard).
void checkStandardInputs(const ros::NodeHandle& pnh, const Config& config);

class StandardInputs {
 public:
  /// Subscribes `fix`, `imu`, `joint_states` on @p nh; publishes `ins`, `pod`. Throws
  /// ConfigError on a bad configuration or parameters.
  StandardInputs(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name);

  std::uint64_t insPublished() const { return ins_out_.count(); }
  std::uint64_t podPublished() const { return pod_out_.count(); }

 private:
  struct WaitingFix {
    sensor_msgs::NavSatFix::ConstPtr fix;
    ros::WallTime arrived;
  };
  void onFix(const sensor_msgs::NavSatFix::ConstPtr& msg);
  void onImu(const sensor_msgs::Imu::ConstPtr& msg);
  void onJoints(const sensor_msgs::JointState::ConstPtr& msg);
  void onTimer(const ros::WallTimerEvent&);
  enum class Input : std::size_t { Imu, Fix, Joints };  ///< LiveClock's inputs
  void restartIfTimeWentBack(double t, Input input);
  /// Publishes the waiting fixes whose attitude is known; with @p timed_out, drops
  /// (and counts) those that waited wait_s without one.
  void release(bool timed_out);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status);

  std::string name_;
  std::string pan_joint_ = "pan", tilt_joint_ = "tilt", roll_joint_;
  bool gimbal_ = true;
  double pan_sign_ = 1.0, tilt_sign_ = 1.0, roll_sign_ = 1.0, focal_mm_ = 0.0, wait_s_ = 0.5, keep_s_ = 2.0;
  TimeMatchingConfig matching_;
  OrientationMatcher attitudes_{0.0, TimeMatchingConfig()};  ///< the last keep_s of Imu orientations
  double newest_fix_ = -INFINITY;
  std::deque<WaitingFix> waiting_;
  LiveClock clock_{clock_tolerance::detections(TrackingConfig().reorder_s)};
  ros::Subscriber fix_sub_, imu_sub_, joints_sub_;
  ros::Publisher ins_pub_, pod_pub_;
  ros::WallTimer timer_;
  diagnostic_updater::Updater updater_;
  ros::WallTimer diagnostics_timer_;  ///< publishes the diagnostics (wall clock)
  StreamMonitor fix_in_, imu_in_, joints_in_, ins_out_, pod_out_;
  std::uint64_t no_fix_ = 0, no_attitude_ = 0, imu_refused_ = 0, joints_refused_ = 0;
  std::string last_problem_;
};

}  // namespace sea_target_geolocation
