// The StandardInputs job as a node (the nodelet is sea_target_geolocation/StandardInputs).
#include "sea_target_geolocation/ros/run_node.h"
#include "sea_target_geolocation/ros/standard_inputs.h"

int main(int argc, char** argv) {
  return sea_target_geolocation::runNode<sea_target_geolocation::StandardInputs>(argc, argv, "standard_inputs");
}
