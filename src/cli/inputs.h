// The recorded-stream inputs shared by `process`, `convert` (and later `calibrate`):
// three CSVs, or an LCM log, or a bag.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <string>

#include "sea_target_geolocation/streams.h"

namespace sea_target_geolocation::cli {

struct StreamInputs {
  std::string ins, pod, detections, lcm_log, bag;

  /// Registers --ins --pod --detections --lcm-log --bag on @p command.
  void addOptions(CLI::App* command);
  /// Empty when exactly one source is given completely, else what is wrong.
  std::string usageError() const;
  /// Reads the streams (throws std::runtime_error / CsvError on unreadable input);
  /// without @p detections, the INS and pod streams only (see openDetections).
  RecordedStreams read(bool detections = true) const;
  /// Whether the detections can be streamed from a file rather than held in memory.
  bool streamsDetections() const { return lcm_log.empty() && bag.empty(); }
  /// The detections: streamed from detections.csv, else those in @p streams.
  std::unique_ptr<DetectionSource> openDetections(const RecordedStreams& streams) const;
  /// "INS `a`, pod `b`, detections `c`" / "LCM log `x`" / "rosbag `y`", for reports.
  std::string describe() const;
};

}  // namespace sea_target_geolocation::cli
