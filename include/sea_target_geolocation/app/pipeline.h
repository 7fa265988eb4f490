/**
 * @file pipeline.h
 * @brief The offline pipeline of `seageo process`: every recorded detection through
 * the image-pose rule (PoseTimeline), the locator and the comparison with truth, its
 * outcome handed on in input order (to the results writer, the report, the maps).
 */
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sea_target_geolocation/attitude_filter.h"
#include "sea_target_geolocation/geolocator.h"
#include "sea_target_geolocation/image_times.h"
#include "sea_target_geolocation/pose_timeline.h"
#include "sea_target_geolocation/streams.h"
#include "sea_target_geolocation/time_matching.h"
#include "sea_target_geolocation/truth.h"

namespace sea_target_geolocation {

/// What happened to one detection.
struct DetectionOutcome {
  const DetectionRecord* record = nullptr;
  Geolocation result;
  std::optional<InsPose> platform;       ///< the matched INS pose, when there was one
  std::optional<GeodeticPoint> truth;    ///< the target's truth at the image time
  std::optional<TruthError> error;       ///< when located and truth is known
};

/// Runs every detection through time matching and the locator, in input order, and
/// hands each outcome to @p sink. Every detection produces exactly one outcome.
class Pipeline {
 public:
  Pipeline(const Config& config, Model model);
  struct RunSummary {
    StreamRepairs ins, pod;  ///< what sorting the pose streams repaired
    std::size_t ins_used = 0, pod_used = 0;  ///< samples the matchers hold (after the repairs)
    bool filtered = false;   ///< the line-of-sight filter was applied
    NisStatistics nis;       ///< its consistency
    FilteredAttitudes filter_output;   ///< filtered and raw line of sight at each measurement time
    ImageTimesSummary image_times;     ///< detections whose stamp cannot be an image time
  };
  RunSummary run(const RecordedStreams& streams, const TruthTable* truth,
              const std::function<void(const DetectionOutcome&)>& sink,
              const std::function<void(double)>& progress = nullptr) const;
  /// The same with the detections from @p detections (streamed) instead of
  /// streams.detections; the INS and pod streams still come from @p streams.
  RunSummary run(const RecordedStreams& streams, DetectionSource& detections, const TruthTable* truth,
              const std::function<void(const DetectionOutcome&)>& sink,
              const std::function<void(double)>& progress = nullptr) const;
  const Geolocator& locator() const { return locator_; }
  /// Locates on @p jobs threads (≥ 1; 1 by default): the outcomes, and their order,
  /// are the same as on one.
  Pipeline& jobs(int jobs) {
    jobs_ = std::max(1, jobs);
    return *this;
  }
  /// The surface height at an image's time, where the recording says it (MISB ST 0601
  /// frame-centre elevations, `--klv-surface frame-centre`); none: the surface model.
  /// Called once per image; must be safe to call from several threads.
  Pipeline& surfaceHeights(std::function<std::optional<double>(double stamp)> surface_at) {
    surface_at_ = std::move(surface_at);
    return *this;
  }

 private:
  /// What an image's detections share: its pose, prepared at its first detection.
  struct PoseCache {
    double stamp = NAN;
    ImagePose image;
    PoseGeometry pose;
    std::optional<double> surface_height_m;  ///< from surface_at_
  };
  DetectionOutcome outcomeOf(const DetectionRecord& record, const PoseTimeline& timeline, const TruthTable* truth,
                             PoseCache& cache) const;
  void runInParallel(const PoseTimeline& timeline, DetectionSource& detections, const TruthTable* truth,
                     const std::function<void(const DetectionOutcome&)>& sink,
                     const std::function<void(double)>& progress) const;
  Config config_;
  Model model_;
  Geolocator locator_;
  int jobs_ = 1;
  std::function<std::optional<double>(double)> surface_at_;
};

}  // namespace sea_target_geolocation
