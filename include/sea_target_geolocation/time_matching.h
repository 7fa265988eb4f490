/**
 * @file time_matching.h
 * @brief INS and pod samples at the image time (SPEC §3.4): interpolation between
 * the bracketing samples (positions linearly, pod angles wrap-safe, INS attitude by
 * slerp) or the seed's nearest-sample rule, per-stream latency offsets, and NO_POSE
 * rather than extrapolation across gaps.
 */
#pragma once

#include <algorithm>
#include <cmath>
#include <deque>
#include <string>
#include <vector>

#include "sea_target_geolocation/config.h"
#include "sea_target_geolocation/geolocator.h"

namespace sea_target_geolocation {

struct InsSample {
  double stamp = 0.0;  ///< seconds, on the stream's own clock
  InsPose pose;
};

struct PodSample {
  double stamp = 0.0;
  PodAngles pod;
};

/// Why a sample cannot be used (static text), or null: a stamp that is not a number,
/// or a pose or pod state outside the ranges locate() accepts. The one rule that every
/// reader, the live side and the matchers apply.
const char* sampleProblem(const InsSample& sample);
const char* sampleProblem(const PodSample& sample);

/**
 * @brief A sample that was refused (a value out of range, a field that did not parse)
 * at a time that could still be read. No interpolation may use it or reach across it:
 * an image whose bracket would need it has no pose, with this reason.
 */
struct RefusedSample {
  double stamp = 0.0;    ///< on the stream's own clock
  const char* why = "";  ///< static or interned text (internText)
};

/// What sorting a stream found and did, for the report.
struct StreamRepairs {
  std::size_t out_of_order = 0;  ///< samples whose stamp was below the previous one
  std::size_t duplicates = 0;    ///< samples dropped because their stamp repeated
  std::size_t invalid = 0;       ///< samples refused by sampleProblem() here (readers refuse them first)
};

/// The result of a lookup: a value, or why there is none.
template <typename T>
struct Matched {
  bool ok = false;
  T value{};
  const char* why = "";
};

/**
 * @brief One time-stamped stream. Samples are sorted by stamp on construction
 * (stable), exact duplicates of a stamp keep the first, samples that sampleProblem()
 * refuses join @p refused; each repair is counted. Stamps are shifted by @p offset_s
 * onto the image clock (t_image = stamp + offset).
 */
template <typename Sample>
class Track {
 public:
  Track(const std::vector<Sample>& samples, double offset_s, const std::vector<RefusedSample>& refused = {});
  std::size_t size() const { return samples_.size(); }
  const std::vector<Sample>& samples() const { return samples_; }
  const StreamRepairs& repairs() const { return repairs_; }
  double firstStamp() const { return samples_.empty() ? 0.0 : samples_.front().stamp; }
  double lastStamp() const { return samples_.empty() ? 0.0 : samples_.back().stamp; }

 protected:
  /// Index i with samples[i].stamp ≤ t < samples[i+1].stamp, clamped to [0, n−2].
  std::size_t bracket(double t) const;
  /// The reason of a refused sample strictly between @p from and @p to (image clock),
  /// or null.
  const char* refusedBetween(double from, double to) const;
  std::vector<Sample> samples_;
  StreamRepairs repairs_;
  /// Refused samples on the image clock, by stamp; why is "a sample needed here was
  /// refused: …" (interned).
  std::vector<RefusedSample> refused_;
};

/// Interpolation of one sample pair at fraction w ∈ [0, 1] (or slightly outside for
/// extrapolation up to max_gap_s).
InsPose interpolateIns(const InsPose& a, const InsPose& b, double w);
PodAngles interpolatePod(const PodAngles& a, const PodAngles& b, double w);

/// Time matcher for one stream kind.
template <typename Sample, typename Value>
class Matcher : public Track<Sample> {
 public:
  Matcher(const std::vector<Sample>& samples, double offset_s, const TimeMatchingConfig& config,
          const std::vector<RefusedSample>& refused = {});
  /// The stream's value at image time @p t.
  Matched<Value> at(double t) const;

 private:
  TimeMatchingConfig config_;
};

using InsMatcher = Matcher<InsSample, InsPose>;
using PodMatcher = Matcher<PodSample, PodAngles>;

/**
 * @brief The recent samples of a live stream, kept in stamp order, for the same
 * matchers as the offline pipeline: a matcher built on window() around an image time
 * gives exactly what it gives on the whole recorded stream, as long as the window
 * holds the bracketing samples.
 */
template <typename Sample>
class SampleHistory {
 public:
  /// Keeps samples up to @p keep_s older than the newest.
  explicit SampleHistory(double keep_s = 10.0) : keep_s_(keep_s) {}

  /// Adds a sample (late ones are inserted in order) and forgets the old ones.
  void add(const Sample& s) {
    if (samples_.empty() || s.stamp >= samples_.back().stamp) {
      samples_.push_back(s);
    } else {
      auto at = std::upper_bound(samples_.begin(), samples_.end(), s.stamp,
                                 [](double t, const Sample& x) { return t < x.stamp; });
      samples_.insert(at, s);
    }
    while (!samples_.empty() && samples_.front().stamp < samples_.back().stamp - keep_s_) samples_.pop_front();
  }
  bool empty() const { return samples_.empty(); }
  std::size_t size() const { return samples_.size(); }
  double newest() const { return samples_.empty() ? -INFINITY : samples_.back().stamp; }
  void clear() { samples_.clear(); }

  /// The samples with stamps in [t − span, t + span].
  std::vector<Sample> window(double t, double span) const {
    auto first = std::lower_bound(samples_.begin(), samples_.end(), t - span,
                                  [](const Sample& x, double v) { return x.stamp < v; });
    auto last = std::upper_bound(first, samples_.end(), t + span,
                                 [](double v, const Sample& x) { return v < x.stamp; });
    return std::vector<Sample>(first, last);
  }

 private:
  double keep_s_;
  std::deque<Sample> samples_;
};

}  // namespace sea_target_geolocation
