#include "sea_target_geolocation/estimation/unit_checks.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "sea_target_geolocation/core/numbers.h"
#include "sea_target_geolocation/geometry/rotations.h"

namespace sea_target_geolocation {

namespace {

// A stream must have this many samples, and an angle must move this much (in the
// stream's own unit), before a pattern says anything about its unit.
constexpr std::size_t kMinSamples = 10;
constexpr double kMinMotion = 0.2;

// A stretch of ground for the course: at least this long, covered within this time (a
// platform slower than 2 m/s, hovering or drifting, gives no course).
constexpr double kStretch_m = 20.0;
constexpr double kStretchTime_s = 10.0;
// The mean resultant length above which a set of angles counts as one angle (within
// ≈ ±25°: a crab angle in wind), and below which it counts as spread (a turn of ≈ 80°
// or more seen through 2 × the turn).
constexpr double kAgree = 0.9;
constexpr double kSpread = 0.7;
constexpr double kMetresPerDegree = 6371000.0 * kPi / 180.0;

}  // namespace

void PoseUnitCheck::Resultant::add(double deg) {
  c += std::cos(deg2rad(deg));
  s += std::sin(deg2rad(deg));
  ++n;
}

double PoseUnitCheck::Resultant::length() const { return n ? std::hypot(c, s) / static_cast<double>(n) : 0.0; }

double PoseUnitCheck::Resultant::meanDeg() const { return rad2deg(std::atan2(s, c)); }

void PoseUnitCheck::addIns(const InsSample& x) {
  const InsPose& p = x.pose;
  if (!std::isfinite(x.stamp) || !std::isfinite(p.lat_deg) || !std::isfinite(p.lon_deg) || !std::isfinite(p.heading_deg) ||
      !std::isfinite(p.pitch_deg) || !std::isfinite(p.roll_deg)) {
    return;
  }
  ++ins_count_;
  lat_.add(p.lat_deg), lon_.add(p.lon_deg), heading_.add(p.heading_deg), pitch_.add(p.pitch_deg), roll_.add(p.roll_deg);
  const double dt = anchor_ ? x.stamp - anchor_->stamp : 0.0;
  if (!anchor_ || !(dt >= 0.0) || dt > kStretchTime_s) {
    anchor_ = x;
    anchor_cos_lat_ = std::cos(deg2rad(p.lat_deg));
    return;
  }
  const double north = (p.lat_deg - anchor_->pose.lat_deg) * kMetresPerDegree;
  double lon_step = p.lon_deg - anchor_->pose.lon_deg;
  if (std::abs(lon_step) > 180.0) lon_step = wrapDeg180(lon_step);  // (over the antimeridian)
  const double east = lon_step * kMetresPerDegree * anchor_cos_lat_;
  if (north * north + east * east < kStretch_m * kStretch_m) return;
  const double course = rad2deg(std::atan2(east, north));
  // The heading over the stretch: the mean of its ends, on the circle.
  const double heading = anchor_->pose.heading_deg + 0.5 * wrapDeg180(p.heading_deg - anchor_->pose.heading_deg);
  crab_.add(course - heading);
  against_.add(course + heading);
  anchor_ = x;
  anchor_cos_lat_ = std::cos(deg2rad(p.lat_deg));
}

void PoseUnitCheck::addPod(const PodSample& x) {
  if (!std::isfinite(x.pod.pan_deg) || !std::isfinite(x.pod.tilt_deg)) return;
  ++pod_count_;
  pan_.add(x.pod.pan_deg), tilt_.add(x.pod.tilt_deg);
}

std::string PoseUnitCheck::headingSense(const std::string& source) const {
  if (crab_.n < kMinSamples || !(against_.length() >= kAgree) || !(crab_.length() <= kSpread)) return "";
  const double sum = wrapDeg180(against_.meanDeg());
  // (Latitude and longitude swapped mirror the course as an ENU yaw mirrors the heading.)
  const std::string what = std::abs(sum - 90.0) < 20.0 ? "an ENU yaw (counter-clockwise from east, ROS REP 103: 90 - heading)? "
                                                         "or latitude and longitude swapped?"
                           : std::abs(sum) < 20.0      ? "a heading negated (counter-clockwise from north)?"
                                                       : "a heading counter-clockwise?";
  return source + ": the heading turns against the course over ground (course - heading spreads, resultant " +
         fixed(crab_.length(), 2) + "; course + heading stays at " + fixed(sum, 0) + " deg, resultant " +
         fixed(against_.length(), 2) + ", over " + std::to_string(crab_.n) + " stretches of at least 20 m): " + what +
         " (heading_deg is clockwise from true north)";
}

std::vector<std::string> PoseUnitCheck::warnings(const std::string& ins_source, const std::string& pod_source) const {
  std::vector<std::string> out;
  if (ins_count_ >= kMinSamples) {
    if (lat_.within(-kPi / 2, kPi / 2) && lon_.within(-kPi, 2 * kPi)) {
      out.push_back(ins_source + ": latitude and longitude never leave [-1.571, 1.571] x [-3.142, 6.283]: radians? "
                    "(degrees are expected; degrees so near 0 N 0 E are legal)");
    }
    if (heading_.within(-kPi, 2 * kPi) && pitch_.within(-kPi, kPi) && roll_.within(-kPi, kPi) &&
        heading_.span() > kMinMotion) {
      out.push_back(ins_source + ": heading, pitch and roll never leave +-pi (+-3.142) while the heading turns by " +
                    fixed(heading_.span(), 3) + ": radians? (degrees are expected)");
    }
    const std::string sense = headingSense(ins_source);
    if (!sense.empty()) out.push_back(sense);
  }
  if (pod_count_ >= kMinSamples && pan_.within(-2 * kPi, 2 * kPi) && tilt_.within(-kPi, kPi) && pan_.span() > kMinMotion) {
    out.push_back(pod_source + ": pan and tilt never leave +-pi (+-3.142) while the pan moves by " + fixed(pan_.span(), 3) +
                  ": radians? (degrees are expected; a pod staring within +-3 degrees is legal)");
  }
  return out;
}

std::vector<std::string> poseUnitWarnings(const RecordedStreams& s) {
  PoseUnitCheck check;
  for (const InsSample& x : s.ins) check.addIns(x);
  for (const PodSample& x : s.pod) check.addPod(x);
  return check.warnings(s.ins_source, s.pod_source);
}

std::string pixelUnitWarning(const PixelExtent& p, const CameraConfig& camera, const std::string& source) {
  if (p.count < kMinSamples) return "";
  if (p.min_u >= 0 && p.max_u <= 1 && p.min_v >= 0 && p.max_v <= 1) {
    return source + ": every pixel of " + std::to_string(p.count) +
           " detections is inside [0, 1] x [0, 1]: coordinates normalised to the image? (pixels are expected: u in [0, " +
           std::to_string(camera.width_px) + "], v in [0, " + std::to_string(camera.height_px) + "])";
  }
  if (p.count >= 100 && p.max_u <= camera.width_px / 2.0 && p.max_v <= camera.height_px / 2.0) {
    return source + ": every pixel of " + std::to_string(p.count) + " detections is in the top-left quarter of the " +
           std::to_string(camera.width_px) + "x" + std::to_string(camera.height_px) +
           " image: a detector working on a binned (half-size) image? (camera.width/height must be its size)";
  }
  return "";
}

namespace {

// The GPS epoch (1980-01-06) in Unix seconds, and GPS time's lead on UTC since 2017-01-01.
constexpr double kGpsEpochUnix_s = 315964800.0;
constexpr double kGpsLeadOnUtc_s = 18.0;
// Unix seconds of 2100-01-01: a recording's stamps in Unix seconds lie between the GPS
// epoch and this.
constexpr double kYear2100Unix_s = 4102444800.0;

bool plausibleUnixSeconds(double stamp) { return stamp >= kGpsEpochUnix_s && stamp < kYear2100Unix_s; }

/// What the detections' span, set against the INS's, most likely is (empty: no guess).
/// A scale is judged on the spans' middles (within 1 %); an offset v when the detections'
/// span moved back by v lies within the INS's (to a second: a detector starts after the
/// INS and stops before it).
std::string clockGuess(const StampExtent& d, double ins_first, double ins_last, const std::string& whose) {
  const double d_mid = 0.5 * (d.first + d.last), i_mid = 0.5 * (ins_first + ins_last);
  if (d_mid > 0.0 && i_mid > 0.0) {
    const double ratio = d_mid / i_mid;
    const std::pair<double, const char*> scales[] = {{1e3, "milliseconds"}, {1e6, "microseconds"}, {1e9, "nanoseconds"}};
    for (const auto& [scale, unit] : scales) {
      if (std::abs(ratio / scale - 1.0) < 0.01) return whose + " stamps in " + unit + "? (seconds are expected)";
      if (!(std::abs(ratio * scale - 1.0) < 0.01)) continue;
      // Smaller by the scale: the INS in a finer unit, or these in a coarser one than
      // their field's (milliseconds in an LCM utime, which is microseconds).
      if (plausibleUnixSeconds(i_mid) && !plausibleUnixSeconds(d_mid)) {
        return whose + " stamps " + (scale == 1e3 ? "1000" : scale == 1e6 ? "a million" : "a thousand million") +
               " times too small: written in a coarser unit than their field's? (an LCM utime is in microseconds)";
      }
      return std::string("the INS's stamps in ") + unit + "? (seconds are expected)";
    }
  }
  const auto shiftedBy = [&](double v) { return d.last - ins_last - 1.0 <= v && v <= d.first - ins_first + 1.0; };
  const double gps = kGpsEpochUnix_s - kGpsLeadOnUtc_s;
  if (shiftedBy(-gps)) return whose + " stamps in GPS seconds since 1980-01-06? (Unix seconds are expected)";
  if (shiftedBy(gps)) return "the INS's stamps in GPS seconds since 1980-01-06? (Unix seconds are expected)";
  for (int hours = -14; hours <= 14; ++hours) {
    if (hours != 0 && shiftedBy(3600.0 * hours)) {
      return whose + " stamps " + std::to_string(std::abs(hours)) + " h " + (hours > 0 ? "ahead" : "behind") +
             ": one stream on local time? (UTC is expected)";
    }
  }
  if (shiftedBy(kGpsLeadOnUtc_s) || shiftedBy(-kGpsLeadOnUtc_s)) return "18 s apart: one stream on GPS time? (UTC is expected)";
  return "";
}

}  // namespace

std::vector<std::string> stampUnitWarnings(const StampExtent& detections, const RecordedStreams& s) {
  StreamStamps stamps{{}, {}, detections, s.ins_source, s.pod_source, s.detections_source};
  if (!s.ins.empty()) stamps.ins = {s.ins.size(), s.ins.front().stamp, s.ins.back().stamp};
  for (const PodSample& p : s.pod) stamps.pod.add(p.stamp);
  return stampUnitWarnings(stamps);
}

std::vector<std::string> stampUnitWarnings(const StreamStamps& s) {
  std::vector<std::string> out;
  if (s.ins.count < kMinSamples) return out;
  const double ins_first = s.ins.first, ins_last = s.ins.last;
  const auto check = [&](const StampExtent& d, const std::string& source, const char* what, const std::string& whose) {
    if (d.count < kMinSamples || !std::isfinite(d.first) || !std::isfinite(d.last)) return;
    if (d.last >= ins_first && d.first <= ins_last) return;
    const std::string guess = clockGuess(d, ins_first, ins_last, whose);
    out.push_back(source + ": no " + what + " stamp (" + fixed(d.first, 3) + " .. " + fixed(d.last, 3) + ") falls within " +
                  s.ins_source + "'s (" + fixed(ins_first, 3) + " .. " + fixed(ins_last, 3) +
                  "), so no detection can be located: " + (guess.empty() ? "the streams are on different clocks" : guess));
  };
  check(s.pod, s.pod_source, "pod sample's", "the pod's");
  check(s.detections, s.detections_source, "detection's", "the detections'");
  return out;
}

std::vector<std::string> recordingUnitWarnings(const RecordedStreams& streams, const PixelExtent& pixels,
                                               const StampExtent& detection_stamps, const CameraConfig& camera) {
  std::vector<std::string> out = poseUnitWarnings(streams);
  std::string pixel = pixelUnitWarning(pixels, camera, streams.detections_source);
  if (!pixel.empty()) out.push_back(std::move(pixel));
  for (std::string& w : stampUnitWarnings(detection_stamps, streams)) out.push_back(std::move(w));
  return out;
}

}  // namespace sea_target_geolocation
