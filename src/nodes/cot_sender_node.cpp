// The CotSender job as a node (the nodelet is sea_target_geolocation/CotSender).
#include "sea_target_geolocation/ros/cot_sender.h"
#include "sea_target_geolocation/ros/run_node.h"

int main(int argc, char** argv) {
  return sea_target_geolocation::runNode<sea_target_geolocation::CotSender>(argc, argv, "cot_sender");
}
