#include "sea_target_geolocation/reporting/map_writer.h"

#include <algorithm>
#include <cmath>

#include "sea_target_geolocation/geometry/map_shapes.h"
#include "sea_target_geolocation/core/numbers.h"
#include "sea_target_geolocation/reporting/report.h"
#include "sea_target_geolocation/reporting/results_writer.h"
#include "sea_target_geolocation/geometry/rotations.h"
#include "sea_target_geolocation/io/stream_csv.h"
#include "sea_target_geolocation/core/thinning.h"
#include "sea_target_geolocation/io/truth.h"

namespace sea_target_geolocation {

namespace {

/// A point on the sea: no height, so KML's default altitude mode (clampToGround) holds.
std::string kmlCoordinate(double lon, double lat) { return fixed(lon, 9) + "," + fixed(lat, 9); }

std::string kmlLine(const std::vector<GeodeticPoint>& points) {
  std::string out;
  for (const auto& p : points) out += kmlCoordinate(p.lon_deg, p.lat_deg) + " ";
  return out;
}

/// "every 16th of 1037": how a thinned set was chosen, for its name.
std::string thinningNote(std::uint64_t every, std::uint64_t count) {
  if (every <= 1) return "all " + std::to_string(count);
  const std::uint64_t tens = every % 100;
  const char* suffix = tens >= 11 && tens <= 13 ? "th" : every % 10 == 1 ? "st" : every % 10 == 2 ? "nd" : every % 10 == 3 ? "rd" : "th";
  return "every " + std::to_string(every) + suffix + " of " + std::to_string(count);
}

}  // namespace

void MapWriter::add(const DetectionOutcome& o) {
  if (!o.result.ok()) return;
  const Geolocation& r = o.result;
  const std::int64_t id = o.record->detection.target_id;
  if (!last_target_ || last_id_ != id) {  // (as in ProcessReport::add, further ids pooled)
    auto found = targets_.find(id);
    if (found == targets_.end()) {
      found = targets_.emplace(targets_.size() < ProcessReport::kMaxTargets ? id : ProcessReport::kOtherTargets, Target()).first;
    }
    last_target_ = &found->second;
    last_id_ = id;
  }
  Target& t = *last_target_;
  if (t.count == 0) t.first_lon = r.lon_deg;
  t.lat_sum += r.lat_deg;
  t.lon_offset_sum += wrapDeg180(r.lon_deg - t.first_lon);
  t.cep95_sum += r.cep95_m;
  keepThinned(t.thinned, t.every, t.count, {r.lat_deg, r.lon_deg, o.record->detection.stamp}, max_thinned_);
  ++t.count;
  if (++located_ <= max_individual_) {
    t.individual.push_back({o.record->detection.stamp, r.lat_deg, r.lon_deg, r.cep95_m,
                            o.error ? std::optional<double>(o.error->error_m) : std::nullopt});
  } else if (located_ == max_individual_ + 1) {
    for (auto& [id, target] : targets_) std::vector<Estimate>().swap(target.individual);
  }
}

void MapWriter::addPlatformTrack(const std::vector<InsSample>& ins, const InsHeightModel& heights,
                                 const GeoidModel& egm96) {
  double last = -INFINITY;
  for (const auto& s : ins) {
    if (s.stamp - last < 1.0) continue;
    const double ellipsoidal = heights.ellipsoidal(s.pose.lat_deg, s.pose.lon_deg, s.pose.height_m);
    const double msl = ellipsoidal - egm96.undulation(s.pose.lat_deg, s.pose.lon_deg);
    if (!std::isfinite(msl)) continue;  // no geoid there: the track skips the sample
    last = s.stamp;
    track_.push_back({s.stamp, s.pose.lat_deg, s.pose.lon_deg, ellipsoidal, msl});
  }
}

void MapWriter::addTruth(const TruthTable& truth) {
  for (auto id : truth.targets()) {
    double last = -INFINITY;
    for (const auto& e : truth.track(id)) {
      if (e.stamp - last < 1.0 && !truth.isStatic(id)) continue;
      last = e.stamp;
      truth_[id].push_back(e.point);
    }
  }
}

void MapWriter::addTracks(const TrackLog& tracks) {
  for (const auto& [id, state] : tracks.latest()) tracks_[id].latest = state;
  for (const auto& [id, points] : tracks.points()) tracks_[id].points = points;
}

namespace {

void appendCoordinate(std::string& out, double lon, double lat) {
  out += '[';
  appendFixed(out, lon, 9);
  out += ',';
  appendFixed(out, lat, 9);
  out += ']';
}

}  // namespace

MapWriter::Mean MapWriter::meanOf(const MapWriter::Target& t) {
  const auto n = static_cast<double>(t.count);
  return {t.lat_sum / n, wrapDeg180(t.first_lon + t.lon_offset_sum / n), t.cep95_sum / n};
}

std::size_t MapWriter::expectedGeojsonBytes() const {
  std::size_t points = track_.size();
  for (const auto& [id, list] : truth_) points += list.size();
  for (const auto& [id, target] : targets_) points += target.thinned.size() + 4 * target.individual.size();
  return 32 * points + 4096 * (targets_.size() + truth_.size() + 1);
}

namespace {

/// A list of [lon,lat] from elements that get(element) turns into (lat, lon).
template <class List, class Get>
void appendCoordinates(std::string& j, const List& list, Get get) {
  j += '[';
  bool first_point = true;
  for (const auto& element : list) {
    if (!first_point) j += ',';
    first_point = false;
    const auto [lat, lon] = get(element);
    appendCoordinate(j, lon, lat);
  }
  j += ']';
}

std::pair<double, double> latLonOf(const GeodeticPoint& p) { return {p.lat_deg, p.lon_deg}; }

}  // namespace

std::string MapWriter::geojson() const {
  std::string j;
  j.reserve(expectedGeojsonBytes());  // written in place: the estimates are most of its megabytes
  j += "{\"type\":\"FeatureCollection\",\"features\":[\n";
  bool first = true;
  auto begin_feature = [&](const char* geometry_type) {
    j += first ? "" : ",\n";
    first = false;
    j += "{\"type\":\"Feature\",\"geometry\":{\"type\":\"";
    j += geometry_type;
    j += "\",\"coordinates\":";
  };
  auto end_feature = [&](const std::string& properties) {
    j += "},\"properties\":{";
    j += properties;
    j += "}}";
  };
  appendPlatformGeojson(begin_feature, end_feature, j);
  appendTruthGeojson(begin_feature, end_feature, j);
  appendTargetsGeojson(begin_feature, end_feature, j);
  appendTracksGeojson(begin_feature, end_feature, j);
  j += "\n]}\n";
  return j;
}

void MapWriter::appendTruthGeojson(const std::function<void(const char*)>& begin_feature,
                                   const std::function<void(const std::string&)>& end_feature, std::string& j) const {
  for (const auto& [id, points] : truth_) {
    if (points.size() == 1) {
      begin_feature("Point");
      appendCoordinate(j, points[0].lon_deg, points[0].lat_deg);
      end_feature("\"kind\":\"truth\",\"target_id\":" + std::to_string(id) + ",\"name\":\"truth " + std::to_string(id) +
                  "\",\"marker-color\":\"#00a000\",\"marker-symbol\":\"cross\"");
    } else {
      begin_feature("LineString");
      appendCoordinates(j, points, latLonOf);
      end_feature("\"kind\":\"truth_track\",\"target_id\":" + std::to_string(id) + ",\"name\":\"truth track " +
                  std::to_string(id) + "\",\"stroke\":\"#00a000\"");
    }
  }
}

void MapWriter::appendTargetsGeojson(const std::function<void(const char*)>& begin_feature,
                                     const std::function<void(const std::string&)>& end_feature,
                                     std::string& j) const {
  for (const auto& [id, target] : targets_) {
    if (id == ProcessReport::kOtherTargets) continue;  // (ids beyond the first kMaxTargets: not drawn)
    // Each estimate once: individual points when the run is short, else the thinned set.
    if (!individual()) {
      begin_feature("MultiPoint");
      appendCoordinates(j, target.thinned, [](const std::array<double, 3>& p) { return std::pair(p[0], p[1]); });
      end_feature("\"kind\":\"estimates\",\"target_id\":" + std::to_string(id) + ",\"count\":" +
                  std::to_string(target.count) + ",\"every\":" + std::to_string(target.every) + ",\"name\":\"target " +
                  std::to_string(id) + " estimates (" + thinningNote(target.every, target.count) + ")\"");
    }
    const Mean m = meanOf(target);
    begin_feature("Polygon");
    j += '[';
    appendCoordinates(j, circleAround({m.lat, m.lon, 0.0}, m.cep95), latLonOf);
    j += ']';
    end_feature("\"kind\":\"mean_estimate_cep95\",\"target_id\":" + std::to_string(id) + ",\"cep95_m\":" + fixed(m.cep95, 2) +
                ",\"name\":\"target " + std::to_string(id) + " mean estimate, mean CEP95 circle\"");
    if (!individual()) continue;
    for (const auto& e : target.individual) {
      std::string props = "\"kind\":\"estimate\",\"target_id\":" + std::to_string(id) + ",\"time\":\"" +
                          isoTime(e.stamp, 3) + "\",\"stamp\":";
      appendStamp(props, e.stamp);
      props += ",\"cep95_m\":" + fixed(e.cep95, 3);
      if (e.error) props += ",\"error_m\":" + fixed(*e.error, 3);
      begin_feature("Point");
      appendCoordinate(j, e.lon, e.lat);
      end_feature(props);
    }
  }
}

void MapWriter::appendPlatformGeojson(const std::function<void(const char*)>& begin_feature,
                                      const std::function<void(const std::string&)>& end_feature, std::string& j) const {
  if (!track_.empty()) {
    // RFC 7946 §4: a third coordinate is the height above the WGS-84 ellipsoid.
    begin_feature("LineString");
    j += '[';
    for (std::size_t i = 0; i < track_.size(); ++i) {
      if (i) j += ',';
      j += '[';
      appendFixed(j, track_[i][2], 9);
      j += ',';
      appendFixed(j, track_[i][1], 9);
      j += ',';
      appendFixed(j, track_[i][3], 2);
      j += ']';
    }
    j += ']';
    end_feature("\"kind\":\"platform_track\",\"name\":\"platform track (1 s)\",\"start_time\":\"" +
                isoTime(track_.front()[0], 1) + "\",\"end_time\":\"" + isoTime(track_.back()[0], 1) +
                "\",\"stroke\":\"#808080\"");
  }
}

void MapWriter::appendTracksGeojson(const std::function<void(const char*)>& begin_feature,
                                    const std::function<void(const std::string&)>& end_feature, std::string& j) const {
  auto line = [&](const std::vector<GeodeticPoint>& points) {
    j += '[';
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (i) j += ',';
      appendCoordinate(j, points[i].lon_deg, points[i].lat_deg);
    }
    j += ']';
  };
  for (const auto& [id, track] : tracks_) {
    const std::string target = "\"target_id\":" + std::to_string(id);
    if (!track.points.empty()) {
      begin_feature("LineString");
      j += '[';
      std::string times = "[";
      for (std::size_t i = 0; i < track.points.size(); ++i) {
        if (i) j += ',', times += ',';
        appendCoordinate(j, track.points[i][2], track.points[i][1]);
        times += '"' + isoTime(track.points[i][0], 1) + '"';
      }
      j += ']';
      end_feature("\"kind\":\"track\"," + target + ",\"coordTimes\":" + times + "]");
    }
    const TrackState& s = track.latest;
    begin_feature("Point");
    appendCoordinate(j, s.position.lon_deg, s.position.lat_deg);
    end_feature("\"kind\":\"track_latest\"," + target + ",\"time\":\"" + isoTime(s.last_fix, 1) +
                "\",\"speed_mps\":" + fixed(s.speed(), 3) + ",\"course_deg\":" + fixed(s.courseDeg(), 1) +
                ",\"cep95_m\":" + fixed(s.cep95_m, 2) + ",\"detections\":" + std::to_string(s.detections));
    begin_feature("Polygon");
    j += '[';
    line(errorEllipse95(s.position, s.sigmaEast(), s.sigmaNorth(), s.correlationEastNorth()));
    j += ']';
    end_feature("\"kind\":\"track_latest_ellipse95\"," + target);
    begin_feature("LineString");
    line(driftArrow(s.position, s.vel_east_mps, s.vel_north_mps, kDriftArrow_s));
    end_feature("\"kind\":\"drift_arrow\"," + target + ",\"horizon_s\":" + fixed(kDriftArrow_s, 0));
  }
}

