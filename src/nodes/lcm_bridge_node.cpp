// The LcmBridge job as a node (the nodelet is sea_target_geolocation/LcmBridge).
#include "sea_target_geolocation/ros/lcm_bridge.h"
#include "sea_target_geolocation/ros/run_node.h"

int main(int argc, char** argv) {
  return sea_target_geolocation::runNode<sea_target_geolocation::LcmBridge>(argc, argv, "lcm_bridge");
}
