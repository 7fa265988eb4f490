// sea_target_geolocation/FrameChain: constructs the wrapper and returns.
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>

#include "sea_target_geolocation/ros/frame_chain_publisher.h"

namespace sea_target_geolocation {

class FrameChainNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    try {
      publisher_ = std::make_unique<FrameChainPublisher>(getNodeHandle(), getPrivateNodeHandle(), getName());
    } catch (const ConfigError& e) {
      NODELET_FATAL("configuration error: %s", e.what());
    }
  }
  std::unique_ptr<FrameChainPublisher> publisher_;
};

}  // namespace sea_target_geolocation

PLUGINLIB_EXPORT_CLASS(sea_target_geolocation::FrameChainNodelet, nodelet::Nodelet)
