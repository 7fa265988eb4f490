#include "sea_target_geolocation/reporting/track_exports.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string_view>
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

/// Appends ddmm.mmmm,N or dddmm.mmmm,E.
void appendNmeaAngle(std::string& out, double deg, bool latitude) {
  const DegreesMinutes dm = degreesMinutes(deg, latitude, 4);
  char text[40];
  char* p = text;
  // (|latitude| ≤ 90 and |longitude| ≤ 180: two and three digits hold them)
  const int degrees = dm.degrees;
  if (!latitude) *p++ = static_cast<char>('0' + degrees / 100 % 10);
  *p++ = static_cast<char>('0' + degrees / 10 % 10);
  *p++ = static_cast<char>('0' + degrees % 10);
  if (dm.minutes < 10.0) *p++ = '0';  // mm.mmmm: two digits of minutes
  p = writeFixed(p, dm.minutes, 4);
  *p++ = ',';
  *p++ = dm.hemisphere;
  out.append(text, static_cast<std::size_t>(p - text));
}

/// Appends hhmmss.ss (UTC): the time of day of the ISO form, without its colons.
void appendNmeaTime(std::string& out, double stamp) {
  const std::string iso = isoTime(stamp, 2);  // YYYY-MM-DDTHH:MM:SS.ssZ
  out.append(iso, 11, 2).append(iso, 14, 2).append(iso, 17, 5);
}

/// Appends "$" + the body that @p body_of appends + "*" + its checksum + CR LF.
template <typename Body>
void appendSentence(std::string& out, Body&& body_of) {
  out += '$';
  const std::size_t start = out.size();
  body_of();
  const unsigned sum = nmeaChecksum(std::string_view(out).substr(start));
  static constexpr char kHex[] = "0123456789ABCDEF";
  const char tail[] = {'*', kHex[(sum >> 4) & 0xF], kHex[sum & 0xF], '\r', '\n'};
  out.append(tail, sizeof tail);
}

}  // namespace

unsigned nmeaChecksum(std::string_view body) {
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
  const TrackState& s = row.state;
  const int number = static_cast<int>(((s.target_id % 100) + 100) % 100);
  const char digits[] = {static_cast<char>('0' + number / 10), static_cast<char>('0' + number % 10)};
  const char status = s.stamp - s.last_fix > kLostAfter_s ? 'L' : 'T';
  const auto appendName = [&out, &s] { (out += 'T') += std::to_string(s.target_id); };
  std::string time;
  appendNmeaTime(time, s.stamp);
  appendSentence(out, [&] {
    out.append("IITLL,").append(digits, 2) += ',';
    appendNmeaAngle(out, s.position.lat_deg, true);
    out += ',';
    appendNmeaAngle(out, s.position.lon_deg, false);
    out += ',';
    appendName();
    ((out += ',') += time) += ',';
    (out += status) += ',';
  });
  double distance_m, azimuth_deg, back_azimuth_deg;
  geodesicInverse(row.platform.lat_deg, row.platform.lon_deg, s.position.lat_deg, s.position.lon_deg, distance_m,
                  azimuth_deg, back_azimuth_deg);
  double bearing = std::fmod(azimuth_deg + 360.0, 360.0);
  if (bearing >= 359.95) bearing = 0.0;  // would print as 360.0
  appendSentence(out, [&] {
    out.append("IITTM,").append(digits, 2) += ',';
    appendFixed(out, distance_m / kMetresPerNauticalMile, 3);
    out += ',';
    appendFixed(out, bearing, 1);
    out += ",T,";
    appendFixed(out, s.speed() * kKnotsPerMps, 2);
    out += ',';
    appendFixed(out, s.courseDeg(), 1);
    out += ",T,,,N,";
    appendName();
    ((out += ',') += status) += ",,";
    (out += time) += ",A";
  });
}

}  // namespace sea_target_geolocation
