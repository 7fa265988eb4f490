/**
 * @file time_matching.h
 * @brief A stream's value at the image time (docs/cli.md): interpolation between the
 * bracketing samples (positions linearly, pod angles wrap-safe, attitudes by slerp) or
 * the seed's nearest-sample rule, per-stream latency offsets, NO_POSE rather than
 * extrapolation across gaps, and whether the answer is final (a live stream may still
 * bring the samples it depends on).
 */
#pragma once

#include <algorithm>
#include <cmath>
#include <iterator>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "sea_target_geolocation/core/config.h"
#include "sea_target_geolocation/geometry/line_of_sight.h"
#include "sea_target_geolocation/core/pose.h"
#include "sea_target_geolocation/core/streams.h"
#include "sea_target_geolocation/core/validation.h"

namespace sea_target_geolocation {

/// Why a filtered line-of-sight sample cannot be used, or null (see validation.h).
const char* sampleProblem(const LosSample& sample);

/// An orientation at a time: a REP-103 attitude (ENU ← base_link), as the live
/// standard inputs receive an INS's sensor_msgs/Imu, interpolated by slerp.
struct OrientationSample {
  double stamp = 0.0;
  Eigen::Quaterniond enu_from_base_link = Eigen::Quaterniond::Identity();
};
/// Why an orientation cannot be used (not finite, not a unit quaternion), or null.
const char* sampleProblem(const OrientationSample& sample);

/**
 * @brief What the rest of the recording tells about a stream, to decide whether an
 * answer is final. Offline the recording is complete (ended); live it is not until the
 * caller has waited long enough, and the other pose streams' progress is the evidence
 * that a silent stream is in an outage rather than late. Streams are taken to arrive in
 * stamp order and within time_matching.max_gap_s of each other.
 */
struct Horizon {
  bool ended = true;          ///< no more samples will come
  double others = -INFINITY;  ///< newest stamp of the other pose streams (image clock)
};

/// The result of a lookup: a value, or why there is none; and whether later samples
/// could still change it (then ready_at is the stream time they are awaited to).
template <typename T>
struct Matched {
  bool ok = false;
  T value{};
  const char* why = "";
  bool final = true;
  double ready_at = NAN;
};

/**
 * @brief One time-stamped stream on the image clock (t_image = stamp + offset).
 * Built whole (a recording: sorted, stable, on construction) or a sample at a time (a
 * live stream: each inserted in order); either way repeated stamps keep the first,
 * samples that sampleProblem() refuses join the refused ones, and each repair is
 * counted.
 */
template <typename Sample>
class Track {
 public:
  explicit Track(double offset_s = 0.0) : offset_s_(offset_s) {}
  Track(const std::vector<Sample>& samples, double offset_s, const std::vector<RefusedSample>& refused = {});
  /// One more sample (stamp on the stream's clock).
  void add(Sample sample);
  /// One more refused sample (stamp on the stream's clock).
  void refuse(double stamp, const char* why);
  /// Forgets samples and refusals before @p t (image clock).
  void forgetBefore(double t);
  /// The stream's samples end here for @p why (interned text: its clock went back, and
  /// what came after is on another clock): an image after the last sample has no pose,
  /// for that reason.
  void endWith(const char* why) { end_reason_ = why; }

  std::size_t size() const { return samples_.size(); }
  const std::vector<Sample>& samples() const { return samples_; }
  const StreamRepairs& repairs() const { return repairs_; }
  std::size_t refused() const { return refused_total_; }
  double firstStamp() const { return samples_.empty() ? 0.0 : samples_.front().stamp; }
  double lastStamp() const { return samples_.empty() ? 0.0 : samples_.back().stamp; }
  /// The newest stamp (image clock), −∞ when empty.
  double newest() const { return samples_.empty() ? -INFINITY : samples_.back().stamp; }

 protected:
  /// Index i with samples[i].stamp ≤ t < samples[i+1].stamp, clamped to [0, n−2].
  std::size_t bracket(double t) const;
  /// The reason of a refused sample strictly between @p from and @p to (image clock),
  /// or null.
  const char* refusedBetween(double from, double to) const;
  void addRefused(double stamp_on_image_clock, const char* why);
  std::vector<Sample> samples_;
  StreamRepairs repairs_;
  /// Refused samples on the image clock, by stamp; why is "a sample needed at this
  /// time was refused: …" (interned).
  std::vector<RefusedSample> refused_;
  std::size_t refused_total_ = 0;
  double offset_s_ = 0.0;
  const char* end_reason_ = nullptr;
};

/// Interpolation of one sample pair at fraction w ∈ [0, 1] (or slightly outside for
/// extrapolation up to max_gap_s).
InsPose interpolateIns(const InsPose& a, const InsPose& b, double w);
PodAngles interpolatePod(const PodAngles& a, const PodAngles& b, double w);

/// Past either end of a stream (within max_gap_s): extrapolate the end pair (INS,
/// pod) or hold the end value (the filtered line of sight).
enum class EndPolicy { Extrapolate, Hold };

/// What an image after a stream's newest sample gets.
enum class Beyond { Extrapolate, Pending, Refused };

/// Time matcher for one stream kind.
template <typename Sample, typename Value>
class Matcher : public Track<Sample> {
 public:
  Matcher(double offset_s, const TimeMatchingConfig& config, EndPolicy end = EndPolicy::Extrapolate);
  Matcher(const std::vector<Sample>& samples, double offset_s, const TimeMatchingConfig& config,
          const std::vector<RefusedSample>& refused = {}, EndPolicy end = EndPolicy::Extrapolate);
  /**
   * @brief The stream's value at image time @p t. With a complete recording (the
   * default horizon) every answer is final. Otherwise an answer that later samples
   * could change is not final: an image past the newest sample waits for the next one
   * — or, past max_gap_s of evidence that the other streams went on without this one,
   * it is NO_POSE, as an image at the edge of a gap is offline; the same rule applies
   * offline where a stream ends while the others go on.
   */
  Matched<Value> at(double t, const Horizon& horizon = Horizon()) const;

 private:
  Matched<Value> nearest(double t, const Horizon& horizon) const;
  Matched<Value> single(double t, const Horizon& horizon) const;
  /// at() for an image after the newest sample: refused (with @p why), pending, or extrapolated.
  Beyond afterNewest(double t, const Horizon& horizon, const char*& why) const;
  TimeMatchingConfig config_;
  EndPolicy end_;
};

using InsMatcher = Matcher<InsSample, InsPose>;
using PodMatcher = Matcher<PodSample, PodAngles>;
using LosMatcher = Matcher<LosSample, LosAttitude>;
using OrientationMatcher = Matcher<OrientationSample, Eigen::Quaterniond>;

}  // namespace sea_target_geolocation
