/**
 * @file klv_bridge.h
 * @brief The KlvBridge job (docs/ros.md): a pod's MISB ST 0601 metadata live — MPEG-TS
 * from `url` (`udp://HOST:PORT`, libavformat; or a file) — published as InsSolution on
 * `ins` and PodState on `pod` at each packet's own time (tag 2), by the mapping of
 * `process --klv` (io/klv_streams.h klvSamples, the ST 0601 conventions and `klv.*` of
 * the configuration applied), so that a modern pod plugs into the graph with no LCM or
 * ROS driver. With `video`, the stream's first video stream is decoded and published as
 * sensor_msgs/Image (bgr8) on `image`, each picture stamped on the KLV clock (its
 * presentation time placed by the latest KLV packet's: klv::TransportStreamReader), in
 * the frame pod_camera_optical. Reading runs in a thread of its own; a stream that falls silent for
 * `timeout_s` or ends is opened again after `retry_s` (an encoder that restarts), and
 * nothing the stream holds stops the job: packets missing (by their time stamps), PES
 * packets corrupt, sets failing their checksum and samples refused (a tag missing, a value
 * out of range) are counted in the diagnostics. The other jobs take the same conventions
 * when the launch sets `klv_conventions` (geolocation.launch does with `klv_url`).
 */
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <image_transport/image_transport.h>
#include <ros/ros.h>

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "sea_target_geolocation/core/config.h"
#include "sea_target_geolocation/geometry/surface.h"
#include "sea_target_geolocation/io/klv.h"
#include "sea_target_geolocation/ros/stream_monitor.h"

namespace sea_target_geolocation {

class KlvBridge {
 public:
  /// Parameters `url` (required), `timeout_s` (2), `retry_s` (1), `video` (false),
  /// `config_files`.
  KlvBridge(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name);
  ~KlvBridge();
  KlvBridge(const KlvBridge&) = delete;
  KlvBridge& operator=(const KlvBridge&) = delete;

 private:
  void run();
  /// Reads one opening of the stream to its end.
  void readOnce(const std::string& url);
  void publish(const klv::ReadPacket& packet);
  void publish(klv::VideoFrame& frame);
  /// Adds what the reader's video counts grew by since @p before (then set to @p now).
  void countVideo(const klv::VideoStats& now, klv::VideoStats& before);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status);

  std::string name_;
  Config config_;
  std::shared_ptr<const GeoidModel> geoid_;
  std::string url_;
  double timeout_s_ = 2.0, retry_s_ = 1.0;
  bool video_ = false;
  ros::Publisher ins_pub_, pod_pub_;
  image_transport::Publisher image_pub_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> packets_{0}, ins_{0}, pod_{0}, ins_refused_{0}, pod_refused_{0}, openings_{0};
  std::atomic<std::uint64_t> missing_{0}, corrupt_{0}, bad_checksum_{0};
  std::atomic<std::uint64_t> frames_{0}, frames_damaged_{0}, frames_unstamped_{0}, video_refused_{0};
  std::mutex mutex_;
  std::string last_problem_;   ///< guarded by mutex_
  std::string video_problem_;  ///< guarded by mutex_: why there is no video
  std::atomic<double> last_packet_wall_s_{0.0};  ///< wall time of the latest packet (0: none yet)
  diagnostic_updater::Updater updater_;
  ros::WallTimer diagnostics_timer_;
  std::thread thread_;  ///< last: started when everything it uses is there
};

/// `url` with libavformat's UDP read timeout (µs) added when it is udp:// and has none.
std::string klvUrlWithTimeout(const std::string& url, double timeout_s);

}  // namespace sea_target_geolocation
