#include "sea_target_geolocation/ros/live_attitude_filter.h"

#include <algorithm>

#include "sea_target_geolocation/ros/conversions.h"
#include "sea_target_geolocation/ros/live_geolocator.h"

namespace sea_target_geolocation {

LiveAttitudeFilter::LiveAttitudeFilter(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name)
    : name_(name),
      config_(loadNodeConfig(pnh, name)),
      filter_(config_.filter),
      ins_(30.0),
      updater_(nh, pnh),
      ins_in_("ins", 1.0),
      pod_in_("pod", 1.0),
      los_out_("line_of_sight", 1.0) {
  pnh.param("wait_s", wait_s_, 0.5);
  double stale_s = 1.0;
  pnh.param("stale_s", stale_s, stale_s);
  for (StreamMonitor* m : {&ins_in_, &pod_in_, &los_out_}) m->setStaleAfter(stale_s);
  los_pub_ = nh.advertise<LineOfSight>("line_of_sight", 1000);
  ins_sub_ = nh.subscribe("ins", 1000, &LiveAttitudeFilter::onIns, this);
  pod_sub_ = nh.subscribe("pod", 1000, &LiveAttitudeFilter::onPod, this);
  timer_ = nh.createWallTimer(ros::WallDuration(0.02), &LiveAttitudeFilter::onTimer, this);
  updater_.setHardwareID("sea_target_geolocation");
  updater_.add(name_ + " line-of-sight filter", this, &LiveAttitudeFilter::diagnose);
  ROS_INFO_NAMED(name_, "%s: %s%s filter, window %d", name_.c_str(), filterModelName(config_.filter.model),
                 config_.filter.adaptive ? " adaptive" : "", config_.filter.window);
}

void LiveAttitudeFilter::onIns(const InsSolution::ConstPtr& msg) {
  ins_in_.tick();
  const InsSample s = insSample(*msg);
  if (!invalidIns(s.pose)) ins_.add(s);
  drain();
}

void LiveAttitudeFilter::onPod(const PodState::ConstPtr& msg) {
  pod_in_.tick();
  PodSample s = podSample(*msg);
  if (invalidPod(s.pod)) {
    ++rejected_;
    return;
  }
  s.stamp += config_.time_matching.pod_offset_s;
  pending_.push_back({s, ros::WallTime::now()});
  drain();
}

void LiveAttitudeFilter::onTimer(const ros::WallTimerEvent&) {
  drain();
  updater_.update();
}

void LiveAttitudeFilter::drain() {
  const TimeMatchingConfig& tm = config_.time_matching;
  const ros::WallTime now = ros::WallTime::now();
  while (!pending_.empty()) {
    const Pending p = pending_.front();
    const double t = p.pod.stamp;
    if (ins_.newest() + tm.ins_offset_s < t && (now - p.arrived).toSec() < wait_s_) break;
    pending_.pop_front();
    // The offline pipeline sorts the pod stream and drops repeated stamps; live, a
    // sample not after the last one is dropped the same way (and counted).
    if (!(t > last_stamp_)) {
      ++out_of_order_;
      continue;
    }
    last_stamp_ = t;
    const double span = std::max(2.0, 2.0 * tm.max_gap_s + 1.0);
    const InsMatcher ins(ins_.window(t - tm.ins_offset_s, span), tm.ins_offset_s, tm);
    const auto at = ins.at(t);
    if (!at.ok) {
      ++without_ins_;
      continue;
    }
    const LosAttitude measured = losAttitudeFromRotation(enuFromCamera(config_, at.value, p.pod.pod));
    const LosAttitude filtered = filter_.update(t, measured);
    auto msg = boost::make_shared<LineOfSight>();
    msg->header.stamp = rosTime(t);
    msg->header.frame_id = "enu";
    msg->heading_deg = filtered.heading_deg;
    msg->pitch_deg = filtered.pitch_deg;
    msg->roll_deg = filtered.roll_deg;
    const auto sigma = filter_.sigmaDeg();
    std::copy(sigma.begin(), sigma.end(), msg->sigma_deg.begin());
    msg->measured_deg = {measured.heading_deg, measured.pitch_deg, measured.roll_deg};
    los_pub_.publish(msg);
    los_out_.tick();
  }
}

void LiveAttitudeFilter::diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) {
  status.summary(diagnostic_msgs::DiagnosticStatus::OK, "filtering");
  ins_in_.report(status);
  pod_in_.report(status);
  los_out_.report(status);
  const NisStatistics& nis = filter_.nis();
  status.addf("NIS mean (ideally 1)", "%.3f", nis.mean);
  status.addf("NIS inside 95 % (ideally 0.95)", "%.3f", nis.inside_95);
  const auto r = filter_.measurementSigmaDeg();
  status.addf("measurement sigma (deg)", "%.4f %.4f %.4f", r[0], r[1], r[2]);
  status.add("pod samples without INS", without_ins_);
  status.add("pod samples out of order or repeated", out_of_order_);
  status.add("pod messages rejected", rejected_);
  if (nis.count > 100 && (nis.mean > 3.0 || nis.mean < 0.2)) {
    raise(status, diagnostic_msgs::DiagnosticStatus::WARN, "filter inconsistent (NIS far from 1)");
  }
}

}  // namespace sea_target_geolocation
