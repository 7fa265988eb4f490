#include "sea_target_geolocation/app/cot_replay.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "sea_target_geolocation/app/pipeline.h"
#include "sea_target_geolocation/estimation/pose_timeline.h"
#include "sea_target_geolocation/reporting/cot.h"
#include "sea_target_geolocation/reporting/track_log.h"

namespace sea_target_geolocation {

namespace {

/// The platform's events, every min_interval_s over the INS stream's span.
void platformEvents(const Config& config, const RecordedStreams& streams, const Geolocator& locator,
                    std::vector<std::pair<double, std::string>>& events, CotReplayCounts& counts) {
  if (streams.ins.empty()) return;
  const PoseTimeline timeline = PoseTimeline::recorded(config, streams, false);
  const double first = streams.ins.front().stamp, last = streams.ins.back().stamp;
  const double step = config.cot.min_interval_s;
  const double stale_after = 10.0 * step;  // a platform silent for ten of its intervals is stale
  // Between INS samples farther apart than max_gap_s there is no pose: on to a step
  // before the next one comes within reach (stamps in nanoseconds, a GPS week rollover).
  StreamReach<InsSample> ins(streams.ins, config.time_matching.ins_offset_s, config.time_matching.max_gap_s);
  for (double t = first; t <= last; t += step) {
    const double skip = std::floor((ins.from(t) - t) / step) - 1.0;
    if (skip > 0.0) t += skip * step;
    if (const auto view = platformViewAt(locator, timeline, t)) {
      events.emplace_back(t, cotPlatformEvent(*view, config.cot, stale_after));
      ++counts.platform_events;
    }
  }
}

}  // namespace

CotReplayCounts cotReplay(const Config& config, const RecordedStreams& streams, DetectionSource& detections,
                          const std::function<void(double, const std::string&)>& event) {
  CotReplayCounts counts;
  std::vector<std::pair<double, std::string>> events;
  CotRateLimiter limiter(config.cot.min_interval_s);
  TrackLog tracks(config.tracking, nullptr, [&](const TrackLog::Row& row) {
    const TrackState& s = row.state;
    if (!limiter.allow(cotTrackUid(config.cot, s.target_id), s.stamp)) {
      ++counts.rate_limited;
      return;
    }
    events.emplace_back(s.stamp, cotTrackEvent(s, config.cot, config.tracking.delete_after_s, config.sigmas.surface_m));
    ++counts.track_events;
  });
  const Pipeline pipeline(config, Model::Iesi);
  pipeline.run(streams, detections, nullptr, [&](const DetectionOutcome& o) { tracks.add(o); });
  tracks.finish();
  platformEvents(config, streams, pipeline.locator(), events, counts);
  std::stable_sort(events.begin(), events.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [stamp, xml] : events) event(stamp, xml);
  return counts;
}

}  // namespace sea_target_geolocation
