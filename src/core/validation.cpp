#include "sea_target_geolocation/core/validation.h"

#include <cmath>

namespace sea_target_geolocation {

namespace {

bool within(double value, double lo, double hi) { return std::isfinite(value) && value >= lo && value <= hi; }

}  // namespace

const char* invalidIns(const InsPose& ins) {
  if (!within(ins.lat_deg, -90.0, 90.0)) return "INS latitude not a number in [-90, 90]";
  if (!within(ins.lon_deg, -180.0, 360.0)) return "INS longitude not a number in [-180, 360]";
  if (!within(ins.height_m, -1000.0, 100000.0)) return "INS height not a number in [-1000, 100000] m";
  if (!within(ins.heading_deg, -360.0, 360.0)) return "INS heading not a number in [-360, 360]";
  if (!within(ins.pitch_deg, -90.0, 90.0)) return "INS pitch not a number in [-90, 90]";
  if (!within(ins.roll_deg, -180.0, 180.0)) return "INS roll not a number in [-180, 180]";
  return nullptr;
}

const char* invalidPod(const PodAngles& pod) {
  if (!within(pod.pan_deg, -360.0, 360.0)) return "pod pan not a number in [-360, 360]";
  if (!within(pod.tilt_deg, -180.0, 180.0)) return "pod tilt not a number in [-180, 180]";
  if (!within(pod.roll_deg, -180.0, 180.0)) return "pod roll not a number in [-180, 180]";
  if (!within(pod.focal_mm, 1e-3, 1e4)) return "focal length not a number in (0, 10000] mm";
  return nullptr;
}

const char* sampleProblem(const InsSample& s) {
  if (!std::isfinite(s.stamp)) return "INS stamp not a number";
  return invalidIns(s.pose);
}

const char* sampleProblem(const PodSample& s) {
  if (!std::isfinite(s.stamp)) return "pod stamp not a number";
  return invalidPod(s.pod);
}

}  // namespace sea_target_geolocation
