/**
 * @file pose_timeline.h
 * @brief The one rule for an image's pose, offline and live: the INS, pod and
 * filtered line-of-sight histories, and for an image time the platform pose, the pod
 * state, the camera attitude source, or NO_POSE with its reason — and whether that
 * answer is final or waits for later samples.
 *
 * `seageo process` fills it with a whole recording (every answer final); the live
 * Geolocator and AttitudeFilter feed it message by message and ask again until the
 * answer is final (or they have waited long enough, when the recording is taken to have
 * ended). The same samples give the same answer either way; the line-of-sight filter's
 * measurement loop (each pod sample with the INS at its time) runs here for both.
 */
#pragma once

#include <algorithm>
#include <functional>
#include <limits>
#include <optional>
#include <vector>

#include "sea_target_geolocation/estimation/attitude_filter.h"
#include "sea_target_geolocation/core/config.h"
#include "sea_target_geolocation/geometry/geolocator.h"
#include "sea_target_geolocation/geometry/line_of_sight.h"
#include "sea_target_geolocation/estimation/time_matching.h"

namespace sea_target_geolocation {

struct RecordedStreams;

/// What the timeline answers for one image time.
struct ImagePose {
  Status status = Status::NoPose;  ///< Ok or NoPose
  const char* why = "";            ///< NO_POSE reason (static or interned text)
  std::optional<InsPose> platform; ///< the INS at the image time, whenever it matched
  PodAngles pod;
  /// The camera attitude from the filter (the line of sight), when there is one;
  /// otherwise the attitude is that the INS, installation and gimbal compose (docs/frames.md)
  /// — live, TF's, which is the same chain.
  std::optional<LosAttitude> line_of_sight;
  bool final = true;               ///< false: later samples may change it
  double ready_at = NAN;           ///< when not final: the stream time awaited
  bool ok() const { return status == Status::Ok; }
};

/// The geometry of an image from its pose (NO_POSE carried through as a status).
PoseGeometry poseGeometry(const Geolocator& locator, const ImagePose& pose);

class PoseTimeline {
 public:
  /// Where the filtered line of sight comes from: none, the filter here (fed by the
  /// pod and INS samples), or received (the live Geolocator gets the AttitudeFilter's).
  enum class LineOfSight { None, Filter, Received };

  /// Called with each filtered sample: its stamp, the measured and filtered attitudes.
  using FilteredCallback = std::function<void(double, const LosAttitude&, const LosAttitude&)>;

  PoseTimeline(const Config& config, LineOfSight line_of_sight);
  /// A whole recording, complete: the streams as read (refused samples included), the
  /// filter run over it when config.filter.enabled and @p with_filter.
  static PoseTimeline recorded(const Config& config, const RecordedStreams& streams, bool with_filter = true,
                               const FilteredCallback& on_filtered = nullptr);

  /// Live: one more sample (stamps on the stream's own clock; each validated here).
  void addIns(const InsSample& sample);
  void addPod(const PodSample& sample);
  /// A filtered line of sight (stamp on the image clock), with LineOfSight::Received.
  void addLineOfSight(const LosSample& sample);
  /// The filter's measurement loop: each pod sample not yet fed, in stamp order, once
  /// the INS at its time is final (those stamped up to @p assume_ended_until are fed
  /// with what there is). Called by the add functions.
  void runFilter(double assume_ended_until = -INFINITY);
  FilteredCallback on_filtered;
  /// Forgets what is older than @p t (image clock): a live history stays bounded.
  void forgetBefore(double t);
  /// Live history kept behind the newest INS or pod sample: far more than an image
  /// or a pod sample waits (wait_s) or a detector lags behind the streams.
  static constexpr double kLiveHistory_s = 30.0;
  /// forgetBefore(newest sample − kLiveHistory_s), once there is a sample.
  void forgetOld();
  /// No more samples will come: every answer is final.
  void finish() { ended_ = true; }

  /// The pose at image time @p t; with @p assume_ended, as if no more samples came
  /// (a live image that has waited long enough).
  ImagePose at(double t, bool assume_ended = false) const;

  bool filtered() const { return line_of_sight_ != LineOfSight::None; }
  const InsMatcher& ins() const { return ins_; }
  const PodMatcher& pod() const { return pod_; }
  const LosMatcher& lineOfSight() const { return los_; }
  const AttitudeFilter& filter() const { return filter_; }
  /// Pod samples that arrived after the filter had passed their time (live only).
  std::size_t lateForTheFilter() const { return late_for_filter_; }

 private:
  Config config_;
  LineOfSight line_of_sight_;
  InsMatcher ins_;
  PodMatcher pod_;
  LosMatcher los_;
  AttitudeFilter filter_;
  double last_filtered_ = -INFINITY;
  std::size_t late_for_filter_ = 0;
  bool ended_ = false;
};

/**
 * @brief A time-ordered stream's reach, walked forward: no pose is matched at a time
 * without one of its samples within max_gap_s (time_matching.h), so a sweep over a
 * recording can step past the times between samples farther apart than that — years,
 * when one stream is on a wrong clock — without asking the timeline about each.
 */
template <typename Sample>
class StreamReach {
 public:
  /// @p samples sorted by stamp, on the image clock after adding @p offset_s.
  StreamReach(const std::vector<Sample>& samples, double offset_s, double max_gap_s)
      : samples_(samples), offset_(offset_s), gap_(max_gap_s) {}
  /// The earliest time at or after @p t within max_gap_s of a sample (t itself when it
  /// is), or +infinity past the last. Calls come with @p t not decreasing.
  double from(double t) {
    while (next_ < samples_.size() && samples_[next_].stamp + offset_ < t - gap_) ++next_;
    if (next_ == samples_.size()) return std::numeric_limits<double>::infinity();
    return std::max(t, samples_[next_].stamp + offset_ - gap_);
  }

 private:
  const std::vector<Sample>& samples_;
  double offset_, gap_;
  std::size_t next_ = 0;  ///< the first sample not more than max_gap_s before the last t
};

}  // namespace sea_target_geolocation
