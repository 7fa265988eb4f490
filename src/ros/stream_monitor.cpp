#include "sea_target_geolocation/ros/stream_monitor.h"

#include <algorithm>
#include <cmath>

namespace sea_target_geolocation {

namespace {
constexpr double kRateWindow_s = 5.0;
}

void StreamMonitor::tick(std::uint64_t n) {
  const ros::WallTime now = ros::WallTime::now();
  std::lock_guard<std::mutex> lock(mutex_);
  count_ += n;
  last_ = now;
  started_ = true;
  recent_.emplace_back(now, n);
  while (!recent_.empty() && (now - recent_.front().first).toSec() > kRateWindow_s) recent_.pop_front();
}

std::uint64_t StreamMonitor::count() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return count_;
}

double StreamMonitor::rate() const {
  const ros::WallTime now = ros::WallTime::now();
  std::lock_guard<std::mutex> lock(mutex_);
  std::uint64_t n = 0;
  for (const auto& r : recent_) {
    if ((now - r.first).toSec() <= kRateWindow_s) n += r.second;
  }
  return static_cast<double>(n) / kRateWindow_s;
}

double StreamMonitor::age() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!started_) return INFINITY;
  return (ros::WallTime::now() - last_).toSec();
}

void StreamMonitor::report(diagnostic_updater::DiagnosticStatusWrapper& status) const {
  const double a = age();
  status.add(name_ + " count", count());
  status.addf(name_ + " rate (Hz)", "%.1f", rate());
  status.add(name_ + " age (s)", std::isfinite(a) ? std::to_string(a) : std::string("never received"));
  if (!std::isfinite(a)) {
    raise(status, diagnostic_msgs::DiagnosticStatus::ERROR, name_ + " never received");
  } else if (a > stale_after_s_) {
    raise(status, diagnostic_msgs::DiagnosticStatus::WARN, name_ + " stale");
  }
}

void raise(diagnostic_updater::DiagnosticStatusWrapper& status, unsigned char level, const std::string& message) {
  if (status.level == diagnostic_msgs::DiagnosticStatus::OK) {
    status.summary(level, message);
  } else {
    status.summary(std::max<unsigned char>(status.level, level), status.message + "; " + message);
  }
}

ros::WallTimer diagnosticsTimer(ros::NodeHandle& nh, diagnostic_updater::Updater& updater) {
  return nh.createWallTimer(ros::WallDuration(1.0), [&updater](const ros::WallTimerEvent&) { updater.force_update(); });
}

}  // namespace sea_target_geolocation
