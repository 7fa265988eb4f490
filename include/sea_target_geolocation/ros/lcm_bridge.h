/**
 * @file lcm_bridge.h
 * @brief The LcmBridge job (docs/ros.md): LCM channels INS, POD, DETECTIONS → the ROS
 * messages `ins`, `pod`, `detections`. The LCM loop runs in the LcmReceiver's own
 * thread; every message is decoded and validated there (see lcm_receiver.h for what
 * is rejected) and published as a shared message, so nodelets downstream in the same
 * manager get it without a copy.
 */
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>

#include <atomic>
#include <memory>
#include <mutex>
#include <string>

#include "sea_target_geolocation/io/lcm_receiver.h"
#include "sea_target_geolocation/ros/stream_monitor.h"

namespace sea_target_geolocation {

class LcmBridge {
 public:
  /// Private parameters: `lcm_url` ("" = LCM's default multicast URL), `ins_channel`,
  /// `pod_channel`, `detections_channel`, `stale_s`. Throws std::runtime_error when the
  /// URL does not open.
  LcmBridge(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name);
  ~LcmBridge();

  LcmReceiver& receiver() { return *receiver_; }
  /// Address of the last DetectionArray published (for the zero-copy test).
  const void* lastDetectionsAddress() const { return last_detections_; }

 private:
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status);

  std::string name_;
  ros::Publisher ins_pub_, pod_pub_, detections_pub_;
  diagnostic_updater::Updater updater_;
  ros::WallTimer timer_;
  StreamMonitor ins_out_, pod_out_, images_out_;
  std::mutex mutex_;
  std::string last_rejection_;
  std::uint64_t invalid_stamps_ = 0;
  std::uint64_t rejections_reported_ = 0;
  std::atomic<const void*> last_detections_{nullptr};
  std::unique_ptr<LcmReceiver> receiver_;  ///< last: its thread stops first
};

}  // namespace sea_target_geolocation
