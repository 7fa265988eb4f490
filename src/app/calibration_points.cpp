#include "sea_target_geolocation/app/calibration_points.h"

#include "sea_target_geolocation/estimation/pose_timeline.h"
#include "sea_target_geolocation/app/pipeline.h"
#include "sea_target_geolocation/reporting/track_log.h"

namespace sea_target_geolocation {

std::vector<CalibrationPoint> pointsFromStreams(const Config& config, const RecordedStreams& streams,
                                                const TruthTable& truth, std::size_t& skipped) {
  // The poses of `process`, without the filter: the calibration wants the raw chain.
  const PoseTimeline timeline = PoseTimeline::recorded(config, streams, /*with_filter=*/false);
  std::vector<CalibrationPoint> points;
  skipped = 0;
  for (const auto& record : streams.detections) {
    if (!record.parsed()) {
      ++skipped;
      continue;
    }
    const Detection& d = record.detection;
    const ImagePose pose = timeline.at(d.stamp);
    const auto where = truth.at(d.target_id, d.stamp);
    if (!pose.ok() || !where) {
      ++skipped;
      continue;
    }
    CalibrationPoint p;
    p.id = "t" + std::to_string(d.target_id) + "f" + std::to_string(d.frame);
    p.observation.ins = *pose.platform;
    p.observation.pod = pose.pod;
    p.observation.pixel = d.pixel;
    p.observation.surface_height_m = where->height_m;
    p.truth = *where;
    points.push_back(std::move(p));
  }
  return points;
}

std::vector<Detection> flightDetections(const Config& config, const RecordedStreams& streams, bool by_track,
                                        std::size_t& unparsed) {
  std::vector<Detection> out;
  unparsed = 0;
  std::vector<std::size_t> index_of(streams.detections.size(), 0);  // record → detection
  for (std::size_t i = 0; i < streams.detections.size(); ++i) {
    const DetectionRecord& r = streams.detections[i];
    if (!r.parsed()) {
      ++unparsed;
      continue;
    }
    index_of[i] = out.size();
    out.push_back(r.detection);
  }
  if (!by_track) return out;
  for (Detection& d : out) d.target_id = kNoDetectorId;  // (fed no confirmed track)
  TrackLog tracks(config.tracking, nullptr);
  tracks.setTrackIdSink([&out](std::uint64_t seq, std::optional<std::int64_t> id) {
    if (id) out[seq].target_id = *id;
  });
  Config raw = config;
  raw.filter.enabled = false;  // (as the calibration locates)
  // (one outcome per record, in input order)
  std::size_t record = 0;
  Pipeline(raw, Model::Iesi).run(streams, nullptr, [&](const DetectionOutcome& o) {
    const std::size_t i = record++;
    if (i < index_of.size() && o.record && o.record->parsed()) tracks.add(o, index_of[i]);
  });
  tracks.finish();
  return out;
}

}  // namespace sea_target_geolocation
