#include "sea_target_geolocation/app/calibration_points.h"

#include "sea_target_geolocation/estimation/pose_timeline.h"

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

}  // namespace sea_target_geolocation