std::string MapWriter::kml() const {
  std::string k =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<kml xmlns=\"http://www.opengis.net/kml/2.2\" xmlns:gx=\"http://www.google.com/kml/ext/2.2\"><Document>\n"
      "<name>sea_target_geolocation results</name>\n"
      "<Style id=\"track\"><LineStyle><color>ff00ffff</color><width>2</width></LineStyle></Style>\n"
      "<Style id=\"truth\"><IconStyle><color>ff00a000</color><Icon><href>http://maps.google.com/mapfiles/kml/shapes/cross-hairs.png</href></Icon></IconStyle></Style>\n"
      "<Style id=\"truth_track\"><LineStyle><color>ff00a000</color><width>2</width></LineStyle></Style>\n"
      "<Style id=\"estimate\"><IconStyle><color>ff0000ff</color><scale>0.5</scale></IconStyle></Style>\n"
      "<Style id=\"trk\"><LineStyle><color>ff000000</color><width>2</width></LineStyle></Style>\n"
      "<Style id=\"latest\"><IconStyle><color>ff000000</color></IconStyle></Style>\n"
      "<Style id=\"cep\"><LineStyle><color>ff0000ff</color></LineStyle><PolyStyle><color>400000ff</color></PolyStyle></Style>\n";
  if (!track_.empty()) {
    // KML's `absolute` is above mean sea level (EGM96 in Google Earth): the heights are MSL.
    k += "<Placemark><name>platform track (1 s, heights above mean sea level)</name><TimeSpan><begin>" +
         isoTime(track_.front()[0], 1) + "</begin><end>" + isoTime(track_.back()[0], 1) +
         "</end></TimeSpan><styleUrl>#track</styleUrl><LineString><altitudeMode>absolute</altitudeMode><coordinates>";
    for (const auto& p : track_) k += kmlCoordinate(p[2], p[1]) + "," + fixed(p[4], 2) + " ";
    k += "</coordinates></LineString></Placemark>\n";
  }
  for (const auto& [id, target] : targets_) {
    if (id == ProcessReport::kOtherTargets) continue;
    k += "<Folder><name>target " + std::to_string(id) + "</name>\n";
    const auto truth = truth_.find(id);
    if (truth != truth_.end()) {
      if (truth->second.size() == 1) {
        k += "<Placemark><name>truth " + std::to_string(id) + "</name><styleUrl>#truth</styleUrl><Point><coordinates>" +
             kmlCoordinate(truth->second[0].lon_deg, truth->second[0].lat_deg) + "</coordinates></Point></Placemark>\n";
      } else {
        k += "<Placemark><name>truth track " + std::to_string(id) +
             "</name><styleUrl>#truth_track</styleUrl><LineString><coordinates>" + kmlLine(truth->second);
        k += "</coordinates></LineString></Placemark>\n";
      }
    }
    appendEstimatesKml(target, k);
    appendTrackKml(id, k);
    k += "</Folder>\n";
  }
  k += "</Document></kml>\n";
  return k;
}

