// seageo convert: recorded streams between CSV, LCM log and rosbag; a flight as CoT events.
#include <filesystem>
#include <iostream>
#include <memory>

#include "commands.h"
#include "inputs.h"
#include "sea_target_geolocation/io/output_file.h"
#include "sea_target_geolocation/io/lcm_log.h"
#include "sea_target_geolocation/bag/bag_io.h"
#include "sea_target_geolocation/io/stream_csv.h"
#include "sea_target_geolocation/core/streams.h"
#include "sea_target_geolocation/io/config_yaml.h"
#include "sea_target_geolocation/app/cot_replay.h"

namespace sea_target_geolocation::cli {

namespace {

struct ConvertOptions {
  std::vector<std::string> configs;
  StreamInputs inputs;
  std::string to_csv, to_lcm_log, to_bag, cot;
  std::string on_error = "skip";
};

/// The detections that parse; those that do not are counted in @p unreadable and the
/// first 20 named on stderr (never dropped without a word).
std::vector<Detection> readableDetections(const RecordedInput& input, std::uint64_t& unreadable) {
  std::vector<Detection> detections;
  const auto source = input.detections();
  while (const DetectionRecord* d = source->next()) {
    if (d->parsed()) {
      detections.push_back(d->detection);
    } else if (++unreadable <= 20) {
      std::cerr << input.streams.where(*d) << ": " << d->parseError() << " (not converted)\n";
    }
  }
  return detections;
}

/// --to-csv: the three stream files, and for KLV the configuration of its conventions.
void writeCsvFolder(const ConvertOptions& o, const Config& config, const RecordedStreams& streams,
                    const std::vector<Detection>& detections, OutputFolder& folder,
                    const std::vector<std::string>& csv_names) {
  folder.begin();
  writeInsCsv(o.to_csv + "/ins.csv", streams.ins);
  writePodCsv(o.to_csv + "/pod.csv", streams.pod);
  writeDetectionsCsv(o.to_csv + "/detections.csv", detections);
  // The KLV's angles mean what they mean under ST 0601's conventions: the
  // configuration to process the CSVs with says so.
  if (!o.inputs.klv.empty()) {
    writeFileAtomically(o.to_csv + "/config.yaml",
                        "# Written by seageo convert --klv: MISB ST 0601's conventions for these CSVs.\n" +
                            configToYaml(config));
  }
  folder.finish({csv_names.begin(), csv_names.end() - (o.inputs.klv.empty() ? 1 : 0)});
}

/// --cot: the flight located and tracked, its events one per line in time order.
int writeCot(const ConvertOptions& o, const Config& config, const RecordedInput& input) {
  reportInputProblems(input.streams, false, "convert");
  if (!config.tracking.enabled) {
    std::cerr << "seageo convert: --cot sends tracks, and tracking.enabled is false\n";
    return kExitUsage;
  }
  std::string lines;
  const auto detections = input.detections();
  const CotReplayCounts counts =
      cotReplay(config, input.streams, *detections, [&lines](double, const std::string& xml) { lines += xml + "\n"; });
  writeFileAtomically(o.cot, lines);
  std::cerr << "convert: " << counts.track_events << " track events, " << counts.platform_events
            << " platform events (" << counts.rate_limited << " track rows within cot.min_interval_s of their last) to "
            << o.cot << "\n";
  return kExitOk;
}

int runConvert(const ConvertOptions& o) {
  if (const std::string usage = o.inputs.usageError(); !usage.empty()) {
    std::cerr << "seageo convert: " << usage << "\n";
    return kExitUsage;
  }
  if (o.to_csv.empty() + o.to_lcm_log.empty() + o.to_bag.empty() + o.cot.empty() != 3) {
    std::cerr << "seageo convert: give exactly one of --to-csv DIR, --to-lcm-log FILE, --to-bag FILE, --cot FILE\n";
    return kExitUsage;
  }
  const auto loaded = loadCommandConfig(o.configs, "convert");
  if (!loaded) return kExitUsage;
  const Config config = o.inputs.klvConfig(*loaded);
  RunPaths paths;
  o.inputs.addTo(paths);
  for (const std::string& c : o.configs) paths.input("--config", c);
  paths.output("--to-lcm-log", o.to_lcm_log).output("--to-bag", o.to_bag).output("--cot", o.cot);
  std::optional<OutputFolder> folder;
  const std::vector<std::string> csv_names{"ins.csv", "pod.csv", "detections.csv", "config.yaml"};
  if (!o.to_csv.empty()) {
    std::vector<std::string> writes(csv_names.begin(), csv_names.end() - (o.inputs.klv.empty() ? 1 : 0));
    folder = openOutputFolder(o.to_csv, csv_names, writes, paths, "convert", "--to-csv");
    if (!folder) return kExitUsage;
  } else if (!pathsAreSafe(paths, "convert")) {
    return kExitUsage;
  }
  try {
    const auto input = o.inputs.open(config);
    if (!o.cot.empty()) return writeCot(o, config, *input);
    const RecordedStreams& streams = input->streams;
    // What cannot be converted is said, never dropped without a word.
    std::uint64_t skipped = reportInputProblems(streams, false, "convert");
    std::uint64_t unreadable = 0;
    const std::vector<Detection> detections = readableDetections(*input, unreadable);
    skipped += unreadable;
    if ((skipped > 0 || streams.damage.any()) && o.on_error == "fail") {
      std::cerr << "seageo convert: " << skipped << " records could not be read"
                << (streams.damage.any() ? ", the input is damaged" : "") << " (--on-error fail)\n";
      return kExitFailure;
    }
    if (folder) {
      writeCsvFolder(o, config, streams, detections, *folder, csv_names);
    } else if (!o.to_lcm_log.empty()) {
      writeLcmLog(o.to_lcm_log, streams.ins, streams.pod, detections);
    } else {
      writeBag(o.to_bag, streams.ins, streams.pod, detections);
    }
    std::cerr << "convert: " << streams.ins.size() << " INS, " << streams.pod.size() << " pod samples, "
              << detections.size() << " detections" << (skipped ? ", " + std::to_string(skipped) + " records not converted" : "")
              << "\n";
  } catch (const std::exception& e) {
    std::cerr << "seageo convert: " << e.what() << "\n";
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace

Runner addConvertCommand(CLI::App& app) {
  auto o = std::make_shared<ConvertOptions>();
  CLI::App* cmd = app.add_subcommand("convert", "Convert recorded INS, pod and detection streams between CSV, LCM log and rosbag");
  addConfigOption(cmd, o->configs);
  o->inputs.addOptions(cmd);
  cmd->add_option("--to-csv", o->to_csv, "Write DIR/ins.csv, DIR/pod.csv, DIR/detections.csv");
  cmd->add_option("--to-lcm-log", o->to_lcm_log, "Write an LCM log (channels INS, POD, DETECTIONS)");
  cmd->add_option("--to-bag", o->to_bag, "Write a rosbag (topics /ins, /pod, /detections)");
  cmd->add_option("--cot", o->cot,
                  "Locate and track the flight; write its Cursor-on-Target events, one per line in time order");
  cmd->add_option("--on-error", o->on_error, "Unreadable records: skip (reported) or fail")->check(CLI::IsMember({"skip", "fail"}));
  return [o] { return runConvert(*o); };
}

}  // namespace sea_target_geolocation::cli
