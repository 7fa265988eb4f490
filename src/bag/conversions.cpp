#include "sea_target_geolocation/bag/conversions.h"

#include "sea_target_geolocation/io/lcm_codec.h"
#include "sea_target_geolocation/io/lcm_log.h"

#include <boost/make_shared.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace sea_target_geolocation {

std::optional<ros::Time> rosTimeFromSeconds(double seconds) {
  if (!(seconds >= 0.0) || !(seconds < static_cast<double>(std::numeric_limits<std::uint32_t>::max()))) {
    return std::nullopt;
  }
  const std::int64_t utime = utimeFromSeconds(seconds);
  return ros::Time(static_cast<std::uint32_t>(utime / 1000000), static_cast<std::uint32_t>(utime % 1000000) * 1000);
}

ros::Time rosTime(double s) {
  const auto t = rosTimeFromSeconds(s);
  if (!t) throw std::out_of_range("stamp " + std::to_string(s) + " s is not a ROS time");
  return *t;
}

double seconds(const ros::Time& t) {
  return secondsFromUtime(static_cast<std::int64_t>(t.sec) * 1000000 + static_cast<std::int64_t>(t.nsec / 1000));
}

InsSample insSample(const InsSolution& m) {
  return {seconds(m.header.stamp), {m.lat_deg, m.lon_deg, m.height_m, m.heading_deg, m.pitch_deg, m.roll_deg}};
}

PodSample podSample(const PodState& m) {
  return {seconds(m.header.stamp), {m.pan_deg, m.tilt_deg, m.focal_mm, m.roll_deg}};
}

InsSolution insMessage(const InsSample& s) {
  InsSolution m;
  m.header.stamp = rosTime(s.stamp);
  m.header.frame_id = frames::kBaseLink;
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
  m.header.frame_id = frames::kPodBase;
  m.pan_deg = s.pod.pan_deg;
  m.tilt_deg = s.pod.tilt_deg;
  m.focal_mm = s.pod.focal_mm;
  m.roll_deg = s.pod.roll_deg;
  return m;
}

DetectionArray::Ptr detectionArrayMessage(double stamp, std::int64_t frame, const Detection* detections,
                                          std::size_t count) {
  auto m = boost::make_shared<DetectionArray>();
  m->header.stamp = rosTimeFromSeconds(stamp).value_or(ros::Time(0, 0));
  m->header.frame_id = frames::kPodCameraOptical;
  m->frame = frame;
  m->detections.resize(count);
  for (std::size_t k = 0; k < count; ++k) {
    m->detections[k].target_id = detections[k].target_id;
    m->detections[k].u_px = detections[k].pixel.u;
    m->detections[k].v_px = detections[k].pixel.v;
    m->detections[k].range_m = detections[k].range_m.value_or(0.0);
  }
  return m;
}

// The message's constants are the status table's values.
static_assert(TargetGeolocation::OK == statusIndex(Status::Ok) &&
                  TargetGeolocation::NO_INTERSECTION == statusIndex(Status::NoIntersection) &&
                  TargetGeolocation::NO_POSE == statusIndex(Status::NoPose) &&
                  TargetGeolocation::INVALID_INPUT == statusIndex(Status::InvalidInput) &&
                  TargetGeolocation::INVALID_INPUT + 1 == kStatusCount,
              "TargetGeolocation.msg's status constants must match core/status.h");

const char* statusText(std::uint8_t status) {
  const auto s = statusFromCode(status);
  return s ? statusName(*s) : "?";
}

sensor_msgs::NavSatFix::Ptr navSatFixMessage(const ros::Time& stamp, const Geolocation& g, double surface_sigma_m) {
  auto fix = boost::make_shared<sensor_msgs::NavSatFix>();
  fix->header.stamp = stamp;
  fix->header.frame_id = frames::kEarth;  // WGS-84, the frame of the TF chain's root
  fix->status.status = sensor_msgs::NavSatStatus::STATUS_FIX;
  fix->latitude = g.lat_deg;
  fix->longitude = g.lon_deg;
  fix->altitude = g.height_m;  // NavSatFix altitude is ellipsoidal, like ours
  const double c = g.corr_east_north * g.sigma_east_m * g.sigma_north_m;
  const double su = surface_sigma_m;
  fix->position_covariance = {g.sigma_east_m * g.sigma_east_m, c, 0, c, g.sigma_north_m * g.sigma_north_m, 0, 0, 0,
                              su * su};
  fix->position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_KNOWN;
  return fix;
}

