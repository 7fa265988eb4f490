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

struct Range {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  void add(double v) { lo = std::min(lo, v), hi = std::max(hi, v); }
  double span() const { return hi - lo; }
  bool within(double a, double b) const { return lo >= a && hi <= b; }
};

}  // namespace

std::vector<std::string> poseUnitWarnings(const RecordedStreams& s) {
  std::vector<std::string> out;
  if (s.ins.size() >= kMinSamples) {
    Range lat, lon, heading, pitch, roll;
    for (const InsSample& x : s.ins) {
      lat.add(x.pose.lat_deg), lon.add(x.pose.lon_deg), heading.add(x.pose.heading_deg);
      pitch.add(x.pose.pitch_deg), roll.add(x.pose.roll_deg);
    }
    if (lat.within(-kPi / 2, kPi / 2) && lon.within(-kPi, 2 * kPi)) {
      out.push_back(s.ins_source + ": latitude and longitude never leave [-1.571, 1.571] x [-3.142, 6.283]: radians? "
                    "(degrees are expected; degrees so near 0 N 0 E are legal)");
    }
    if (heading.within(-kPi, 2 * kPi) && pitch.within(-kPi, kPi) && roll.within(-kPi, kPi) &&
        heading.span() > kMinMotion) {
      out.push_back(s.ins_source + ": heading, pitch and roll never leave +-pi (+-3.142) while the heading turns by " +
                    fixed(heading.span(), 3) + ": radians? (degrees are expected)");
    }
  }
  if (s.pod.size() >= kMinSamples) {
    Range pan, tilt;
    for (const PodSample& x : s.pod) pan.add(x.pod.pan_deg), tilt.add(x.pod.tilt_deg);
    if (pan.within(-2 * kPi, 2 * kPi) && tilt.within(-kPi, kPi) && pan.span() > kMinMotion) {
      out.push_back(s.pod_source + ": pan and tilt never leave +-pi (+-3.142) while the pan moves by " +
                    fixed(pan.span(), 3) + ": radians? (degrees are expected; a pod staring within +-3 degrees is legal)");
    }
  }
  return out;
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

}  // namespace sea_target_geolocation
