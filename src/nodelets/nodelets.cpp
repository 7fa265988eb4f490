// The nodelets of docs/ros.md. Each only constructs its job class (include/…/ros/) on the
// nodelet's handles; the same classes run as nodes (src/nodes/). Callbacks of one
// nodelet come from its single-threaded queue, so the jobs need no locks of their own.
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <exception>
#include <memory>

#include "sea_target_geolocation/ros/cot_sender.h"
#include "sea_target_geolocation/ros/frame_chain_publisher.h"
#include "sea_target_geolocation/ros/image_overlay.h"
#include "sea_target_geolocation/ros/klv_bridge.h"
#include "sea_target_geolocation/ros/lcm_bridge.h"
#include "sea_target_geolocation/ros/live_attitude_filter.h"
#include "sea_target_geolocation/ros/live_geolocator.h"
#include "sea_target_geolocation/ros/live_tracker.h"
#include "sea_target_geolocation/ros/standard_inputs.h"

namespace sea_target_geolocation {

template <typename Job>
class JobNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    try {
      job_ = std::make_unique<Job>(getNodeHandle(), getPrivateNodeHandle(), getName());
    } catch (const std::exception& e) {
      // A bad configuration or LCM URL: say so, and fail the load, so that the loader
      // process exits and a launch whose node is required="true" stops (the manager
      // itself lives on for its other nodelets).
      NODELET_FATAL("%s", e.what());
      throw;
    }
  }
  std::unique_ptr<Job> job_;
};

class LcmBridgeNodelet : public JobNodelet<LcmBridge> {};
class FrameChainNodelet : public JobNodelet<FrameChainPublisher> {};
class AttitudeFilterNodelet : public JobNodelet<LiveAttitudeFilter> {};
class GeolocatorNodelet : public JobNodelet<LiveGeolocator> {};
class ImageOverlayNodelet : public JobNodelet<ImageOverlay> {};
class TrackerNodelet : public JobNodelet<LiveTracker> {};
class StandardInputsNodelet : public JobNodelet<StandardInputs> {};
class CotSenderNodelet : public JobNodelet<CotSender> {};
class KlvBridgeNodelet : public JobNodelet<KlvBridge> {};

}  // namespace sea_target_geolocation

PLUGINLIB_EXPORT_CLASS(sea_target_geolocation::LcmBridgeNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(sea_target_geolocation::FrameChainNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(sea_target_geolocation::AttitudeFilterNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(sea_target_geolocation::GeolocatorNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(sea_target_geolocation::ImageOverlayNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(sea_target_geolocation::TrackerNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(sea_target_geolocation::StandardInputsNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(sea_target_geolocation::CotSenderNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(sea_target_geolocation::KlvBridgeNodelet, nodelet::Nodelet)
