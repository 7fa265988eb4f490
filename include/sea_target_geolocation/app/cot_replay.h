/**
 * @file cot_replay.h
 * @brief A recorded flight as the Cursor-on-Target events the live CotSender would have
 * sent (`seageo convert --cot`): every detection located and tracked as `process` does,
 * each confirmed track's rows (tracking.output_interval_s) and the platform with its
 * sensor every cot.min_interval_s of image time, rate limited per uid by the one
 * CotRateLimiter, in time order.
 */
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "sea_target_geolocation/core/config.h"
#include "sea_target_geolocation/core/streams.h"

namespace sea_target_geolocation {

struct CotReplayCounts {
  std::uint64_t track_events = 0, platform_events = 0;
  std::uint64_t rate_limited = 0;  ///< track rows not sent: within min_interval_s of the track's last event
};

/// Calls @p event with each event (stamp, one XML line without its declaration) in time
/// order; the detections come from @p detections (every record read).
CotReplayCounts cotReplay(const Config& config, const RecordedStreams& streams, DetectionSource& detections,
                          const std::function<void(double stamp, const std::string& xml)>& event);

}  // namespace sea_target_geolocation
