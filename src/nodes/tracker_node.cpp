// The LiveTracker job as a node (the nodelet is sea_target_geolocation/Tracker).
#include "sea_target_geolocation/ros/live_tracker.h"
#include "sea_target_geolocation/ros/run_node.h"

int main(int argc, char** argv) {
  return sea_target_geolocation::runNode<sea_target_geolocation::LiveTracker>(argc, argv, "tracker");
}
