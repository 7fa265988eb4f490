#include "sea_target_geolocation/app/flight_coverage.h"

#include <algorithm>

#include "sea_target_geolocation/estimation/pose_timeline.h"

namespace sea_target_geolocation {

void sweepFlightCoverage(const Config& config, const RecordedStreams& streams, const Geolocator& locator,
                         CoverageAccumulator& coverage) {
  if (streams.ins.empty() || streams.pod.empty()) {
    coverage.finish();
    return;
  }
  const PoseTimeline timeline = PoseTimeline::recorded(config, streams, false);
  // On the image clock: each stream's stamps shifted by its offset.
  const double first = std::max(streams.ins.front().stamp + config.time_matching.ins_offset_s,
                                streams.pod.front().stamp + config.time_matching.pod_offset_s);
  const double last = std::min(streams.ins.back().stamp + config.time_matching.ins_offset_s,
                               streams.pod.back().stamp + config.time_matching.pod_offset_s);
  const double step = config.coverage.sample_s;
  for (long k = 0; first + k * step <= last; ++k) {
    const double t = first + k * step;
    const ImagePose pose = timeline.at(t);
    if (!pose.ok()) continue;
    const PoseGeometry geometry = poseGeometry(locator, pose);
    if (!geometry.ok()) continue;
    coverage.add(t, cameraFootprint(locator, geometry), {geometry.lat_deg, geometry.lon_deg, geometry.height_m});
  }
  coverage.finish();
}

}  // namespace sea_target_geolocation