void MapWriter::appendEstimatesKml(const Target& target, std::string& k) const {
  const Mean m = meanOf(target);
  k += "<Placemark><name>mean estimate, 95 % circle " + fixed(m.cep95, 1) +
       " m</name><styleUrl>#cep</styleUrl><Polygon><outerBoundaryIs><LinearRing><coordinates>" +
       kmlLine(circleAround({m.lat, m.lon, 0.0}, m.cep95));
  k += "</coordinates></LinearRing></outerBoundaryIs></Polygon></Placemark>\n";
  if (individual()) {
    for (const auto& e : target.individual) {
      k += "<Placemark><TimeStamp><when>" + isoTime(e.stamp, 3) +
           "</when></TimeStamp><styleUrl>#estimate</styleUrl><description>stamp ";
      appendStamp(k, e.stamp);
      k += ", CEP95 " + fixed(e.cep95, 1) + " m" + (e.error ? ", error " + fixed(*e.error, 2) + " m" : "") +
           "</description><Point><coordinates>" + kmlCoordinate(e.lon, e.lat) + "</coordinates></Point></Placemark>\n";
    }
  } else {
    // A tenth of the GeoJSON's points: Google Earth is slow with many placemarks.
    const std::size_t step = std::max<std::size_t>(1, (target.thinned.size() * 10 + max_thinned_ - 1) / max_thinned_);
    k += "<Placemark><name>estimates (" + thinningNote(target.every * step, target.count) +
         ")</name><styleUrl>#estimate</styleUrl><MultiGeometry>";
    for (std::size_t i = 0; i < target.thinned.size(); i += step) {
      const auto& [lat, lon, stamp] = target.thinned[i];
      k += "<Point><coordinates>" + kmlCoordinate(lon, lat) + "</coordinates></Point>";
    }
    k += "</MultiGeometry></Placemark>\n";
  }
}

