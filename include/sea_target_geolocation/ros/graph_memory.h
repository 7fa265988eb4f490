/**
 * @file graph_memory.h
 * @brief What a job keeps for the life of its graph: values on the parameter server,
 * under the job's private namespace, tagged with the graph they belong to. A job that
 * restarts inside the same graph (a respawn, a nodelet reloaded) finds them again; a
 * new launch does not.
 */
#pragma once

#include <ros/node_handle.h>

#include <optional>
#include <string>
#include <vector>

namespace sea_target_geolocation {

class GraphMemory {
 public:
  /// The graph is the private parameter `graph_id` (the launch files pass
  /// `$(anon seageo)`, one per roslaunch), else the master's `/run_id` (one per roscore).
  explicit GraphMemory(const ros::NodeHandle& pnh);

  /// `~key` if it was kept in this graph, else nothing.
  std::optional<std::vector<double>> recall(const std::string& key) const;
  /// Keeps @p value as `~key` (and `~key_graph`, the graph's id).
  void keep(const std::string& key, const std::vector<double>& value) const;

  /// "launch <id>" or "roscore run <id>", for log lines.
  std::string describe() const;
  /// The parameter's full name, for log lines.
  std::string parameterName(const std::string& key) const { return pnh_.resolveName(key); }

 private:
  ros::NodeHandle pnh_;
  std::string graph_;
  bool from_launch_ = false;
};

}  // namespace sea_target_geolocation
