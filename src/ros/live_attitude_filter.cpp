#include "sea_target_geolocation/ros/live_attitude_filter.h"

#include <algorithm>

#include "sea_target_geolocation/bag/conversions.h"
#include "sea_target_geolocation/ros/live_geolocator.h"

namespace sea_target_geolocation {

LiveAttitudeFilter::LiveAttitudeFilter(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name)
    : name_(name),
      config_(loadNodeConfig(pnh, name)),
      timeline_(config_, PoseTimeline::LineOfSight::Filter),
      clock_(clock_tolerance::detections(config_.tracking.reorder_s)),
      updater_(nh, pnh),
      ins_in_("ins", 1.0),
      pod_in_("pod", 1.0),
      los_out_("line_of_sight", 1.0) {
  pnh.param("wait_s", wait_s_, 0.5);
  double stale_s = 1.0;
  pnh.param("stale_s", stale_s, stale_s);
  for (StreamMonitor* m : {&ins_in_, &pod_in_, &los_out_}) m->setStaleAfter(stale_s);
  // The same switch as the Geolocator's: `use_filter` when given, else filter.enabled.
  pnh.param("use_filter", enabled_, config_.filter.enabled);
  updater_.setHardwareID("sea_target_geolocation");
  updater_.add(name_ + " line-of-sight filter", this, &LiveAttitudeFilter::diagnose);
  diagnostics_timer_ = diagnosticsTimer(nh, updater_);
  if (!enabled_) {
    ROS_INFO_NAMED(name_, "%s: filter off (use_filter false, or filter.enabled false in the configuration): idle",
                   name_.c_str());
    return;
  }
  los_pub_ = nh.advertise<LineOfSight>("line_of_sight", 1000);
  ins_sub_ = nh.subscribe("ins", 1000, &LiveAttitudeFilter::onIns, this);
  pod_sub_ = nh.subscribe("pod", 1000, &LiveAttitudeFilter::onPod, this);
  timer_ = nh.createWallTimer(ros::WallDuration(0.02), &LiveAttitudeFilter::onTimer, this);
  ROS_INFO_NAMED(name_, "%s: %s%s filter, window %d", name_.c_str(), filterModelName(config_.filter.model),
                 config_.filter.adaptive ? " adaptive" : "", config_.filter.window);
  // The measurement loop is `seageo process`'s own (PoseTimeline::runFilter): each pod
  // sample with the INS at its time, once that is final.
  timeline_.on_filtered = [this](double t, const LosAttitude& measured, const LosAttitude& filtered) {
    publish(t, measured, filtered);
  };
}

void LiveAttitudeFilter::restartIfTimeWentBack(const ros::Time& stamp, Input input) {
  if (!clock_.jumpedBack(seconds(stamp), static_cast<std::size_t>(input))) return;
  // A looped bag: the filter of the old time ends; it starts again on the new one.
  timeline_ = PoseTimeline(config_, PoseTimeline::LineOfSight::Filter);
  timeline_.on_filtered = [this](double t, const LosAttitude& measured, const LosAttitude& filtered) {
    publish(t, measured, filtered);
  };
  arrivals_.clear();
  ROS_WARN_NAMED(name_, "%s: ROS time went back %.3f s: filter reset", name_.c_str(), clock_.lastJumpSeconds());
}

void LiveAttitudeFilter::onIns(const InsSolution::ConstPtr& msg) {
  ins_in_.tick();
  restartIfTimeWentBack(msg->header.stamp, Input::Ins);
  timeline_.addIns(insSample(*msg));
  drain();
}

void LiveAttitudeFilter::onPod(const PodState::ConstPtr& msg) {
  pod_in_.tick();
  restartIfTimeWentBack(msg->header.stamp, Input::Pod);
  const PodSample s = podSample(*msg);
  timeline_.addPod(s);
  arrivals_.push_back({s.stamp + config_.time_matching.pod_offset_s, ros::WallTime::now()});
  drain();
}

void LiveAttitudeFilter::onTimer(const ros::WallTimerEvent&) {
  drain();
}

void LiveAttitudeFilter::drain() {
  // A pod sample waits at most wait_s for the INS to decide its measurement; then it
  // is measured with what there is (as at the end of a recording).
  const ros::WallTime now = ros::WallTime::now();
  double waited_until = -INFINITY;
  while (!arrivals_.empty() && (now - arrivals_.front().arrived).toSec() >= wait_s_) {
    waited_until = std::max(waited_until, arrivals_.front().stamp);
    arrivals_.pop_front();
  }
  timeline_.runFilter(waited_until);
  timeline_.forgetOld();
}

void LiveAttitudeFilter::publish(double t, const LosAttitude& measured, const LosAttitude& filtered) {
  const LineOfSight::ConstPtr msg = lineOfSightMessage(t, filtered, timeline_.filter().sigmaDeg(), measured);
  los_pub_.publish(msg);
  los_out_.tick();
}

void LiveAttitudeFilter::diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) {
  if (!enabled_) {
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, "filter off (idle)");
    return;
  }
  status.summary(diagnostic_msgs::DiagnosticStatus::OK, "filtering");
  ins_in_.report(status);
  pod_in_.report(status);
  los_out_.report(status);
  const AttitudeFilter& filter = timeline_.filter();
  const NisStatistics& nis = filter.nis();
  status.addf("NIS mean (ideally 1)", "%.3f", nis.mean);
  status.addf("NIS inside 95 % (ideally 0.95)", "%.3f", nis.inside_95);
  const auto r = filter.measurementSigmaDeg();
  status.addf("measurement sigma (deg)", "%.4f %.4f %.4f", r[0], r[1], r[2]);
  status.add("pod samples out of order", timeline_.pod().repairs().out_of_order);
  status.add("pod samples repeated (dropped)", timeline_.pod().repairs().duplicates);
  status.add("pod samples too late for the filter", timeline_.lateForTheFilter());
  status.add("INS messages refused", timeline_.ins().refused());
  status.add("pod messages refused", timeline_.pod().refused());
  status.add("ROS time jumps back (filter reset)", clock_.jumps());
  if (nis.count > 100 && (nis.mean > 3.0 || nis.mean < 0.2)) {
    raise(status, diagnostic_msgs::DiagnosticStatus::WARN, "filter inconsistent (NIS far from 1)");
  }
}

}  // namespace sea_target_geolocation
