/**
 * @file time_matching.h
 * @brief INS and pod samples at the image time (SPEC §3.4): interpolation between
 * the bracketing samples (positions linearly, pod angles wrap-safe, INS attitude by
 * slerp) or the seed's nearest-sample rule, per-stream latency offsets, and NO_POSE
 * rather than extrapolation across gaps.
 */
#pragma once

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

/// What sorting a stream found and did, for the report.
struct StreamRepairs {
  std::size_t out_of_order = 0;  ///< samples whose stamp was below the previous one
  std::size_t duplicates = 0;    ///< samples dropped because their stamp repeated
  std::size_t invalid = 0;       ///< samples dropped because a field was not finite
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
 * (stable), exact duplicates of a stamp keep the first, non-finite samples are
 * dropped; each repair is counted. Stamps are shifted by @p offset_s onto the image
 * clock (t_image = stamp + offset).
 */
template <typename Sample>
class Track {
 public:
  Track(std::vector<Sample> samples, double offset_s);
  std::size_t size() const { return samples_.size(); }
  const std::vector<Sample>& samples() const { return samples_; }
  const StreamRepairs& repairs() const { return repairs_; }
  double firstStamp() const { return samples_.empty() ? 0.0 : samples_.front().stamp; }
  double lastStamp() const { return samples_.empty() ? 0.0 : samples_.back().stamp; }

 protected:
  /// Index i with samples[i].stamp ≤ t < samples[i+1].stamp, clamped to [0, n−2].
  std::size_t bracket(double t) const;
  std::vector<Sample> samples_;
  StreamRepairs repairs_;
};

/// Interpolation of one sample pair at fraction w ∈ [0, 1] (or slightly outside for
/// extrapolation up to max_gap_s).
InsPose interpolateIns(const InsPose& a, const InsPose& b, double w);
PodAngles interpolatePod(const PodAngles& a, const PodAngles& b, double w);

/// Time matcher for one stream kind.
template <typename Sample, typename Value>
class Matcher : public Track<Sample> {
 public:
  Matcher(std::vector<Sample> samples, double offset_s, const TimeMatchingConfig& config);
  /// The stream's value at image time @p t.
  Matched<Value> at(double t) const;

 private:
  TimeMatchingConfig config_;
};

using InsMatcher = Matcher<InsSample, InsPose>;
using PodMatcher = Matcher<PodSample, PodAngles>;

}  // namespace sea_target_geolocation
