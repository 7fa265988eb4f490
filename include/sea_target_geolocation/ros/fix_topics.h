/**
 * @file fix_topics.h
 * @brief One sensor_msgs/NavSatFix topic per target id (`targets/<id>/fix` of the
 * Geolocator, `tracks/<id>/fix` of the Tracker), advertised on first use, at most
 * `max_fix_topics` of them. Ids beyond that get no topic (their results are still in the
 * arrays): they are counted, and the diagnostics say so with the first few ids.
 */
#pragma once

#include <diagnostic_updater/DiagnosticStatusWrapper.h>
#include <ros/ros.h>
#include <sensor_msgs/NavSatFix.h>

#include <cstdint>
#include <map>
#include <set>
#include <string>

namespace sea_target_geolocation {

class FixTopics {
 public:
  /// Topics "<prefix>/<id>/fix" on @p nh; at most the private parameter
  /// `max_fix_topics` of @p pnh (default 256).
  FixTopics(ros::NodeHandle nh, const ros::NodeHandle& pnh, std::string prefix);

  /// Publishes @p fix on @p id's topic; false (and counted) when @p id has none.
  bool publish(std::int64_t id, const sensor_msgs::NavSatFix::ConstPtr& fix);

  std::size_t topics() const { return publishers_.size(); }
  /// Distinct ids that got no topic (counted up to kIdsKept, then only as a total).
  std::size_t idsWithoutTopic() const { return without_.size(); }
  std::uint64_t fixesNotPublished() const { return dropped_; }

  /// "<prefix> fix topics", and a WARN naming the ids without one, if any.
  void report(diagnostic_updater::DiagnosticStatusWrapper& status) const;

  static constexpr std::size_t kIdsKept = 100000;

 private:
  ros::NodeHandle nh_;
  std::string prefix_;
  std::size_t max_ = 256;
  std::map<std::int64_t, ros::Publisher> publishers_;
  std::set<std::int64_t> without_;
  std::uint64_t dropped_ = 0;
};

}  // namespace sea_target_geolocation
