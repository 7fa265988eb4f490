/**
 * @file cot_sender.h
 * @brief The CotSender job (docs/ros.md): each confirmed track of the Tracker's `tracks`
 * as a Cursor-on-Target event to TAK, at most once per cot.min_interval_s per track, and
 * the platform with its sensor's field of view from `ins` and `pod` — the events of
 * reporting/cot.h, the rate limit of CotRateLimiter, the transport of io/cot_transport.h.
 * A refused or unreachable destination never stops the job: it is retried and said in
 * the diagnostics, with the events sent, failed and dropped and the delay from a track's
 * latest detection to its event (p50/p99 of the last 1,000 events that followed one).
 */
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>

#include <deque>
#include <map>
#include <memory>
#include <string>

#include "sea_target_geolocation/InsSolution.h"
#include "sea_target_geolocation/PodState.h"
#include "sea_target_geolocation/TargetTrackArray.h"
#include "sea_target_geolocation/core/config.h"
#include "sea_target_geolocation/estimation/pose_timeline.h"
#include "sea_target_geolocation/geometry/geolocator.h"
#include "sea_target_geolocation/io/cot_transport.h"
#include "sea_target_geolocation/reporting/cot.h"
#include "sea_target_geolocation/ros/stream_monitor.h"

namespace sea_target_geolocation {

class CotSender {
 public:
  /// Subscribes `tracks`, `ins`, `pod` on @p nh; parameters `destination`
  /// (udp://239.2.3.1:6969), `platform` (true), `retry_s` (5). Throws ConfigError /
  /// std::invalid_argument on a bad configuration or destination.
  CotSender(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name);
  CotSender(const CotSender&) = delete;
  CotSender& operator=(const CotSender&) = delete;

 private:
  void onTracks(const TargetTrackArray::ConstPtr& msg);
  void onIns(const InsSolution::ConstPtr& msg);
  void onPod(const PodState::ConstPtr& msg);
  void sendPlatform(double stamp);
  void send(const std::string& xml);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status);

  std::string name_;
  Config config_;
  Geolocator locator_;
  PoseTimeline timeline_;
  CotRateLimiter limiter_;
  std::unique_ptr<CotTransport> transport_;
  bool platform_ = true;
  std::map<std::int64_t, double> last_fix_sent_;  ///< per track: the latest detection an event carried
  std::deque<double> delays_s_;                  ///< latest detection → event, the last 1,000
  std::uint64_t track_events_ = 0, platform_events_ = 0, rate_limited_ = 0;
  ros::Subscriber tracks_sub_, ins_sub_, pod_sub_;
  ros::WallTimer poll_timer_;  ///< moves TCP's queue and retries its connection
  diagnostic_updater::Updater updater_;
  ros::WallTimer diagnostics_timer_;
  StreamMonitor in_;
};

}  // namespace sea_target_geolocation
