/**
 * @file stream_monitor.h
 * @brief Diagnostics of one input or output stream: message count, rate over the last
 * seconds, age of the newest message, stale after a configured silence (wall clock,
 * so that a replay at any speed and a live feed are judged alike). Thread-safe: the
 * LCM bridge counts from its LCM thread.
 */
#pragma once

#include <diagnostic_updater/DiagnosticStatusWrapper.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>

#include <deque>
#include <mutex>
#include <string>

namespace sea_target_geolocation {

class StreamMonitor {
 public:
  StreamMonitor(std::string name, double stale_after_s) : name_(std::move(name)), stale_after_s_(stale_after_s) {}

  void setStaleAfter(double seconds) { stale_after_s_ = seconds; }

  /// @p n messages (or items) arrived now.
  void tick(std::uint64_t n = 1);

  std::uint64_t count() const;
  /// Messages per second over the last few seconds.
  double rate() const;
  /// Seconds since the newest message; infinite before the first.
  double age() const;
  /// Silent for longer than stale_after_s (or never heard from).
  bool stale() const { return age() > stale_after_s_; }

  /// Adds "<name> count", "<name> rate (Hz)", "<name> age (s)" and raises the status
  /// to WARN when the stream is stale (ERROR when it never started).
  void report(diagnostic_updater::DiagnosticStatusWrapper& status) const;

  const std::string& name() const { return name_; }

 private:
  std::string name_;
  double stale_after_s_;
  mutable std::mutex mutex_;
  std::uint64_t count_ = 0;
  std::deque<std::pair<ros::WallTime, std::uint64_t>> recent_;
  ros::WallTime last_;
  bool started_ = false;
};

/// A wall timer that publishes @p updater's diagnostics once a second of wall time,
/// whatever ROS time does: diagnostic_updater's own schedule runs on ROS time, which
/// under use_sim_time (replay.launch) stops with the bag, so the last counts would never
/// go out. Every job keeps the returned timer.
ros::WallTimer diagnosticsTimer(ros::NodeHandle& nh, diagnostic_updater::Updater& updater);

/// Raises @p status to at least @p level and adds @p message to its summary (the
/// first problem replaces the "OK" text; later ones are appended).
void raise(diagnostic_updater::DiagnosticStatusWrapper& status, unsigned char level, const std::string& message);

}  // namespace sea_target_geolocation
