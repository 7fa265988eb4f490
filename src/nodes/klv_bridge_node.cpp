// The KlvBridge job as a node (the nodelet is sea_target_geolocation/KlvBridge).
#include "sea_target_geolocation/ros/klv_bridge.h"
#include "sea_target_geolocation/ros/run_node.h"

int main(int argc, char** argv) {
  return sea_target_geolocation::runNode<sea_target_geolocation::KlvBridge>(argc, argv, "klv_bridge");
}
