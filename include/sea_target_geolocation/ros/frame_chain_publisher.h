/**
 * @file frame_chain_publisher.h
 * @brief The FrameChain job (docs/ros.md): INS and pod messages → the TF tree of
 * frame_chain.h. The datum (earth → map) is the configured one or the first valid
 * fix; the installation (base_link → pod_base) and the optical axes are static. A
 * first-fix datum is kept on the parameter server for the life of the graph
 * (GraphMemory): a FrameChain restarted inside the same launch keeps `map` where it was.
 * Every message is checked with the core's validation (validation.h).
 */
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include <optional>
#include <string>

#include "sea_target_geolocation/InsSolution.h"
#include "sea_target_geolocation/PodState.h"
#include "sea_target_geolocation/core/config.h"
#include "sea_target_geolocation/core/stream_clock.h"
#include "sea_target_geolocation/ros/frame_chain.h"
#include "sea_target_geolocation/ros/graph_memory.h"
#include "sea_target_geolocation/ros/stream_monitor.h"
#include "sea_target_geolocation/geometry/surface.h"

namespace sea_target_geolocation {

class FrameChainPublisher {
 public:
  /// Parameters (private handle): `config_files` (list of YAML paths, the CLI's
  /// --config), `datum_lat_deg`/`datum_lon_deg`/`datum_height_m` (optional), `stale_s`,
  /// `graph_id` (GraphMemory). Sets `first_fix_datum` (lat, lon, height).
  /// Subscribes `ins`, `pod` on @p nh. Throws ConfigError on a bad configuration.
  FrameChainPublisher(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name);

  std::uint64_t rejected() const { return rejected_; }
  const std::optional<GeodeticPoint>& datum() const { return datum_; }
  static constexpr const char* kDatumKey = "first_fix_datum";

 private:
  enum class Input : std::size_t { Ins, Pod };  ///< LiveClock's inputs
  void onIns(const InsSolution::ConstPtr& msg);
  void onPod(const PodState::ConstPtr& msg);
  void reject(const char* what, const char* why);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status);

  std::string name_;
  Config config_;
  LiveClock clock_{1.0};
  std::unique_ptr<InsHeightModel> ins_heights_;  ///< msl INS heights → ellipsoidal (ins.geoid), opened once
  GraphMemory memory_;
  std::optional<GeodeticPoint> datum_;
  std::string datum_source_;
  std::optional<PodAngles> last_pod_;
  bool static_sent_ = false;
  std::uint64_t rejected_ = 0;
  tf2_ros::TransformBroadcaster broadcaster_;
  tf2_ros::StaticTransformBroadcaster static_broadcaster_;
  ros::Subscriber ins_sub_, pod_sub_;
  diagnostic_updater::Updater updater_;
  ros::WallTimer timer_;
  StreamMonitor ins_in_{"ins", 1.0}, pod_in_{"pod", 1.0};
  std::uint64_t rejected_reported_ = 0;
};

}  // namespace sea_target_geolocation
