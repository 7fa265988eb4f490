#include "inputs.h"

#include "sea_target_geolocation/lcm_log.h"
#include "sea_target_geolocation/ros/bag_io.h"

namespace sea_target_geolocation::cli {

void StreamInputs::addOptions(CLI::App* cmd) {
  cmd->add_option("--ins", ins, "ins.csv: stamp,lat_deg,lon_deg,height_m,heading_deg,pitch_deg,roll_deg");
  cmd->add_option("--pod", pod, "pod.csv: stamp,pan_deg,tilt_deg,focal_mm");
  cmd->add_option("--detections", detections, "detections.csv: stamp,frame,target_id,u_px,v_px");
  cmd->add_option("--lcm-log", lcm_log, "LCM log (channels INS, POD, DETECTIONS) instead of the CSVs");
  cmd->add_option("--bag", bag, "rosbag (topics /ins, /pod, /detections) instead of the CSVs");
}

std::string StreamInputs::usageError() const {
  const bool csv = !ins.empty() || !pod.empty() || !detections.empty();
  const int sources = csv + !lcm_log.empty() + !bag.empty();
  if (sources != 1 || (csv && (ins.empty() || pod.empty() || detections.empty()))) {
    return "give either --ins, --pod and --detections (CSV), or --lcm-log FILE, or --bag FILE";
  }
  return "";
}

RecordedStreams StreamInputs::read(bool with_detections) const {
  if (!lcm_log.empty()) return readLcmLog(lcm_log);
  if (!bag.empty()) return readBag(bag);
  RecordedStreams streams;
  streams.ins = readInsCsv(ins, streams.rejected_ins);
  streams.pod = readPodCsv(pod, streams.rejected_pod);
  if (with_detections) streams.detections = readDetectionsCsv(detections);
  streams.detections_source = detections;
  return streams;
}

std::unique_ptr<DetectionSource> StreamInputs::openDetections(const RecordedStreams& streams) const {
  if (streamsDetections()) return std::make_unique<DetectionCsvReader>(detections);
  return std::make_unique<DetectionList>(streams.detections);
}

std::string StreamInputs::describe() const {
  if (!lcm_log.empty()) return "LCM log `" + lcm_log + "`";
  if (!bag.empty()) return "rosbag `" + bag + "`";
  return "INS `" + ins + "`, pod `" + pod + "`, detections `" + detections + "`";
}

}  // namespace sea_target_geolocation::cli
