#include "sea_target_geolocation/io/truth.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "row_parser.h"
#include "sea_target_geolocation/core/timeline.h"
#include "sea_target_geolocation/io/stream_csv.h"

namespace sea_target_geolocation {

using csv_rows::RowParser;
using csv_rows::writeFile;

void TruthTable::add(std::int64_t target_id, std::optional<double> stamp, const GeodeticPoint& point) {
  Target& target = targets_[target_id];
  target.track.push_back({stamp.value_or(0.0), point});
  if (!stamp) target.is_static = true;
}

void TruthTable::finish() {
  for (auto& [id, target] : targets_) {
    auto& track = target.track;
    std::stable_sort(track.begin(), track.end(), [](const Entry& a, const Entry& b) { return a.stamp < b.stamp; });
    // A static target's one point; a track's every point.
    const std::size_t n = target.is_static ? std::min<std::size_t>(1, track.size()) : track.size();
    target.points.clear();
    for (std::size_t k = 0; k < n; ++k) {
      const GeodeticPoint& p = track[k].point;
      target.points.push_back(geodeticEcefPoint(p.lat_deg, p.lon_deg, p.height_m));
    }
  }
}

std::vector<std::int64_t> TruthTable::targets() const {
  std::vector<std::int64_t> ids;
  for (const auto& [id, target] : targets_) ids.push_back(id);
  return ids;
}

bool TruthTable::isStatic(std::int64_t target_id) const {
  const auto it = targets_.find(target_id);
  return it != targets_.end() && it->second.is_static;
}

std::optional<TruthTable::Bracket> TruthTable::bracket(std::int64_t target_id, double stamp) const {
  const auto it = targets_.find(target_id);
  if (it == targets_.end() || it->second.track.empty()) return std::nullopt;
  const Target& target = it->second;
  const auto& track = target.track;
  if (target.is_static || track.size() == 1) return Bracket{&target, 0, 0.0, true};
  if (!(stamp >= track.front().stamp && stamp <= track.back().stamp)) return std::nullopt;  // (NaN too)
  // A simulated or logged track is sampled at a steady rate.
  const std::size_t n = track.size();
  const std::size_t upper = timeline::firstAfterSteady(track, stamp);
  if (upper == n) return Bracket{&target, n - 1, 0.0, true};
  const Entry& b = track[upper];
  const Entry& a = track[upper - 1];
  const double w = b.stamp > a.stamp ? (stamp - a.stamp) / (b.stamp - a.stamp) : 0.0;
  return Bracket{&target, upper, w, false};
}

GeodeticPoint TruthTable::pointOf(const Bracket& at) {
  const auto& track = at.target->track;
  if (at.single) return track[at.upper].point;
  const GeodeticPoint &a = track[at.upper - 1].point, &b = track[at.upper].point;
  GeodeticPoint p;
  p.lat_deg = a.lat_deg + at.w * (b.lat_deg - a.lat_deg);
  p.lon_deg = a.lon_deg + at.w * wrapDeg180(b.lon_deg - a.lon_deg);
  p.height_m = a.height_m + at.w * (b.height_m - a.height_m);
  return p;
}

std::optional<GeodeticPoint> TruthTable::at(std::int64_t target_id, double stamp) const {
  const auto b = bracket(target_id, stamp);
  if (!b) return std::nullopt;
  return pointOf(*b);
}

std::optional<GeodeticEcefPoint> TruthTable::ecefAt(std::int64_t target_id, double stamp) const {
  const auto b = bracket(target_id, stamp);
  if (!b) return std::nullopt;
  const GeodeticPoint p = pointOf(*b);
  const auto& ecef = b->target->points;
  if (ecef.empty()) return geodeticEcefPoint(p.lat_deg, p.lon_deg, p.height_m);  // no finish()
  if (b->single) return ecef[b->upper];
  // On the chord between the two track points (see the header for how far below them).
  const GeodeticEcefPoint &from = ecef[b->upper - 1], &to = ecef[b->upper];
  return GeodeticEcefPoint{p.lat_deg, p.lon_deg, p.height_m, from.ecef + b->w * (to.ecef - from.ecef),
                           (from.up + b->w * (to.up - from.up)).normalized()};
}

TruthTable readTruthCsv(const std::string& path) {
  CsvReader reader = CsvReader::open(path);
  using namespace csv_schema;
  const auto c = findColumns(reader, kTruth);
  const std::size_t c_id = *c[kTruthTarget], c_lat = *c[kTruthLat], c_lon = *c[kTruthLon], c_h = *c[kTruthHeight];
  const auto c_stamp = c[kTruthStamp];
  TruthTable truth;
  std::map<std::int64_t, std::size_t> first_line;  // without stamps, one row per target
  CsvRow row;
  while (reader.next(row)) {
    RowParser p(reader, row);
    std::int64_t id = 0;
    GeodeticPoint point;
    double stamp = 0.0;
    p.integer(c_id, id);
    p.number(c_lat, point.lat_deg);
    p.number(c_lon, point.lon_deg);
    p.number(c_h, point.height_m);
    if (c_stamp) p.stamp(*c_stamp, stamp);
    // Truth is the yardstick: a bad truth row is an error, not something to skip.
    if (!p.error().empty()) throw CsvError(reader.where(row) + ": " + p.error());
    if (!(std::abs(point.lat_deg) <= 90.0) || !std::isfinite(point.lon_deg) || !std::isfinite(point.height_m)) {
      throw CsvError(reader.where(row) + ": truth position is not a valid latitude/longitude/height");
    }
    if (!c_stamp && !first_line.emplace(id, row.line).second) {
      throw CsvError(reader.where(row) + ": a second row for target " + std::to_string(id) + " (first at line " +
                     std::to_string(first_line[id]) + ") and no 'stamp' column: a moving target needs stamps, a " +
                     "static one a single row");
    }
    truth.add(id, c_stamp ? std::optional<double>(stamp) : std::nullopt, point);
  }
  truth.finish();
  return truth;
}

std::optional<std::int64_t> TruthTable::objectOf(std::int64_t frame, std::int64_t detector_id) const {
  if (!names_detections_) return detector_id;
  const auto found = detections_.find({frame, detector_id});
  return found == detections_.end() ? std::nullopt : found->second;
}

void TruthTable::addDetection(std::int64_t frame, std::int64_t detector_id, std::optional<std::int64_t> object) {
  names_detections_ = true;
  detections_[{frame, detector_id}] = object;
}

void readTruthDetectionsCsv(const std::string& path, TruthTable& truth) {
  CsvReader reader = CsvReader::open(path);
  using namespace csv_schema;
  const auto c = findColumns(reader, kTruthDetections);
  std::set<std::pair<std::int64_t, std::int64_t>> seen;
  CsvRow row;
  while (reader.next(row)) {
    RowParser p(reader, row);
    std::int64_t frame = 0, id = 0, object = 0;
    p.integer(*c[kTdFrame], frame);
    p.integer(*c[kTdTarget], id);
    const bool clutter = row.fields[*c[kTdObject]].empty();
    if (!clutter) p.integer(*c[kTdObject], object);
    if (!p.error().empty()) throw CsvError(reader.where(row) + ": " + p.error());
    if (!seen.insert({frame, id}).second) {
      throw CsvError(reader.where(row) + ": frame " + std::to_string(frame) + " names detection " + std::to_string(id) +
                     " twice (a detector's ids are unique within an image)");
    }
    truth.addDetection(frame, id, clutter ? std::nullopt : std::optional<std::int64_t>(object));
  }
}

void writeTruthDetectionsCsv(const std::string& path, const std::vector<DetectionObject>& rows) {
  std::string text = csvHeader(csv_schema::kTruthDetections);
  for (const DetectionObject& r : rows) {
    text += std::to_string(r.frame) + ',' + std::to_string(r.detector_id) + ',' +
            (r.object ? std::to_string(*r.object) : std::string()) + '\n';
  }
  writeFile(path, text);
}

void writeTruthCsv(const std::string& path, const TruthTable& truth) {
  bool moving = false;
  for (auto id : truth.targets()) moving |= !truth.isStatic(id);
  using namespace csv_schema;
  std::string text = moving ? csvHeader(kTruth) : csvHeader(kTruth, {kTruthStamp});
  for (auto id : truth.targets()) {
    for (const auto& e : truth.track(id)) {
      if (moving) {
        appendStamp(text, e.stamp);
        text += ',';
      }
      text += std::to_string(id) + ',';
      appendFixed(text, e.point.lat_deg, kTruth[kTruthLat].decimals);
      text += ',';
      appendFixed(text, e.point.lon_deg, kTruth[kTruthLon].decimals);
      text += ',';
      appendFixed(text, e.point.height_m, kTruth[kTruthHeight].decimals);
      text += '\n';
    }
  }
  writeFile(path, text);
}

TruthError compareWithTruth(const Geolocation& estimate, const InsPose& platform, const GeodeticPoint& truth) {
  return compareWithTruth(estimate, geodeticEcefPoint(platform.lat_deg, platform.lon_deg, platform.height_m),
                          geodeticEcefPoint(truth.lat_deg, truth.lon_deg, truth.height_m));
}

TruthError compareWithTruth(const Geolocation& estimate, const GeodeticEcefPoint& platform,
                            const GeodeticEcefPoint& truth) {
  TruthError error;
  // The short-line geodesic (GeographicLib's to 1 µm, GeographicLib itself past
  // 100 km): a fifth of the cost of two Geodesic::Inverse.
  // The estimate's ECEF position and normal are the locator's own.
  error.error_m = geodesicDistance({estimate.lat_deg, estimate.lon_deg, estimate.height_m, estimate.ecef, estimate.up}, truth);
  const double range = geodesicDistance(platform, truth);
  error.rel_error = range > 0.0 ? error.error_m / range : 0.0;
  return error;
}

}  // namespace sea_target_geolocation
