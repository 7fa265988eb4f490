/**
 * @file live_attitude_filter.h
 * @brief The AttitudeFilter job (docs/cli.md, docs/ros.md): the adaptive line-of-sight filter of
 * `seageo process`, live. Each pod message, with the INS matched at its time, is one
 * measurement of the camera attitude; the filtered attitude is published on
 * `line_of_sight` (LineOfSight) for the Geolocator (use_filter: true). The measurement
 * loop, the filter and the time matching are the offline pipeline's own
 * (PoseTimeline), so the live and offline filters see the same inputs and give the
 * same output.
 */
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>

#include <deque>
#include <string>

#include "sea_target_geolocation/InsSolution.h"
#include "sea_target_geolocation/LineOfSight.h"
#include "sea_target_geolocation/PodState.h"
#include "sea_target_geolocation/estimation/attitude_filter.h"
#include "sea_target_geolocation/core/config.h"
#include "sea_target_geolocation/ros/stream_monitor.h"
#include "sea_target_geolocation/estimation/pose_timeline.h"
#include "sea_target_geolocation/core/stream_clock.h"

namespace sea_target_geolocation {

class LiveAttitudeFilter {
 public:
  /// Subscribes `ins`, `pod`; publishes `line_of_sight`. Private parameters:
  /// `config_files` (its `filter:` section configures the filter), `wait_s` (how long a
  /// pod message waits for the INS to pass its time), `stale_s`.
  LiveAttitudeFilter(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name);

  const AttitudeFilter& filter() const { return timeline_.filter(); }

 private:
  struct Arrival {
    double stamp;  ///< image clock
    ros::WallTime arrived;
  };
  void onIns(const InsSolution::ConstPtr& msg);
  void onPod(const PodState::ConstPtr& msg);
  void onTimer(const ros::WallTimerEvent&);
  void drain();
  enum class Input : std::size_t { Ins, Pod };  ///< LiveClock's inputs
  void restartIfTimeWentBack(const ros::Time& stamp, Input input);
  void publish(double t, const LosAttitude& measured, const LosAttitude& filtered);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status);

  std::string name_;
  Config config_;
  PoseTimeline timeline_;
  LiveClock clock_;  ///< a stamp going back resets the filter
  double wait_s_ = 0.5;
  bool enabled_ = true;  ///< use_filter, else filter.enabled: false leaves the job idle
  std::deque<Arrival> arrivals_;  ///< pod samples not yet waited for long enough
  ros::Subscriber ins_sub_, pod_sub_;
  ros::Publisher los_pub_;
  ros::WallTimer timer_;
  diagnostic_updater::Updater updater_;
  ros::WallTimer diagnostics_timer_;  ///< publishes the diagnostics (wall clock)
  StreamMonitor ins_in_, pod_in_, los_out_;
};

}  // namespace sea_target_geolocation
