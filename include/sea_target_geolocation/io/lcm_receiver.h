/**
 * @file lcm_receiver.h
 * @brief The live LCM input (docs/formats.md, docs/ros.md): one LCM instance on a URL, its handle loop
 * in a thread of its own, every message decoded and validated before a handler sees
 * it. ROS-free; the LcmBridge nodelet turns the handlers into ROS messages.
 *
 * What is rejected (counted, with the reason passed to `rejected`): a message that
 * does not decode as its type (wrong size, fingerprint, a detections count that does
 * not fit), a stamp ≤ 0, an INS pose or pod state outside the ranges locate() accepts
 * (invalidIns/invalidPod). A detections message that decodes is always passed on,
 * whatever its stamp and pixels: the geolocator gives each detection its status.
 */
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "sea_target_geolocation/io/lcm_codec.h"

namespace lcm {
class LCM;
}

namespace sea_target_geolocation {

/// Messages seen per channel since start.
struct LcmCounts {
  std::uint64_t ins = 0, pod = 0, images = 0, detections = 0;
  std::uint64_t rejected_ins = 0, rejected_pod = 0, rejected_images = 0;
  std::uint64_t handle_errors = 0;  ///< lcm handle() failures (for file://: end of the log)
};

class LcmReceiver {
 public:
  struct Handlers {
    std::function<void(const InsSample&)> ins;
    std::function<void(const PodSample&)> pod;
    std::function<void(DetectionImage&&)> detections;
    std::function<void(const std::string& channel, const std::string& why)> rejected;
  };

  /// Opens LCM on @p url ("" = LCM's default, udpm://239.255.76.67:7667?ttl=0) and
  /// subscribes the channels. Throws std::runtime_error when the URL does not open.
  /// Nothing is delivered before start().
  LcmReceiver(const std::string& url, const LcmChannels& channels, Handlers handlers);
  ~LcmReceiver();  ///< stops and joins the thread
  LcmReceiver(const LcmReceiver&) = delete;
  LcmReceiver& operator=(const LcmReceiver&) = delete;

  void start();
  void stop();

  /// Publishes raw bytes on this receiver's own LCM instance (with memq:// the only
  /// way to reach it: tests use it).
  bool publish(const std::string& channel, const void* data, std::size_t size);

  LcmCounts counts() const;

  /// What the LCM thread does with each message: decode, validate, count, hand on.
  /// Public for the fuzzer, which feeds it bytes directly.
  void onMessage(const void* data, std::size_t size, const std::string& channel);

 private:
  void run();

  LcmChannels channels_;
  Handlers handlers_;
  std::unique_ptr<lcm::LCM> lcm_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  struct AtomicCounts {
    std::atomic<std::uint64_t> ins{0}, pod{0}, images{0}, detections{0};
    std::atomic<std::uint64_t> rejected_ins{0}, rejected_pod{0}, rejected_images{0}, handle_errors{0};
  } counts_;
};

}  // namespace sea_target_geolocation
