#include "sea_target_geolocation/ros/fix_topics.h"

#include <algorithm>
#include <sstream>

#include "sea_target_geolocation/ros/stream_monitor.h"

namespace sea_target_geolocation {

FixTopics::FixTopics(ros::NodeHandle nh, const ros::NodeHandle& pnh, std::string prefix)
    : nh_(std::move(nh)), prefix_(std::move(prefix)) {
  int max_topics = static_cast<int>(max_);
  pnh.param("max_fix_topics", max_topics, max_topics);
  max_ = static_cast<std::size_t>(std::max(0, max_topics));
}

bool FixTopics::publish(std::int64_t id, const sensor_msgs::NavSatFix::ConstPtr& fix) {
  auto it = publishers_.find(id);
  if (it == publishers_.end()) {
    if (publishers_.size() >= max_) {
      ++dropped_;
      if (without_.size() < kIdsKept) without_.insert(id);
      return false;
    }
    it = publishers_.emplace(id, nh_.advertise<sensor_msgs::NavSatFix>(prefix_ + "/" + std::to_string(id) + "/fix", 10))
             .first;
  }
  it->second.publish(fix);
  return true;
}

void FixTopics::report(diagnostic_updater::DiagnosticStatusWrapper& status) const {
  status.add(prefix_ + " fix topics", publishers_.size());
  status.add(prefix_ + " fix topics allowed (max_fix_topics)", max_);
  status.add(prefix_ + " ids without a fix topic", without_.size());
  if (without_.empty()) return;
  std::ostringstream ids;
  std::size_t shown = 0;
  for (std::int64_t id : without_) {
    if (shown++ == 5) {
      ids << ", …";
      break;
    }
    ids << (shown > 1 ? ", " : "") << id;
  }
  raise(status, diagnostic_msgs::DiagnosticStatus::WARN,
        std::to_string(without_.size()) + " target ids have no " + prefix_ + "/ID/fix topic (max_fix_topics " +
            std::to_string(max_) + "; ids " + ids.str() + "); their results are in the arrays");
}

}  // namespace sea_target_geolocation
