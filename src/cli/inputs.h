// The recorded-stream inputs shared by `process`, `convert` and `calibrate`: three
// CSVs, or an LCM log, or a bag, with the topics or channels to read.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <string>

#include "sea_target_geolocation/core/config.h"
#include "sea_target_geolocation/io/output_file.h"
#include "sea_target_geolocation/core/streams.h"

namespace sea_target_geolocation::cli {

struct StreamInputs {
  std::string ins, pod, detections, lcm_log, bag, klv;
  bool klv_range = false;  ///< --klv-range: tag 21 is a measured laser range
  StreamNames topics, channels;  ///< for --bag, --lcm-log; empty names: found by type

  /// Registers --ins --pod --detections --lcm-log --bag and the topic and channel
  /// options on @p command.
  void addOptions(CLI::App* command);
  /// Empty when exactly one source is given completely, else what is wrong.
  std::string usageError() const;
  /// Opens the input: the pose streams read, the detections ready for passes.
  /// Throws InputError, CsvError or std::runtime_error on an input that cannot be used.
  std::unique_ptr<RecordedInput> open() const;
  /// The same, and a KLV recording (--klv) with @p config (applyKlvConventions done:
  /// see klvConfig()); the result is then a KlvInput.
  std::unique_ptr<RecordedInput> open(const Config& config) const;
  /// @p config with ST 0601's conventions when --klv is given (docs/cli.md), else as it is.
  Config klvConfig(Config config) const;
  /// Adds the files given to @p paths as inputs, each named by its option.
  void addTo(RunPaths& paths) const;
  /// "INS `a`, pod `b`, detections `c`" / "LCM log `x`" / "rosbag `y`", for reports.
  std::string describe() const;
};

/// Prints what reading found that a person should know (the streams chosen, damage,
/// the first refused samples) to stderr unless @p quiet; returns the number of
/// refused samples.
std::uint64_t reportInputProblems(const RecordedStreams& streams, bool quiet, const char* command);

}  // namespace sea_target_geolocation::cli
