#include "sea_target_geolocation/reporting/track_exports.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <vector>

#include "sea_target_geolocation/core/numbers.h"
#include "sea_target_geolocation/core/text.h"

namespace sea_target_geolocation {

namespace {

constexpr double kMetresPerNauticalMile = 1852.0;
constexpr double kKnotsPerMps = 3600.0 / 1852.0;
// A row this long after the track's latest detection says the target is lost.
constexpr double kLostAfter_s = 10.0;

std::string driftText(const TrackState& s) {
  return "drift " + fixed(s.speed(), 2) + " m/s toward " + fixed(s.courseDeg(), 0) + "°, CEP95 " + fixed(s.cep95_m, 1) +
         " m, " + std::to_string(s.detections) + " detections";
}

/// ddmm.mmmm,N or dddmm.mmmm,E.
std::string nmeaAngle(double deg, bool latitude) {
  const DegreesMinutes dm = degreesMinutes(deg, latitude, 4);
  char text[32];
  std::snprintf(text, sizeof text, latitude ? "%02d%07.4f,%c" : "%03d%07.4f,%c", dm.degrees, dm.minutes, dm.hemisphere);
  return text;
}

/// hhmmss.ss (UTC): the time of day of the ISO form, without its colons.
std::string nmeaTime(double stamp) {
  const std::string iso = isoTime(stamp, 2);  // YYYY-MM-DDTHH:MM:SS.ssZ
  return iso.substr(11, 2) + iso.substr(14, 2) + iso.substr(17, 5);
}

std::string sentence(const std::string& body) {
  char checksum[8];
  std::snprintf(checksum, sizeof checksum, "*%02X\r\n", nmeaChecksum(body));
  return "$" + body + checksum;
}

}  // namespace

unsigned nmeaChecksum(const std::string& body) {
  unsigned sum = 0;
  for (unsigned char c : body) sum ^= c;
  return sum;
}

std::string tracksGpx(const TrackLog& tracks) {
  std::string g =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<gpx version=\"1.1\" creator=\"sea_target_geolocation\" xmlns=\"http://www.topografix.com/GPX/1/1\">\n";
  for (const auto& [id, s] : tracks.latest()) {
    g += "<wpt lat=\"" + fixed(s.position.lat_deg, 8) + "\" lon=\"" + fixed(s.position.lon_deg, 8) + "\"><time>" +
         isoTime(s.last_fix, 1) + "</time><name>target " + std::to_string(id) + "</name><desc>" +
         xmlEscaped("latest detection; " + driftText(s)) + "</desc></wpt>\n";
  }
  for (const auto& entry : tracks.latest()) {
    const std::int64_t id = entry.first;
    g += "<trk><name>target " + std::to_string(id) + "</name><trkseg>\n";
    const auto points = tracks.points().find(id);
    if (points != tracks.points().end()) {
      for (const auto& [stamp, lat, lon] : points->second) {
        g += "<trkpt lat=\"" + fixed(lat, 8) + "\" lon=\"" + fixed(lon, 8) + "\"><time>" + isoTime(stamp, 1) +
             "</time></trkpt>\n";
      }
    }
    g += "</trkseg></trk>\n";
  }
  return g + "</gpx>\n";
}

std::string tracksOpenDriftGeojson(const TrackLog& tracks) {
  std::string g = "{\"type\":\"FeatureCollection\",\"features\":[";
  bool first = true;
  for (const auto& [id, s] : tracks.latest()) {
    const double radius = std::sqrt(0.5 * s.position_covariance.trace());
    const double sigma_ve = std::sqrt(std::max(0.0, s.velocity_covariance(0, 0)));
    const double sigma_vn = std::sqrt(std::max(0.0, s.velocity_covariance(1, 1)));
    g += std::string(first ? "" : ",") + "\n{\"type\":\"Feature\",\"id\":" + std::to_string(id) +
         ",\"geometry\":{\"type\":\"Point\",\"coordinates\":[" + fixed(s.position.lon_deg, 8) + "," +
         fixed(s.position.lat_deg, 8) + "]},\"properties\":{\"time\":\"" + isoTime(s.last_fix, 0) +
         "\",\"number\":1000,\"radius\":" + fixed(radius, 1) + ",\"radius_type\":\"gaussian\"},\"seageo\":{" +
         "\"target_id\":" + std::to_string(id) + ",\"latest_detection\":\"" + isoTime(s.last_fix, 3) +
         "\",\"detections\":" + std::to_string(s.detections) + ",\"cep95_m\":" + fixed(s.cep95_m, 1) +
         ",\"drift_east_mps\":" + fixed(s.vel_east_mps, 3) + ",\"drift_north_mps\":" + fixed(s.vel_north_mps, 3) +
         ",\"drift_sigma_east_mps\":" + fixed(sigma_ve, 3) + ",\"drift_sigma_north_mps\":" + fixed(sigma_vn, 3) +
         ",\"lost\":" + (tracks.lost(id) ? "true" : "false") + "}}";
    first = false;
  }
  return g + "\n]}\n";
}

void appendNmea(std::string& out, const TrackLog::Row& row) {
  {
    const TrackState& s = row.state;
    char number[4];
    std::snprintf(number, sizeof number, "%02d", static_cast<int>(((s.target_id % 100) + 100) % 100));
    const std::string name = "T" + std::to_string(s.target_id);
    const std::string time = nmeaTime(s.stamp);
    const char status = s.stamp - s.last_fix > kLostAfter_s ? 'L' : 'T';
    out += sentence(std::string("IITLL,") + number + "," + nmeaAngle(s.position.lat_deg, true) +
                    "," + nmeaAngle(s.position.lon_deg, false) + "," + name + "," + time + "," + status + ",");
    double distance_m, azimuth_deg, back_azimuth_deg;
    geodesicInverse(row.platform.lat_deg, row.platform.lon_deg, s.position.lat_deg, s.position.lon_deg, distance_m,
                  azimuth_deg, back_azimuth_deg);
    double bearing = std::fmod(azimuth_deg + 360.0, 360.0);
    if (bearing >= 359.95) bearing = 0.0;  // would print as 360.0
    out += sentence(std::string("IITTM,") + number + "," +
                    fixed(distance_m / kMetresPerNauticalMile, 3) + "," + fixed(bearing, 1) + ",T," +
                    fixed(s.speed() * kKnotsPerMps, 2) + "," + fixed(s.courseDeg(), 1) + ",T,,,N," + name + "," +
                    status + ",," + time + ",A");
  }
}

}  // namespace sea_target_geolocation
