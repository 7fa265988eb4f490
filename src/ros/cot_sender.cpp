#include "sea_target_geolocation/ros/cot_sender.h"

#include <algorithm>
#include <chrono>
#include <vector>

#include "sea_target_geolocation/bag/conversions.h"
#include "sea_target_geolocation/core/numbers.h"
#include "sea_target_geolocation/io/geoid_files.h"
#include "sea_target_geolocation/ros/live_geolocator.h"

namespace sea_target_geolocation {

namespace {

constexpr std::size_t kDelaysKept = 1000;
// The INS going back further than this is a replay starting again: the history resets.
constexpr double kTimeJump_s = 1.0;

double monotonicNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  const std::size_t k = std::min(values.size() - 1, static_cast<std::size_t>(p / 100.0 * values.size()));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

}  // namespace

CotSender::CotSender(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name)
    : name_(name),
      config_(loadNodeConfig(pnh, name)),
      locator_(config_, loadGeoidGrids(config_)),
      timeline_(config_, PoseTimeline::LineOfSight::None),
      limiter_(config_.cot.min_interval_s),
      updater_(nh, pnh),
      in_("tracks", 1.0) {
  std::string destination = "udp://239.2.3.1:6969";
  double retry_s = 5.0, stale_s = 1.0;
  pnh.param("destination", destination, destination);
  pnh.param("platform", platform_, platform_);
  pnh.param("retry_s", retry_s, retry_s);
  pnh.param("stale_s", stale_s, stale_s);
  CotTlsFiles tls;
  pnh.param<std::string>("tls_ca", tls.ca, "");
  pnh.param<std::string>("tls_cert", tls.cert, "");
  pnh.param<std::string>("tls_key", tls.key, "");
  pnh.param<std::string>("tls_password", tls.password, "");
  in_.setStaleAfter(std::max(stale_s, 2.0 * config_.tracking.output_interval_s));
  transport_ = std::make_unique<CotTransport>(CotDestination::parse(destination), retry_s, tls);
  tracks_sub_ = nh.subscribe("tracks", 100, &CotSender::onTracks, this);
  if (platform_) {
    ins_sub_ = nh.subscribe("ins", 1000, &CotSender::onIns, this);
    pod_sub_ = nh.subscribe("pod", 1000, &CotSender::onPod, this);
  }
  poll_timer_ = nh.createWallTimer(ros::WallDuration(0.05), [this](const ros::WallTimerEvent&) {
    transport_->poll(monotonicNow());
  });
  updater_.setHardwareID("sea_target_geolocation");
  updater_.add(name_ + " cot", this, &CotSender::diagnose);
  diagnostics_timer_ = diagnosticsTimer(nh, updater_);
  ROS_INFO_NAMED(name_, "%s: Cursor-on-Target to %s as %s, at most one event per track every %.2f s", name_.c_str(),
                 transport_->destination().describe().c_str(), config_.cot.platform_uid.c_str(),
                 config_.cot.min_interval_s);
}

void CotSender::send(const std::string& xml) {
  if (!transport_->send(xml, monotonicNow()) && !transport_->lastError().empty()) {
    ROS_WARN_THROTTLE_NAMED(10.0, name_, "%s: %s", name_.c_str(), transport_->lastError().c_str());
  }
}

void CotSender::onTracks(const TargetTrackArray::ConstPtr& msg) {
  in_.tick();
  const double stamp = seconds(msg->header.stamp);
  for (const TargetTrack& t : msg->tracks) {
    const TrackState s = trackState(t, stamp);
    if (!limiter_.allow(cotTrackUid(config_.cot, s.target_id), stamp)) {
      ++rate_limited_;
      continue;
    }
    send(cotTrackEvent(s, config_.cot, config_.tracking.delete_after_s, config_.sigmas.surface_m));
    ++track_events_;
    double& sent_fix = last_fix_sent_[s.target_id];
    if (s.last_fix > sent_fix) {  // an event that carries a new detection
      delays_s_.push_back(seconds(ros::Time::now()) - s.last_fix);
      if (delays_s_.size() > kDelaysKept) delays_s_.pop_front();
      sent_fix = s.last_fix;
    }
  }
}

void CotSender::onIns(const InsSolution::ConstPtr& msg) {
  const InsSample sample = insSample(*msg);
  if (!timeline_.ins().samples().empty() && sample.stamp < timeline_.ins().samples().back().stamp - kTimeJump_s) {
    timeline_ = PoseTimeline(config_, PoseTimeline::LineOfSight::None);  // a replay started again
    limiter_ = CotRateLimiter(config_.cot.min_interval_s);
    last_fix_sent_.clear();
  }
  timeline_.addIns(sample);
  timeline_.forgetOld();
  sendPlatform(sample.stamp);
}

void CotSender::onPod(const PodState::ConstPtr& msg) { timeline_.addPod(podSample(*msg)); }

void CotSender::sendPlatform(double stamp) {
  if (!limiter_.allow(config_.cot.platform_uid, stamp)) return;
  const auto view = platformViewAt(locator_, timeline_, stamp);
  if (!view) {
    limiter_.forget(config_.cot.platform_uid);  // try again with the next sample
    return;
  }
  send(cotPlatformEvent(*view, config_.cot, 10.0 * config_.cot.min_interval_s));
  ++platform_events_;
}

void CotSender::diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) {
  status.summary(diagnostic_msgs::DiagnosticStatus::OK, "sending to " + transport_->destination().describe());
  if (!transport_->lastError().empty()) {
    raise(status, diagnostic_msgs::DiagnosticStatus::WARN, transport_->lastError() + " (retrying)");
  } else if (transport_->destination().protocol != CotDestination::Protocol::Udp && !transport_->connected()) {
    raise(status, diagnostic_msgs::DiagnosticStatus::WARN, "connecting");
  }
  const std::vector<double> delays(delays_s_.begin(), delays_s_.end());
  status.add("destination", transport_->destination().describe());
  status.add("track events", track_events_);
  status.add("platform events", platform_events_);
  status.add("rate limited", rate_limited_);
  status.add("sent", transport_->sent());
  status.add("failed", transport_->failed());
  status.add("dropped (queue full)", transport_->dropped());
  status.add("connection attempts", transport_->reconnects());
  status.add("detection to event p50 (s)", fixed(percentile(delays, 50), 3));
  status.add("detection to event p99 (s)", fixed(percentile(delays, 99), 3));
  in_.report(status);
}

}  // namespace sea_target_geolocation
