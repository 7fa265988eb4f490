#include "sea_target_geolocation/ros/conversions.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace sea_target_geolocation {

bool rosTimeFromSeconds(double seconds, ros::Time& out) {
  out = ros::Time(0, 0);
  if (!(seconds >= 0.0) || !(seconds < static_cast<double>(std::numeric_limits<std::uint32_t>::max()))) return false;
  const std::int64_t utime = utimeFromSeconds(seconds);
  out = ros::Time(static_cast<std::uint32_t>(utime / 1000000), static_cast<std::uint32_t>(utime % 1000000) * 1000);
  return true;
}

ros::Time rosTime(double s) {
  ros::Time t;
  if (!rosTimeFromSeconds(s, t)) throw std::out_of_range("stamp " + std::to_string(s) + " s is not a ROS time");
  return t;
}

double seconds(const ros::Time& t) {
  return secondsFromUtime(static_cast<std::int64_t>(t.sec) * 1000000 + static_cast<std::int64_t>(t.nsec / 1000));
}

InsSample insSample(const InsSolution& m) {
  return {seconds(m.header.stamp), {m.lat_deg, m.lon_deg, m.height_m, m.heading_deg, m.pitch_deg, m.roll_deg}};
}

PodSample podSample(const PodState& m) { return {seconds(m.header.stamp), {m.pan_deg, m.tilt_deg, m.focal_mm}}; }

InsSolution insMessage(const InsSample& s) {
  InsSolution m;
  m.header.stamp = rosTime(s.stamp);
  m.header.frame_id = kInsFrameId;
  m.lat_deg = s.pose.lat_deg;
  m.lon_deg = s.pose.lon_deg;
  m.height_m = s.pose.height_m;
  m.heading_deg = s.pose.heading_deg;
  m.pitch_deg = s.pose.pitch_deg;
  m.roll_deg = s.pose.roll_deg;
  return m;
}

PodState podMessage(const PodSample& s) {
  PodState m;
  m.header.stamp = rosTime(s.stamp);
  m.header.frame_id = kPodFrameId;
  m.pan_deg = s.pod.pan_deg;
  m.tilt_deg = s.pod.tilt_deg;
  m.focal_mm = s.pod.focal_mm;
  return m;
}

TargetGeolocation geolocationMessage(std::int64_t target_id, const Pixel& pixel, const Geolocation& g) {
  TargetGeolocation m;
  m.target_id = target_id;
  m.status = static_cast<std::uint8_t>(g.status);
  m.detail = g.detail;
  // Pixels are echoed as received; a non-finite one is reported as 0 beside its
  // INVALID_INPUT status, so that no NaN leaves the node.
  m.u_px = std::isfinite(pixel.u) ? pixel.u : 0.0;
  m.v_px = std::isfinite(pixel.v) ? pixel.v : 0.0;
  if (g.ok()) {
    m.lat_deg = g.lat_deg;
    m.lon_deg = g.lon_deg;
    m.height_m = g.height_m;
    m.slant_range_m = g.slant_range_m;
    m.ground_range_m = g.ground_range_m;
    m.sigma_east_m = g.sigma_east_m;
    m.sigma_north_m = g.sigma_north_m;
    m.corr_east_north = g.corr_east_north;
    m.cep95_m = g.cep95_m;
  }
  return m;
}

}  // namespace sea_target_geolocation
