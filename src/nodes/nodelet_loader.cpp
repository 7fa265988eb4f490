// Loads one nodelet into its manager and keeps it loaded, for the launch files in place
// of `nodelet load` when jobs respawn (docs/ros.md, "Restarts"): a loader that is
// started again unloads what its predecessor left in the manager first, so the job is
// back at once (`nodelet load` is refused until the manager's bond times out); and when
// the manager itself restarts (a crash of any of its nodelets takes it down) the loader
// sees the new manager and loads the nodelet into it again, without dying itself. On
// shutdown it unloads the nodelet. No bond: a dead loader leaves its nodelet working.
//
// Usage (as a launch file's node): nodelet_loader PACKAGE/TYPE MANAGER [ARGS...]
#include <nodelet/NodeletList.h>
#include <nodelet/NodeletLoad.h>
#include <nodelet/NodeletUnload.h>
#include <ros/ros.h>

#include <algorithm>
#include <csignal>
#include <string>
#include <vector>

namespace {

volatile std::sig_atomic_t g_stop = 0;
extern "C" void stop(int) { g_stop = 1; }

/// The manager process's XML-RPC URI (a new one when it restarts), or empty.
std::string uriOf(const std::string& manager) {
  XmlRpc::XmlRpcValue request, response, payload;
  request[0] = ros::this_node::getName();
  request[1] = manager;
  if (!ros::master::execute("lookupNode", request, response, payload, false)) return "";
  return payload.getType() == XmlRpc::XmlRpcValue::TypeString ? static_cast<std::string>(payload) : "";
}

void unload(const std::string& manager, const std::string& name) {
  nodelet::NodeletList list;
  if (!ros::service::call(manager + "/list", list)) return;
  if (std::find(list.response.nodelets.begin(), list.response.nodelets.end(), name) == list.response.nodelets.end()) return;
  nodelet::NodeletUnload srv;
  srv.request.name = name;
  ros::service::call(manager + "/unload_nodelet", srv);
}

bool load(const std::string& manager, const std::string& name, const std::string& type,
          const std::vector<std::string>& args) {
  nodelet::NodeletLoad srv;
  srv.request.name = name;
  srv.request.type = type;
  for (const auto& [from, to] : ros::names::getRemappings()) {
    srv.request.remap_source_args.push_back(from);
    srv.request.remap_target_args.push_back(to);
  }
  srv.request.my_argv = args;
  return ros::service::call(manager + "/load_nodelet", srv) && srv.response.success;
}

/// Loads the nodelet into the manager running now; false when the load is refused.
bool loadOnce(const std::string& manager, const std::string& name, const std::string& type,
              const std::vector<std::string>& args, std::string& uri) {
  while (!g_stop && ros::ok() && !ros::service::waitForService(manager + "/load_nodelet", ros::Duration(0.5))) {
  }
  if (g_stop || !ros::ok()) return true;
  uri = uriOf(manager);
  unload(manager, name);  // what a predecessor of this loader left there
  if (!load(manager, name, type, args)) {
    ROS_FATAL("%s: the manager %s refused to load %s (its log says why)", name.c_str(), manager.c_str(), type.c_str());
    return false;
  }
  ROS_INFO("%s: %s loaded into %s", name.c_str(), type.c_str(), manager.c_str());
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "nodelet_loader", ros::init_options::NoSigintHandler);
  std::vector<std::string> args;
  ros::removeROSArgs(argc, argv, args);
  if (args.size() < 3) {
    ROS_FATAL("usage: nodelet_loader PACKAGE/TYPE MANAGER [ARGS...]");
    return 2;
  }
  std::signal(SIGINT, stop);
  std::signal(SIGTERM, stop);
  const std::string type = args[1];
  const std::string manager = ros::names::resolve(args[2]);
  const std::string name = ros::this_node::getName();
  const std::vector<std::string> nodelet_args(args.begin() + 3, args.end());
  ros::NodeHandle nh;  // (keeps the node up)
  std::string uri;
  while (!g_stop && ros::ok()) {
    if (!loadOnce(manager, name, type, nodelet_args, uri)) return 1;
    while (!g_stop && ros::ok() && uriOf(manager) == uri) ros::WallDuration(0.1).sleep();
    if (!g_stop && ros::ok()) ROS_WARN("%s: the manager %s restarted: loading %s again", name.c_str(), manager.c_str(), type.c_str());
  }
  unload(manager, name);
  ros::shutdown();
  return 0;
}
