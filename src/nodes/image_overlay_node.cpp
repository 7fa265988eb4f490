// The ImageOverlay job as a node (the nodelet is sea_target_geolocation/ImageOverlay).
#include "sea_target_geolocation/ros/image_overlay.h"
#include "sea_target_geolocation/ros/run_node.h"

int main(int argc, char** argv) {
  return sea_target_geolocation::runNode<sea_target_geolocation::ImageOverlay>(argc, argv, "image_overlay");
}
