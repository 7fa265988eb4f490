#include "inputs.h"

#include <iostream>

#include "sea_target_geolocation/io/klv_streams.h"
#include "sea_target_geolocation/io/lcm_log.h"
#include "sea_target_geolocation/bag/bag_io.h"
#include "sea_target_geolocation/io/stream_csv.h"

namespace sea_target_geolocation::cli {

void StreamInputs::addOptions(CLI::App* cmd) {
  cmd->add_option("--ins", ins, "ins.csv: " + csvColumnsHelp(csv_schema::kIns));
  cmd->add_option("--pod", pod, "pod.csv: " + csvColumnsHelp(csv_schema::kPod));
  cmd->add_option("--detections", detections, "detections.csv: " + csvColumnsHelp(csv_schema::kDetections));
  cmd->add_option("--lcm-log", lcm_log, "LCM log instead of the CSVs (our types found on any channel)");
  cmd->add_option("--bag", bag, "rosbag instead of the CSVs (our message types found on any topic)");
  cmd->add_option("--klv", klv,
                  "MISB ST 0601 KLV (raw, or MPEG-TS) for the INS and pod, with --detections on its time stamps");
  cmd->add_flag("--klv-range", klv_range,
               "--klv: the slant range (tag 21) is the pod's laser rangefinder's: it ranges the detections within "
               "1 mrad of the image centre");
  cmd->add_option("--ins-topic", topics.ins, "--bag: topic of the InsSolution messages (default: found by type)");
  cmd->add_option("--pod-topic", topics.pod, "--bag: topic of the PodState messages (default: found by type)");
  cmd->add_option("--detections-topic", topics.detections,
                  "--bag: topic of the DetectionArray messages (default: found by type)");
  cmd->add_option("--ins-channel", channels.ins, "--lcm-log: channel of ins_t (default: found by type)");
  cmd->add_option("--pod-channel", channels.pod, "--lcm-log: channel of pod_t (default: found by type)");
  cmd->add_option("--detections-channel", channels.detections,
                  "--lcm-log: channel of detections_t (default: found by type)");
}

std::string StreamInputs::usageError() const {
  if (klv_range && klv.empty()) return "--klv-range goes with --klv";
  if (!klv.empty()) {
    if (detections.empty() || !ins.empty() || !pod.empty() || !lcm_log.empty() || !bag.empty()) {
      return "--klv FILE takes the pose from the KLV: give it with --detections only";
    }
    return "";
  }
  const bool csv = !ins.empty() || !pod.empty() || !detections.empty();
  const int sources = csv + !lcm_log.empty() + !bag.empty();
  if (sources != 1 || (csv && (ins.empty() || pod.empty() || detections.empty()))) {
    return "give either --ins, --pod and --detections (CSV), or --lcm-log FILE, or --bag FILE, or --klv FILE "
           "with --detections";
  }
  const bool some_topic = !topics.ins.empty() || !topics.pod.empty() || !topics.detections.empty();
  const bool some_channel = !channels.ins.empty() || !channels.pod.empty() || !channels.detections.empty();
  if (some_topic && bag.empty()) return "--ins-topic, --pod-topic and --detections-topic go with --bag";
  if (some_channel && lcm_log.empty()) return "--ins-channel, --pod-channel and --detections-channel go with --lcm-log";
  return "";
}

std::unique_ptr<RecordedInput> StreamInputs::open() const {
  if (!klv.empty()) throw std::runtime_error("--klv is read by process, convert and locate only");
  if (!lcm_log.empty()) return openLcmLog(lcm_log, channels);
  if (!bag.empty()) return inputInMemory(readBag(bag, topics));
  return openCsvInput(ins, pod, detections);
}

std::unique_ptr<RecordedInput> StreamInputs::open(const Config& config) const {
  if (!klv.empty()) return openKlvInput(klv, detections, config, klv_range);
  return open();
}

Config StreamInputs::klvConfig(Config config) const {
  if (!klv.empty()) applyKlvConventions(config);
  return config;
}

void StreamInputs::addTo(RunPaths& paths) const {
  paths.input("--ins", ins).input("--pod", pod).input("--detections", detections);
  paths.input("--lcm-log", lcm_log).input("--bag", bag).input("--klv", klv);
}

std::string StreamInputs::describe() const {
  if (!klv.empty()) {
    return "MISB ST 0601 KLV `" + klv + "` (installation identity, pan = sensor relative azimuth cw, tilt = "
           "relative elevation, roll = relative roll cw), detections `" + detections + "`";
  }
  if (!lcm_log.empty()) return "LCM log `" + lcm_log + "`";
  if (!bag.empty()) return "rosbag `" + bag + "`";
  return "INS `" + ins + "`, pod `" + pod + "`, detections `" + detections + "`";
}

std::uint64_t reportInputProblems(const RecordedStreams& streams, bool quiet, const char* command) {
  const std::uint64_t refused = streams.rejected_ins.count + streams.rejected_pod.count;
  if (quiet) return refused;
  if (!streams.selection.empty()) std::cerr << command << ": " << streams.selection << "\n";
  for (const auto& note : streams.damage.notes) std::cerr << note << "\n";
  for (const auto& note : streams.notes) std::cerr << note << "\n";
  for (const auto& [name, clock] : {std::pair{"INS", &streams.ins_clock}, std::pair{"pod", &streams.pod_clock}}) {
    if (const auto& jump = clock->jump()) {
      std::cerr << jump->where << ": the " << name << " clock went back " << jump->back_s
                << " s: no later " << name << " sample is used\n";
    }
  }
  for (const auto* rejected : {&streams.rejected_ins, &streams.rejected_pod}) {
    for (const auto& r : rejected->examples) std::cerr << r.where << ": " << r.why << " (sample refused)\n";
    if (rejected->count > rejected->examples.size()) {
      std::cerr << "... " << rejected->count - rejected->examples.size() << " more "
                << (rejected == &streams.rejected_ins ? "INS" : "pod") << " samples refused (see the report)\n";
    }
  }
  return refused;
}

}  // namespace sea_target_geolocation::cli
