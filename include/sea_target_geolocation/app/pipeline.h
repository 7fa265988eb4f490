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

#include "sea_target_geolocation/estimation/attitude_filter.h"
#include "sea_target_geolocation/geometry/geolocator.h"
#include "sea_target_geolocation/estimation/image_times.h"
#include "sea_target_geolocation/estimation/pose_timeline.h"
#include "sea_target_geolocation/core/streams.h"
#include "sea_target_geolocation/estimation/time_matching.h"
#include "sea_target_geolocation/io/truth.h"
#include "sea_target_geolocation/reporting/outcome.h"

namespace sea_target_geolocation {

/// Runs every detection through time matching and the locator, in input order, and
/// hands each outcome to @p sink. Every detection produces exactly one outcome.
class Pipeline {
 public:
  Pipeline(const Config& config, Model model);
  using RunSummary = sea_target_geolocation::RunSummary;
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
