// The FrameChainPublisher job as a node (the nodelet is sea_target_geolocation/FrameChain).
#include "sea_target_geolocation/ros/frame_chain_publisher.h"
#include "sea_target_geolocation/ros/run_node.h"

int main(int argc, char** argv) {
  return sea_target_geolocation::runNode<sea_target_geolocation::FrameChainPublisher>(argc, argv, "frame_chain");
}
