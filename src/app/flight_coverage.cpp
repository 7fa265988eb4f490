#include "sea_target_geolocation/app/flight_coverage.h"

#include <algorithm>
#include <cmath>

#include "sea_target_geolocation/estimation/pose_timeline.h"

namespace sea_target_geolocation {

void sweepFlightCoverage(const Config& config, const RecordedStreams& streams, const Geolocator& locator,
                         CoverageAccumulator& coverage) {
  if (streams.ins.empty() || streams.pod.empty()) {
    coverage.finish();
    return;
  }
  const PoseTimeline timeline = PoseTimeline::recorded(config, streams, false);
  // On the image clock (each stream's stamps shifted by its offset), every sample time
  // the timeline might answer — it says which have a pose (extrapolation within
  // max_gap_s at the ends), as it does live.
  const double gap = config.time_matching.max_gap_s;
  const double first = std::min(streams.ins.front().stamp + config.time_matching.ins_offset_s,
                                streams.pod.front().stamp + config.time_matching.pod_offset_s) - gap;
  const double last = std::max(streams.ins.back().stamp + config.time_matching.ins_offset_s,
                               streams.pod.back().stamp + config.time_matching.pod_offset_s) + gap;
  // A pose needs a sample of each stream within max_gap_s: a time without one is skipped
  // to where both come within reach (from a gap before, the timeline decides as before).
  StreamReach<InsSample> ins(streams.ins, config.time_matching.ins_offset_s, gap);
  StreamReach<PodSample> pod(streams.pod, config.time_matching.pod_offset_s, gap);
  for (long k = firstCoverageSample(first, config.coverage); coverageSampleTime(k, config.coverage) <= last; ++k) {
    const double t = coverageSampleTime(k, config.coverage);
    const double reach = std::max(ins.from(t), pod.from(t));
    if (!std::isfinite(reach)) break;
    const long resume = firstCoverageSample(reach - gap, config.coverage);
    if (resume > k + 1) {
      k = resume - 1;
      continue;
    }
    const ImagePose pose = timeline.at(t);
    if (!pose.ok()) continue;
    const PoseGeometry geometry = poseGeometry(locator, pose);
    if (!geometry.ok()) continue;
    coverage.add(t, cameraFootprint(locator, geometry), {geometry.lat_deg, geometry.lon_deg, geometry.height_m});
  }
  coverage.finish();
}

}  // namespace sea_target_geolocation
