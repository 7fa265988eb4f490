#include "sea_target_geolocation/estimation/time_matching.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

#include "sea_target_geolocation/core/memory.h"
#include "sea_target_geolocation/core/text.h"
#include "sea_target_geolocation/core/timeline.h"
#include "sea_target_geolocation/core/validation.h"

namespace sea_target_geolocation {

namespace {

const InsPose& valueOf(const InsSample& s) { return s.pose; }
const PodAngles& valueOf(const PodSample& s) { return s.pod; }
const LosAttitude& valueOf(const LosSample& s) { return s.attitude; }
const Eigen::Quaterniond& valueOf(const OrientationSample& s) { return s.enu_from_base_link; }
InsPose interpolate(const InsPose& a, const InsPose& b, double w) { return interpolateIns(a, b, w); }
PodAngles interpolate(const PodAngles& a, const PodAngles& b, double w) { return interpolatePod(a, b, w); }
LosAttitude interpolate(const LosAttitude& a, const LosAttitude& b, double w) { return interpolateLos(a, b, w); }
Eigen::Quaterniond interpolate(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b, double w) {
  return a.slerp(w, b);
}

/// a + w·(b − a) along the shorter way round, in degrees.
double lerpAngle(double a, double b, double w) { return a + w * wrapDeg180(b - a); }

}  // namespace



const char* sampleProblem(const LosSample& s) {
  const LosAttitude& a = s.attitude;
  if (!std::isfinite(s.stamp)) return "line-of-sight stamp not a number";
  if (!std::isfinite(a.heading_deg) || !std::isfinite(a.pitch_deg) || !std::isfinite(a.roll_deg)) {
    return "line-of-sight attitude not a number";
  }
  return nullptr;
}

const char* sampleProblem(const OrientationSample& s) {
  if (!std::isfinite(s.stamp)) return "orientation stamp not a number";
  const double norm = s.enu_from_base_link.norm();
  if (!std::isfinite(norm) || std::abs(norm - 1.0) > 1e-3) return "orientation not a unit quaternion";
  return nullptr;
}

InsPose interpolateIns(const InsPose& a, const InsPose& b, double w) {
  InsPose out;
  out.lat_deg = a.lat_deg + w * (b.lat_deg - a.lat_deg);
  out.lon_deg = wrapDeg180(lerpAngle(a.lon_deg, b.lon_deg, w));
  out.height_m = a.height_m + w * (b.height_m - a.height_m);
  // Attitude by slerp: interpolating the three Euler angles separately is wrong when
  // the platform is rolled and pitched at once, and breaks near north.
  const Eigen::Quaterniond qa(
      rotationFromHeadingPitchRoll(deg2rad(a.heading_deg), deg2rad(a.pitch_deg), deg2rad(a.roll_deg)));
  const Eigen::Quaterniond qb(
      rotationFromHeadingPitchRoll(deg2rad(b.heading_deg), deg2rad(b.pitch_deg), deg2rad(b.roll_deg)));
  const auto hpr = headingPitchRollFromRotation(qa.slerp(w, qb).toRotationMatrix());
  out.heading_deg = rad2deg(hpr.heading_rad);
  out.pitch_deg = rad2deg(hpr.pitch_rad);
  out.roll_deg = rad2deg(hpr.roll_rad);
  return out;
}

PodAngles interpolatePod(const PodAngles& a, const PodAngles& b, double w) {
  PodAngles out;
  // Pan wrap-safe; the result stays near the first sample's branch so a pod that
  // reports pan in [0, 360) keeps doing so.
  out.pan_deg = lerpAngle(a.pan_deg, b.pan_deg, w);
  if (out.pan_deg > 360.0) out.pan_deg -= 360.0;
  if (out.pan_deg < -360.0) out.pan_deg += 360.0;
  out.tilt_deg = a.tilt_deg + w * (b.tilt_deg - a.tilt_deg);
  out.focal_mm = a.focal_mm + w * (b.focal_mm - a.focal_mm);
  out.roll_deg = wrapDeg180(lerpAngle(a.roll_deg, b.roll_deg, w));
  return out;
}

// --- Track ----------------------------------------------------------------------------

template <typename Sample>
Track<Sample>::Track(const std::vector<Sample>& samples, double offset_s, const std::vector<RefusedSample>& refused)
    : offset_s_(offset_s) {
  reserveLarge(samples_, samples.size());
  for (const RefusedSample& r : refused) refuse(r.stamp, r.why);
  double previous = -INFINITY;
  for (Sample s : samples) {
    if (const char* problem = sampleProblem(s)) {
      ++repairs_.invalid;
      refuse(s.stamp, problem);
      continue;
    }
    if (s.stamp < previous) ++repairs_.out_of_order;
    previous = s.stamp;
    s.stamp += offset_s;
    samples_.push_back(s);
  }
  if (repairs_.out_of_order > 0) {  // (stable_sort takes a buffer as big as the stream)
    std::stable_sort(samples_.begin(), samples_.end(),
                     [](const Sample& a, const Sample& b) { return a.stamp < b.stamp; });
  }
  const auto end = std::unique(samples_.begin(), samples_.end(),
                               [](const Sample& a, const Sample& b) { return a.stamp == b.stamp; });
  repairs_.duplicates = static_cast<std::size_t>(samples_.end() - end);
  samples_.erase(end, samples_.end());
}

template <typename Sample>
void Track<Sample>::add(Sample s) {
  if (const char* problem = sampleProblem(s)) {
    ++repairs_.invalid;
    refuse(s.stamp, problem);
    return;
  }
  s.stamp += offset_s_;
  if (samples_.empty() || s.stamp > samples_.back().stamp) {
    samples_.push_back(s);
    return;
  }
  // Late: in stamp order, as sorting the recording would have put it; a repeated stamp
  // keeps the first.
  const auto at = samples_.begin() + static_cast<std::ptrdiff_t>(timeline::firstAfter(samples_, s.stamp));
  if (at != samples_.begin() && (at - 1)->stamp == s.stamp) {
    ++repairs_.duplicates;
    return;
  }
  ++repairs_.out_of_order;
  samples_.insert(at, s);
}

template <typename Sample>
void Track<Sample>::refuse(double stamp, const char* why) {
  ++refused_total_;
  if (std::isfinite(stamp)) addRefused(stamp + offset_s_, why);  // a sample without a time closes no bracket
}

template <typename Sample>
void Track<Sample>::addRefused(double stamp, const char* why) {
  // Each refusal reason once as the NO_POSE reason of the images that would need it.
  static thread_local std::string message;
  message = "a sample needed at this time was refused: ";
  message += why;
  const RefusedSample r{stamp, internText(message)};
  refused_.insert(refused_.begin() + static_cast<std::ptrdiff_t>(timeline::firstAfter(refused_, stamp)), r);
}

template <typename Sample>
void Track<Sample>::forgetBefore(double t) {
  samples_.erase(samples_.begin(), samples_.begin() + static_cast<std::ptrdiff_t>(timeline::firstAtOrAfter(samples_, t)));
  refused_.erase(refused_.begin(), refused_.begin() + static_cast<std::ptrdiff_t>(timeline::firstAtOrAfter(refused_, t)));
}

template <typename Sample>
std::size_t Track<Sample>::bracket(double t) const {
  return timeline::pairAround(samples_, t);
}

template <typename Sample>
const char* Track<Sample>::refusedBetween(double from, double to) const {
  const std::size_t first = timeline::firstAfter(refused_, from);
  return first < refused_.size() && refused_[first].stamp < to ? refused_[first].why : nullptr;
}

// --- Matcher --------------------------------------------------------------------------

template <typename Sample, typename Value>
Matcher<Sample, Value>::Matcher(double offset_s, const TimeMatchingConfig& config, EndPolicy end)
    : Track<Sample>(offset_s), config_(config), end_(end) {}

template <typename Sample, typename Value>
Matcher<Sample, Value>::Matcher(const std::vector<Sample>& samples, double offset_s, const TimeMatchingConfig& config,
                                const std::vector<RefusedSample>& refused, EndPolicy end)
    : Track<Sample>(samples, offset_s, refused), config_(config), end_(end) {}

namespace {

/// An answer that later samples may still change.
template <typename Value>
Matched<Value> pending(Matched<Value> out, double ready_at) {
  out.final = false;
  out.ready_at = ready_at;
  return out;
}

}  // namespace

template <typename Sample, typename Value>
Matched<Value> Matcher<Sample, Value>::nearest(double t, const Horizon& h) const {
  // The seed's rule: the closest sample, if within the window (half the image period
  // by default, 17 ms at 30 Hz). Final once no later sample can be closer: the stream
  // reached t + distance, or the others went on past it (by max_gap_s more).
  Matched<Value> out;
  const auto& s = this->samples_;
  const Sample* near = &s[0];
  if (s.size() > 1) {
    const std::size_t i = this->bracket(t);
    near = (std::abs(t - s[i].stamp) <= std::abs(s[i + 1].stamp - t)) ? &s[i] : &s[i + 1];
  }
  const double d = std::min(std::abs(t - near->stamp), config_.nearest_window_s);
  const bool complete = h.ended || this->newest() >= t + d || h.others > t + d + config_.max_gap_s;
  if (std::abs(t - near->stamp) > config_.nearest_window_s) {
    out.why = s.size() == 1 ? "stream has a single sample, not at this time" : "no sample within the nearest-match window";
    return complete ? out : pending(out, t + d);
  }
  if (!complete) return pending(out, t + d);
  // A refused sample nearer than the sample used would have been the one used.
  if (!this->refused_.empty()) {
    const double dn = std::abs(t - near->stamp);
    if (const char* refused = this->refusedBetween(t - dn - 1e-12, t + dn)) {
      out.why = refused;
      return out;
    }
  }
  out.ok = true;
  out.value = valueOf(*near);
  return out;
}

namespace {
/// The reason of an image inside a stream's outage: a gap longer than max_gap_s, or no
/// sample within max_gap_s after the image while the other streams went on.
constexpr const char* kGapReason = "gap in the stream longer than max_gap_s";
}  // namespace

template <typename Sample, typename Value>
Matched<Value> Matcher<Sample, Value>::at(double t, const Horizon& h) const {
  Matched<Value> out;
  const auto& s = this->samples_;
  const double gap = config_.max_gap_s;
  if (!std::isfinite(t)) {
    out.why = "image stamp is not a number";
    return out;
  }
  if (s.empty()) {
    out.why = "stream has no samples";
    return h.ended ? out : pending(out, t);
  }
  if (config_.mode == MatchMode::Nearest) return nearest(t, h);
  if (s.size() == 1) return single(t, h);
  const std::size_t i = this->bracket(t);
  const Sample& a = s[i];
  const Sample& b = s[i + 1];
  if (t < a.stamp - gap) {
    out.why = "image before the stream starts (beyond max_gap_s)";
    return out;
  }
  if (t > b.stamp) {
    const char* why = nullptr;
    switch (afterNewest(t, h, why)) {
      case Beyond::Pending: return pending(out, t + 2.0 * gap);
      case Beyond::Refused: out.why = why; return out;
      case Beyond::Extrapolate: break;
    }
  }
  if (t >= a.stamp && t <= b.stamp && b.stamp - a.stamp > gap) {
    out.why = kGapReason;
    return out;
  }
  if (!this->refused_.empty()) {
    // The bracket in the stream as recorded, refused samples included, must hold only
    // valid ones; beyond an end it is the end pair, so any refused sample past it counts.
    const double from = t < a.stamp ? -INFINITY : a.stamp;
    const double to = t > b.stamp ? INFINITY : b.stamp;
    if (const char* refused = this->refusedBetween(from, to)) {
      out.why = refused;
      return out;
    }
  }
  out.ok = true;
  if (end_ == EndPolicy::Hold && t < a.stamp) {
    out.value = valueOf(a);
  } else if (end_ == EndPolicy::Hold && t >= s.back().stamp) {
    out.value = valueOf(s.back());
  } else {
    out.value = interpolate(valueOf(a), valueOf(b), (t - a.stamp) / (b.stamp - a.stamp));
  }
  return out;
}

template <typename Sample, typename Value>
Beyond Matcher<Sample, Value>::afterNewest(double t, const Horizon& h, const char*& why) const {
  const double gap = config_.max_gap_s;
  if (this->end_reason_) {
    why = this->end_reason_;
    return Beyond::Refused;
  }
  // Past the newest sample: the stream may go on (live: its next samples may still be on
  // their way, even ones before t), or it ended here. If the other streams went on past
  // t + max_gap_s (+ max_gap_s for their arrival) without it, this is an outage, not the
  // end of the recording: no pose, offline and live alike. An outage is named as the gap
  // it is, whether or not the stream comes back: live cannot know that yet, and offline
  // and live give every image the same reason.
  const bool outage = h.others > t + 2.0 * gap;
  if (!outage && !h.ended) return Beyond::Pending;
  if (outage) {
    why = kGapReason;
    return Beyond::Refused;
  }
  if (t > this->samples_.back().stamp + gap) {
    why = "image after the stream ends (beyond max_gap_s)";
    return Beyond::Refused;
  }
  return Beyond::Extrapolate;  // within max_gap_s of the end of a recording
}

template <typename Sample, typename Value>
Matched<Value> Matcher<Sample, Value>::single(double t, const Horizon& h) const {
  Matched<Value> out;
  const Sample& only = this->samples_.front();
  if (end_ == EndPolicy::Hold) {  // the value holds max_gap_s either side
    if (t > only.stamp && !h.ended) return pending(out, t);
    if (std::abs(t - only.stamp) > config_.max_gap_s) {
      out.why = t < only.stamp ? "image before the stream starts (beyond max_gap_s)"
                               : "image after the stream ends (beyond max_gap_s)";
      return out;
    }
    out.ok = true;
    out.value = valueOf(only);
    return out;
  }
  // A second sample is needed to interpolate (or to know there is none).
  if (!h.ended) return pending(out, t);
  if (t == only.stamp) {
    out.ok = true;
    out.value = valueOf(only);
  } else {
    out.why = "stream has a single sample, not at this time";
  }
  return out;
}

template class Track<InsSample>;
template class Track<PodSample>;
template class Track<LosSample>;
template class Track<OrientationSample>;
template class Matcher<InsSample, InsPose>;
template class Matcher<PodSample, PodAngles>;
template class Matcher<LosSample, LosAttitude>;
template class Matcher<OrientationSample, Eigen::Quaterniond>;

}  // namespace sea_target_geolocation
