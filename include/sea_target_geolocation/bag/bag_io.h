/**
 * @file bag_io.h
 * @brief rosbags as pipeline input and simulator/convert output: topics /ins,
 * /pod and /detections with the messages of msg/ (ROS layer; the core has no ROS).
 */
#pragma once

#include <string>
#include <vector>

#include "sea_target_geolocation/core/streams.h"

namespace sea_target_geolocation {

struct BagTopics {
  std::string ins = "/ins";
  std::string pod = "/pod";
  std::string detections = "/detections";
};

/**
 * @brief Reads a bag. Without topic names each stream is found by its message type
 * on whatever topic carries it (a bag recorded from our launch files has them under
 * /seageo/…; two topics with the same type are an error: choose with --ins-topic
 * etc.). Every message's declared lengths are checked against its bytes before it is
 * deserialized; one that does not decode is refused (a DetectionArray becomes one
 * INVALID_INPUT record). Throws InputError when the file is not a readable bag, has
 * no index, or yields no INS, pod or detections messages (naming the topics it holds).
 */
RecordedStreams readBag(const std::string& path, const StreamNames& topics = StreamNames());

/// Writes a flight as a bag, messages stamped and recorded at their sample times; the
/// bag appears under its name only when complete (OutputError otherwise).
void writeBag(const std::string& path, const std::vector<InsSample>& ins, const std::vector<PodSample>& pod,
              const std::vector<Detection>& detections, const BagTopics& topics = BagTopics());

}  // namespace sea_target_geolocation
