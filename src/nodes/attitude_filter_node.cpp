// The LiveAttitudeFilter job as a node (the nodelet is sea_target_geolocation/AttitudeFilter).
#include "sea_target_geolocation/ros/live_attitude_filter.h"
#include "sea_target_geolocation/ros/run_node.h"

int main(int argc, char** argv) {
  return sea_target_geolocation::runNode<sea_target_geolocation::LiveAttitudeFilter>(argc, argv, "attitude_filter");
}
