#include "sea_target_geolocation/reporting/cot.h"

#include <algorithm>
#include <cmath>

#include "sea_target_geolocation/core/numbers.h"
#include "sea_target_geolocation/core/text.h"
#include "sea_target_geolocation/geometry/geodesy.h"
#include "sea_target_geolocation/geometry/rotations.h"
#include "sea_target_geolocation/reporting/track_log.h"

namespace sea_target_geolocation {

namespace {

// A state this long past its latest detection is a prediction (CoT how m-p).
constexpr double kPredictedAfter_s = 1.0;
// Mean Earth radius for the distance to the horizon (a sensor cone's length).
constexpr double kEarthRadius_m = 6371e3;

std::string attribute(const char* name, const std::string& value) { return std::string(" ") + name + "=\"" + value + "\""; }

/// CoT's times: ISO 8601 UTC with milliseconds.
std::string cotTime(double stamp) { return isoTime(stamp, 3); }

std::string eventHead(const std::string& uid, const std::string& type, const std::string& how, double time,
                      double stale) {
  return "<event" + attribute("version", "2.0") + attribute("uid", uid) + attribute("type", type) +
         attribute("how", how) + attribute("time", cotTime(time)) + attribute("start", cotTime(time)) +
         attribute("stale", cotTime(stale)) + ">";
}

std::string point(const GeodeticPoint& p, double ce_m, double le_m) {
  return "<point" + attribute("lat", fixed(p.lat_deg, 8)) + attribute("lon", fixed(p.lon_deg, 8)) +
         attribute("hae", fixed(p.height_m, 2)) + attribute("ce", fixed(ce_m, 1)) + attribute("le", fixed(le_m, 1)) +
         "/>";
}

/// An angle of the circle in [0, 360) as printed with @p decimals (359.96 would print
/// as 360.0 with one).
std::string courseText(double course_deg, int decimals = 1) {
  double c = std::fmod(std::fmod(course_deg, 360.0) + 360.0, 360.0);
  if (c >= 360.0 - 0.5 * std::pow(10.0, -decimals)) c = 0.0;
  return fixed(c, decimals);
}

/// The track's course and speed with their 1σ (the drift covariance along and across
/// the drift); course 1σ capped at 180° for a target that hardly moves.
std::string trackDetail(const TrackState& s) {
  const double speed = s.speed();
  std::string out = "<track" + attribute("course", courseText(s.courseDeg())) + attribute("speed", fixed(speed, 2));
  if (speed > 0.0) {
    const Eigen::Vector2d along(s.vel_east_mps / speed, s.vel_north_mps / speed);
    const Eigen::Vector2d across(-along.y(), along.x());
    const double e_speed = std::sqrt(std::max(0.0, along.dot(s.velocity_covariance * along)));
    const double e_course = std::min(180.0, std::sqrt(std::max(0.0, across.dot(s.velocity_covariance * across))) /
                                                speed / kDegToRad);
    out += attribute("eCourse", fixed(e_course, 1)) + attribute("eSpeed", fixed(e_speed, 2));
  }
  return out + "/>";
}

}  // namespace

std::string cotTrackUid(const CotConfig& cot, std::int64_t target_id) {
  return cot.platform_uid + ".T" + std::to_string(target_id);
}

std::string cotTrackEvent(const TrackState& s, const CotConfig& cot, double delete_after_s, double height_sigma_m) {
  const double ce = circularErrorRadius(s.position_covariance(0, 0), s.position_covariance(1, 1),
                                        s.position_covariance(0, 1), kCotCircularProbability);
  const double stale = std::max(s.last_fix + delete_after_s, s.stamp + 1.0);
  const std::string how = s.stamp - s.last_fix > kPredictedAfter_s ? "m-p" : "m-i";
  std::string remarks = "target " + std::to_string(s.target_id) +
                        (s.detector_id != kNoDetectorId ? " (detector id " + std::to_string(s.detector_id) + ")" : "") +
                        ": " + std::to_string(s.detections) + " detections, CEP95 " + fixed(s.cep95_m, 1) +
                        " m, drift " + fixed(s.speed(), 2) + " m/s toward " + courseText(s.courseDeg()) +
                        " deg, latest detection " + isoTime(s.last_fix, 1);
  return eventHead(cotTrackUid(cot, s.target_id), cot.target_type, how, s.stamp, stale) +
         point(s.position, ce, height_sigma_m) + "<detail>" +
         "<contact" + attribute("callsign", cot.callsign + " T" + std::to_string(s.target_id)) + "/>" +
         trackDetail(s) +
         "<link" + attribute("uid", cot.platform_uid) + attribute("type", cot.platform_type) +
         attribute("relation", "p-p") + "/>" +
         "<remarks>" + xmlEscaped(remarks) + "</remarks></detail></event>";
}

std::optional<PlatformView> platformView(const Geolocator& locator, const PoseGeometry& pose, double stamp) {
  if (!pose.ok()) return std::nullopt;
  const CameraConfig& camera = locator.config().camera;
  const SigmaConfig& sigmas = locator.config().sigmas;
  PlatformView v;
  v.stamp = stamp;
  v.position = {pose.lat_deg, pose.lon_deg, pose.height_m};
  v.ce_m = circularErrorRadius(std::pow(sigmas.insHorizontal(), 2), std::pow(sigmas.insHorizontal(), 2), 0.0,
                               kCotCircularProbability);
  v.le_m = sigmas.insHeight();
  const Pixel centre{camera.principalU(), camera.principalV()};
  const Eigen::Vector3d los = locator.lineOfSightEnu(pose, centre);
  v.sensor_azimuth_deg = std::fmod(std::atan2(los.x(), los.y()) / kDegToRad + 360.0, 360.0);
  v.sensor_elevation_deg = std::asin(std::clamp(los.z(), -1.0, 1.0)) / kDegToRad;
  v.sensor_fov_deg = 2.0 * std::atan(0.5 * camera.width_px * camera.pixel_pitch_mm[0] / pose.focal_mm) / kDegToRad;
  v.sensor_vfov_deg = 2.0 * std::atan(0.5 * camera.height_px * camera.pixel_pitch_mm[1] / pose.focal_mm) / kDegToRad;
  const Geolocation g = locator.locate(pose, centre, std::nullopt, LocateOptions(Model::Iesi));
  if (g.ok()) {
    v.sensor_range_m = g.slant_range_m;
  } else {
    const double h = std::max(0.0, pose.height_m - pose.surface_height_nadir_m);
    v.sensor_range_m = std::sqrt(2.0 * kEarthRadius_m * h + h * h);
  }
  return v;
}

std::optional<PlatformView> platformViewAt(const Geolocator& locator, const PoseTimeline& timeline, double t) {
  const ImagePose now = timeline.at(t, true);
  if (!now.ok()) return std::nullopt;
  auto view = platformView(locator, poseGeometry(locator, now), t);
  if (!view) return std::nullopt;
  const ImagePose before = timeline.at(t - 1.0, true);
  if (before.platform && now.platform) {
    double distance_m, azimuth_deg, back_azimuth_deg;
    geodesicInverse(before.platform->lat_deg, before.platform->lon_deg, now.platform->lat_deg, now.platform->lon_deg,
                    distance_m, azimuth_deg, back_azimuth_deg);
    view->speed_mps = distance_m;  // over the one second
    view->course_deg = std::fmod(azimuth_deg + 360.0, 360.0);
  }
  return view;
}

std::string cotPlatformEvent(const PlatformView& v, const CotConfig& cot, double stale_after_s) {
  std::string detail = "<contact" + attribute("callsign", cot.callsign) + "/>";
  if (v.course_deg && v.speed_mps) {
    detail += "<track" + attribute("course", courseText(*v.course_deg)) + attribute("speed", fixed(*v.speed_mps, 2)) +
              "/>";
  }
  detail += "<sensor" + attribute("azimuth", courseText(v.sensor_azimuth_deg, 2)) +
            attribute("elevation", fixed(v.sensor_elevation_deg, 2)) + attribute("fov", fixed(v.sensor_fov_deg, 3)) +
            attribute("vfov", fixed(v.sensor_vfov_deg, 3)) + attribute("range", fixed(v.sensor_range_m, 0)) +
            attribute("model", "IR pod") + "/>";
  return eventHead(cot.platform_uid, cot.platform_type, "m-g", v.stamp, v.stamp + stale_after_s) +
         point(v.position, v.ce_m, v.le_m) + "<detail>" + detail + "</detail></event>";
}

std::string cotEventsDocument(const TrackLog& tracks, const CotConfig& cot, double height_sigma_m) {
  std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<events>\n";
  for (const auto& entry : tracks.latest()) {
    out += cotTrackEvent(entry.second, cot, tracks.config().delete_after_s, height_sigma_m) + "\n";
  }
  return out + "</events>\n";
}

bool CotRateLimiter::allow(const std::string& uid, double stamp) {
  const auto it = last_.find(uid);
  if (it != last_.end() && stamp - it->second < min_interval_s_ && stamp >= it->second) return false;
  last_[uid] = stamp;
  return true;
}

}  // namespace sea_target_geolocation
