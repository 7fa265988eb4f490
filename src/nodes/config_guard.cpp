// The launch files' guard (docs/ros.md, "Restarts"): it loads the configuration the
// jobs will load, once, and stops the launch when that fails (it is the one required
// node). Then it stays up doing nothing: a required node that ends ends the launch, and
// the jobs themselves respawn, so that a configuration that cannot load still stops
// the launch while a job that dies comes back.
#include <ros/ros.h>

#include <string>
#include <vector>

#include "sea_target_geolocation/core/config.h"
#include "sea_target_geolocation/ros/standard_inputs.h"
#include "sea_target_geolocation/io/config_yaml.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "config_guard");
  ros::NodeHandle pnh("~");
  std::vector<std::string> files;
  pnh.getParam("config_files", files);
  try {
    const sea_target_geolocation::Config config = sea_target_geolocation::loadConfig(files);
    bool standard_inputs = false;
    pnh.getParam("standard_inputs", standard_inputs);
    // (The StandardInputs job's own parameters, beside this node in the namespace.)
    if (standard_inputs) sea_target_geolocation::checkStandardInputs(ros::NodeHandle(ros::NodeHandle(), "standard_inputs"), config);
  } catch (const sea_target_geolocation::ConfigError& e) {
    ROS_FATAL("%s: the configuration cannot be loaded, so the launch stops: %s", ros::this_node::getName().c_str(), e.what());
    return 1;
  }
  ROS_INFO("%s: configuration of %zu file(s) loads", ros::this_node::getName().c_str(), files.size());
  ros::spin();
  return 0;
}
