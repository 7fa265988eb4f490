#include "sea_target_geolocation/time_matching.h"

#include "sea_target_geolocation/csv.h"
#include "sea_target_geolocation/text.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace sea_target_geolocation {

namespace {

const InsPose& valueOf(const InsSample& s) { return s.pose; }
const PodAngles& valueOf(const PodSample& s) { return s.pod; }
InsPose interpolate(const InsPose& a, const InsPose& b, double w) { return interpolateIns(a, b, w); }
PodAngles interpolate(const PodAngles& a, const PodAngles& b, double w) { return interpolatePod(a, b, w); }

/// a + w·(b − a) along the shorter way round, in degrees.
double lerpAngle(double a, double b, double w) { return a + w * wrapDeg180(b - a); }

}  // namespace

const char* sampleProblem(const InsSample& s) {
  if (!std::isfinite(s.stamp)) return "INS stamp not a number";
  return invalidIns(s.pose);
}

const char* sampleProblem(const PodSample& s) {
  if (!std::isfinite(s.stamp)) return "pod stamp not a number";
  return invalidPod(s.pod);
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
  return out;
}

template <typename Sample>
Track<Sample>::Track(const std::vector<Sample>& samples, double offset_s, const std::vector<RefusedSample>& refused) {
  reserveLarge(samples_, samples.size());
  // Each refusal reason once as the NO_POSE reason of the images that would need it.
  auto refuse = [this, offset_s](double stamp, const char* why) {
    if (!std::isfinite(stamp)) return;  // a sample without a time closes no bracket
    static thread_local std::string message;
    message = "a sample needed at this time was refused: ";
    message += why;
    refused_.push_back({stamp + offset_s, internText(message)});
  };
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
  std::stable_sort(refused_.begin(), refused_.end(),
                   [](const RefusedSample& a, const RefusedSample& b) { return a.stamp < b.stamp; });
}

template <typename Sample>
const char* Track<Sample>::refusedBetween(double from, double to) const {
  const auto first = std::upper_bound(refused_.begin(), refused_.end(), from,
                                      [](double t, const RefusedSample& r) { return t < r.stamp; });
  return first != refused_.end() && first->stamp < to ? first->why : nullptr;
}

template <typename Sample>
std::size_t Track<Sample>::bracket(double t) const {
  const auto upper = std::upper_bound(samples_.begin(), samples_.end(), t,
                                      [](double value, const Sample& s) { return value < s.stamp; });
  const std::size_t i = static_cast<std::size_t>(upper - samples_.begin());
  if (i == 0) return 0;
  return std::min(i - 1, samples_.size() - 2);
}

template <typename Sample, typename Value>
Matcher<Sample, Value>::Matcher(const std::vector<Sample>& samples, double offset_s, const TimeMatchingConfig& config,
                                const std::vector<RefusedSample>& refused)
    : Track<Sample>(samples, offset_s, refused), config_(config) {}

template <typename Sample, typename Value>
Matched<Value> Matcher<Sample, Value>::at(double t) const {
  Matched<Value> out;
  const auto& s = this->samples_;
  if (!std::isfinite(t)) {
    out.why = "image stamp is not a number";
    return out;
  }
  if (s.empty()) {
    out.why = "stream has no samples";
    return out;
  }
  // A refused sample nearer to t than the sample used would have been the one used.
  auto refusedNearer = [this, t](double used) {
    const double d = std::abs(t - used);
    return this->refused_.empty() ? nullptr : this->refusedBetween(t - d - 1e-12, t + d);
  };
  if (s.size() == 1) {
    if (std::abs(t - s[0].stamp) <= (config_.mode == MatchMode::Nearest ? config_.nearest_window_s : 0.0)) {
      if (const char* refused = refusedNearer(s[0].stamp)) {
        out.why = refused;
        return out;
      }
      out.ok = true;
      out.value = valueOf(s[0]);
    } else {
      out.why = "stream has a single sample, not at this time";
    }
    return out;
  }
  const std::size_t i = this->bracket(t);
  const Sample& a = s[i];
  const Sample& b = s[i + 1];
  if (config_.mode == MatchMode::Nearest) {
    // The seed's rule: the closest sample, if within the window (half the image
    // period by default, 17 ms at 30 Hz).
    const Sample& near = (std::abs(t - a.stamp) <= std::abs(b.stamp - t)) ? a : b;
    if (std::abs(t - near.stamp) > config_.nearest_window_s) {
      out.why = "no sample within the nearest-match window";
      return out;
    }
    if (const char* refused = refusedNearer(near.stamp)) {
      out.why = refused;
      return out;
    }
    out.ok = true;
    out.value = valueOf(near);
    return out;
  }
  if (t < a.stamp - config_.max_gap_s || t > b.stamp + config_.max_gap_s) {
    out.why = t < a.stamp ? "image before the stream starts (beyond max_gap_s)"
                          : "image after the stream ends (beyond max_gap_s)";
    return out;
  }
  if (t >= a.stamp && t <= b.stamp && b.stamp - a.stamp > config_.max_gap_s) {
    out.why = "gap in the stream longer than max_gap_s";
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
  const double w = (t - a.stamp) / (b.stamp - a.stamp);
  out.ok = true;
  out.value = interpolate(valueOf(a), valueOf(b), w);
  return out;
}

template class Track<InsSample>;
template class Track<PodSample>;
template class Matcher<InsSample, InsPose>;
template class Matcher<PodSample, PodAngles>;

}  // namespace sea_target_geolocation