LineOfSight::Ptr lineOfSightMessage(double stamp, const LosAttitude& filtered, const std::array<double, 3>& sigma_deg,
                                    const LosAttitude& measured) {
  auto msg = boost::make_shared<LineOfSight>();
  msg->header.stamp = rosTime(stamp);
  msg->header.frame_id = "enu";
  msg->heading_deg = filtered.heading_deg;
  msg->pitch_deg = filtered.pitch_deg;
  msg->roll_deg = filtered.roll_deg;
  std::copy(sigma_deg.begin(), sigma_deg.end(), msg->sigma_deg.begin());
  msg->measured_deg = {measured.heading_deg, measured.pitch_deg, measured.roll_deg};
  return msg;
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
    m.correlated_var_east_m2 = g.correlated_covariance(0, 0);
    m.correlated_cov_east_north_m2 = g.correlated_covariance(0, 1);
    m.correlated_var_north_m2 = g.correlated_covariance(1, 1);
    m.image_area_m2 = g.image_area_m2;
    m.range_sea_height_m = g.range_sea_height_m.value_or(0.0);
    m.range_sea_height_sigma_m = g.range_sea_height_m ? g.range_sea_height_sigma_m : 0.0;
  }
  return m;
}

TrackMeasurement trackMeasurement(double stamp, const TargetGeolocation& t) {
  Geolocation g;
  g.sigma_east_m = t.sigma_east_m;
  g.sigma_north_m = t.sigma_north_m;
  g.corr_east_north = t.corr_east_north;
  TrackMeasurement m;
  m.stamp = stamp;
  m.target_id = t.target_id;
  m.position = {t.lat_deg, t.lon_deg, t.height_m};
  m.covariance = g.covariance();
  m.correlated_covariance << t.correlated_var_east_m2, t.correlated_cov_east_north_m2, t.correlated_cov_east_north_m2,
      t.correlated_var_north_m2;
  m.image_area_m2 = t.image_area_m2;
  return m;
}

TargetTrack trackMessage(const TrackState& s) {
  TargetTrack m;
  m.target_id = s.target_id;
  m.detector_id = s.detector_id;
  m.lat_deg = s.position.lat_deg;
  m.lon_deg = s.position.lon_deg;
  m.height_m = s.position.height_m;
  m.vel_east_mps = s.vel_east_mps;
  m.vel_north_mps = s.vel_north_mps;
  m.speed_mps = s.speed();
  m.course_deg = s.courseDeg();
  m.sigma_east_m = s.sigmaEast();
  m.sigma_north_m = s.sigmaNorth();
  m.corr_east_north = s.correlationEastNorth();
  m.cep95_m = s.cep95_m;
  m.sigma_vel_east_mps = std::sqrt(s.velocity_covariance(0, 0));
  m.sigma_vel_north_mps = std::sqrt(s.velocity_covariance(1, 1));
  m.detections = s.detections;
  m.rejected = s.rejected;
  m.restarts = s.restarts;
  m.first_fix = rosTimeFromSeconds(s.first_fix).value_or(ros::Time());
  m.last_fix = rosTimeFromSeconds(s.last_fix).value_or(ros::Time());
  return m;
}

TrackState trackState(const TargetTrack& m, double stamp) {
  TrackState s;
  s.target_id = m.target_id;
  s.detector_id = m.detector_id;
  s.stamp = stamp;
  s.position = {m.lat_deg, m.lon_deg, m.height_m};
  s.vel_east_mps = m.vel_east_mps;
  s.vel_north_mps = m.vel_north_mps;
  const double cov = m.corr_east_north * m.sigma_east_m * m.sigma_north_m;
  s.position_covariance << m.sigma_east_m * m.sigma_east_m, cov, cov, m.sigma_north_m * m.sigma_north_m;
  s.velocity_covariance << m.sigma_vel_east_mps * m.sigma_vel_east_mps, 0.0, 0.0,
      m.sigma_vel_north_mps * m.sigma_vel_north_mps;
  s.cep95_m = m.cep95_m;
  s.detections = m.detections;
  s.rejected = m.rejected;
  s.restarts = m.restarts;
  s.first_fix = seconds(m.first_fix);
  s.last_fix = seconds(m.last_fix);
  return s;
}

sensor_msgs::NavSatFix::Ptr navSatFixMessage(const ros::Time& stamp, const TrackState& s, double surface_sigma_m) {
  auto fix = boost::make_shared<sensor_msgs::NavSatFix>();
  fix->header.stamp = stamp;
  fix->header.frame_id = frames::kEarth;
  fix->status.status = sensor_msgs::NavSatStatus::STATUS_FIX;
  fix->latitude = s.position.lat_deg;
  fix->longitude = s.position.lon_deg;
  fix->altitude = s.position.height_m;
  const Eigen::Matrix2d& P = s.position_covariance;
  const double su = surface_sigma_m;
  fix->position_covariance = {P(0, 0), P(0, 1), 0, P(1, 0), P(1, 1), 0, 0, 0, su * su};
  fix->position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_KNOWN;
  return fix;
}

}  // namespace sea_target_geolocation
