/**
 * @file frame_chain_publisher.h
 * @brief The FrameChain job (SPEC §6): INS and pod messages → the TF tree of
 * frame_chain.h. The datum (earth → map) is the configured one or the first valid
 * fix; the installation (base_link → pod_base) and the optical axes are static.
 */
#pragma once

#include <ros/ros.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include <optional>
#include <string>

#include "sea_target_geolocation/InsSolution.h"
#include "sea_target_geolocation/PodState.h"
#include "sea_target_geolocation/config.h"
#include "sea_target_geolocation/ros/frame_chain.h"
#include "sea_target_geolocation/surface.h"

namespace sea_target_geolocation {

class FrameChainPublisher {
 public:
  /// Parameters (private handle): `config_files` (list of YAML paths, the CLI's
  /// --config), `datum_lat_deg`/`datum_lon_deg`/`datum_height_m` (optional).
  /// Subscribes `ins`, `pod` on @p nh. Throws ConfigError on a bad configuration.
  FrameChainPublisher(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name);

  std::uint64_t rejected() const { return rejected_; }

 private:
  void onIns(const InsSolution::ConstPtr& msg);
  void onPod(const PodState::ConstPtr& msg);
  void publishStatic();

  std::string name_;
  Config config_;
  std::shared_ptr<const GeoidModel> geoid_;  ///< for msl INS heights, opened once
  std::optional<GeodeticPoint> datum_;
  std::optional<PodAngles> last_pod_;
  bool static_sent_ = false;
  std::uint64_t rejected_ = 0;
  tf2_ros::TransformBroadcaster broadcaster_;
  tf2_ros::StaticTransformBroadcaster static_broadcaster_;
  ros::Subscriber ins_sub_, pod_sub_;
};

}  // namespace sea_target_geolocation
