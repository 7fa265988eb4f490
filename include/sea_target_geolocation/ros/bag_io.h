/**
 * @file bag_io.h
 * @brief rosbags as pipeline input and simulator/convert output: topics /ins,
 * /pod and /detections with the messages of msg/ (ROS layer; the core has no ROS).
 */
#pragma once

#include <string>
#include <vector>

#include "sea_target_geolocation/streams.h"

namespace sea_target_geolocation {

struct BagTopics {
  std::string ins = "/ins";
  std::string pod = "/pod";
  std::string detections = "/detections";
};

/// Reads a bag; messages of other types on our topics are reported as rejected.
/// Throws std::runtime_error when the bag cannot be opened.
RecordedStreams readBag(const std::string& path, const BagTopics& topics = BagTopics());

/// Writes a flight as a bag, messages stamped and recorded at their sample times.
void writeBag(const std::string& path, const std::vector<InsSample>& ins, const std::vector<PodSample>& pod,
              const std::vector<Detection>& detections, const BagTopics& topics = BagTopics());

}  // namespace sea_target_geolocation
