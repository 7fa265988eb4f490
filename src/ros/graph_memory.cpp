#include "sea_target_geolocation/ros/graph_memory.h"

#include <ros/param.h>

namespace sea_target_geolocation {

GraphMemory::GraphMemory(const ros::NodeHandle& pnh) : pnh_(pnh) {
  from_launch_ = pnh_.getParam("graph_id", graph_) && !graph_.empty();
  if (!from_launch_) ros::param::get("/run_id", graph_);
}

std::optional<std::vector<double>> GraphMemory::recall(const std::string& key) const {
  std::string graph;
  std::vector<double> value;
  if (graph_.empty() || !pnh_.getParam(key + "_graph", graph) || graph != graph_) return std::nullopt;
  if (!pnh_.getParam(key, value)) return std::nullopt;
  return value;
}

void GraphMemory::keep(const std::string& key, const std::vector<double>& value) const {
  if (graph_.empty()) return;
  pnh_.setParam(key, value);
  pnh_.setParam(key + "_graph", graph_);
}

std::string GraphMemory::describe() const {
  if (graph_.empty()) return "no graph id (nothing kept)";
  return (from_launch_ ? "launch " : "roscore run ") + graph_;
}

}  // namespace sea_target_geolocation
