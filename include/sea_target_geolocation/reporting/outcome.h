/**
 * @file outcome.h
 * @brief What the pipeline hands to the writers of a run: one outcome per detection,
 * in input order, and what the run did besides (repairs, the filter, image times).
 */
#pragma once

#include <cstddef>
#include <optional>

#include "sea_target_geolocation/core/streams.h"
#include "sea_target_geolocation/estimation/attitude_filter.h"
#include "sea_target_geolocation/estimation/image_times.h"
#include "sea_target_geolocation/geometry/geolocator.h"
#include "sea_target_geolocation/io/truth.h"

namespace sea_target_geolocation {

/// What happened to one detection.
struct DetectionOutcome {
  const DetectionRecord* record = nullptr;
  Geolocation result;
  std::optional<InsPose> platform;       ///< the matched INS pose, when there was one
  std::optional<GeodeticPoint> truth;    ///< the target's truth at the image time
  std::optional<TruthError> error;       ///< when located and truth is known
  std::optional<std::int64_t> object;    ///< with truth: the truth target it is (nothing: clutter)
};

/// What a run of the pipeline did besides its outcomes.
struct RunSummary {
  StreamRepairs ins, pod;  ///< what sorting the pose streams repaired
  std::size_t ins_used = 0, pod_used = 0;  ///< samples the matchers hold (after the repairs)
  bool filtered = false;   ///< the line-of-sight filter was applied
  NisStatistics nis;       ///< its consistency
  FilteredAttitudes filter_output;   ///< filtered and raw line of sight at each measurement time
  ImageTimesSummary image_times;     ///< detections whose stamp cannot be an image time
};

}  // namespace sea_target_geolocation