void MapWriter::appendTrackKml(std::int64_t id, std::string& k) const {
  const auto found = tracks_.find(id);
  if (found == tracks_.end()) return;
  const TrackLine& track = found->second;
  const TrackState& s = track.latest;
  const std::string name = std::to_string(id);
  if (!track.points.empty()) {
    // gx:Track: Google Earth's time slider plays it.
    k += "<Placemark><name>track " + name + "</name><styleUrl>#trk</styleUrl><gx:Track><altitudeMode>clampToGround</altitudeMode>";
    for (const auto& p : track.points) k += "<when>" + isoTime(p[0], 1) + "</when>";
    for (const auto& p : track.points) k += "<gx:coord>" + fixed(p[2], 9) + " " + fixed(p[1], 9) + " 0</gx:coord>";
    k += "</gx:Track></Placemark>\n";
  }
  const std::string when = "<TimeStamp><when>" + isoTime(s.last_fix, 1) + "</when></TimeStamp>";
  k += "<Placemark><name>target " + name + " latest</name>" + when + "<styleUrl>#latest</styleUrl><description>" +
       degreesDecimalMinutes(s.position.lat_deg, true) + " " + degreesDecimalMinutes(s.position.lon_deg, false) +
       ", drift " + fixed(s.speed(), 2) + " m/s toward " + fixed(s.courseDeg(), 0) + "°, CEP95 " + fixed(s.cep95_m, 1) +
       " m</description><Point><coordinates>" + kmlCoordinate(s.position.lon_deg, s.position.lat_deg) +
       "</coordinates></Point></Placemark>\n";
  k += "<Placemark><name>target " + name + " 95 % ellipse</name>" + when +
       "<styleUrl>#cep</styleUrl><Polygon><outerBoundaryIs><LinearRing><coordinates>" +
       kmlLine(errorEllipse95(s.position, s.sigmaEast(), s.sigmaNorth(), s.correlationEastNorth())) +
       "</coordinates></LinearRing></outerBoundaryIs></Polygon></Placemark>\n";
  k += "<Placemark><name>target " + name + " drift in " + fixed(kDriftArrow_s / 60.0, 0) + " min</name>" + when +
       "<styleUrl>#trk</styleUrl><LineString><coordinates>" +
       kmlLine(driftArrow(s.position, s.vel_east_mps, s.vel_north_mps, kDriftArrow_s)) +
       "</coordinates></LineString></Placemark>\n";
}

}  // namespace sea_target_geolocation
