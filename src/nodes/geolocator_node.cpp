// The LiveGeolocator job as a node (the nodelet is sea_target_geolocation/Geolocator).
#include "sea_target_geolocation/ros/live_geolocator.h"
#include "sea_target_geolocation/ros/run_node.h"

int main(int argc, char** argv) {
  return sea_target_geolocation::runNode<sea_target_geolocation::LiveGeolocator>(argc, argv, "geolocator");
}
