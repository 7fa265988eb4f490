#include "sea_target_geolocation/io/landmarks.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "row_parser.h"
#include "sea_target_geolocation/io/csv.h"
#include "sea_target_geolocation/io/csv_schema.h"

namespace sea_target_geolocation {

namespace {

/// One landmark per id in @p by_id, its fixes in time order; a second fix without a
/// stamp is an error (@p where names the first line of each).
std::vector<FlightLandmark> finished(std::map<std::string, FlightLandmark>& by_id, const std::string& origin) {
  std::vector<FlightLandmark> out;
  for (auto& [id, l] : by_id) {
    const bool stamped = std::all_of(l.fixes.begin(), l.fixes.end(), [](const auto& f) { return f.stamp.has_value(); });
    if (l.fixes.size() > 1 && !stamped) {
      throw CsvError(origin + ": landmark " + id + " has " + std::to_string(l.fixes.size()) +
                     " rows and not every one a stamp: a moving landmark needs a stamp in each row, a still one one row");
    }
    std::stable_sort(l.fixes.begin(), l.fixes.end(), [](const auto& a, const auto& b) { return *a.stamp < *b.stamp; });
    out.push_back(l);
  }
  return out;
}

}  // namespace

std::vector<FlightLandmark> readLandmarksCsv(const std::string& path) {
  CsvReader reader = CsvReader::open(path);
  using namespace csv_schema;
  const auto c = findColumns(reader, kLandmarks);
  std::map<std::string, FlightLandmark> by_id;
  CsvRow row;
  while (reader.next(row)) {
    csv_rows::RowParser p(reader, row);
    std::int64_t id = 0, target = 0;
    FlightLandmark::Fix fix;
    double stamp = 0.0;
    p.integer(*c[kLmId], id);
    p.number(*c[kLmLat], fix.lat_deg);
    p.number(*c[kLmLon], fix.lon_deg);
    p.number(*c[kLmHeight], fix.height_m);
    const bool has_stamp = c[kLmStamp] && !row.fields[*c[kLmStamp]].empty();
    const bool has_target = c[kLmTarget] && !row.fields[*c[kLmTarget]].empty();
    if (has_stamp) p.stamp(*c[kLmStamp], stamp);
    if (has_target) p.integer(*c[kLmTarget], target);
    if (!p.error().empty()) throw CsvError(reader.where(row) + ": " + p.error());
    if (!(std::abs(fix.lat_deg) <= 90.0) || !(std::abs(fix.lon_deg) <= 360.0) || !(std::abs(fix.height_m) <= 10000.0)) {
      throw CsvError(reader.where(row) + ": not a position on Earth (latitude within ±90°, longitude ±360°, "
                                         "height ±10 km)");
    }
    if (has_stamp) fix.stamp = stamp;
    FlightLandmark& l = by_id[std::to_string(id)];
    l.id = std::to_string(id);
    if (has_target) {
      if (l.target_id && *l.target_id != target) {
        throw CsvError(reader.where(row) + ": landmark " + l.id + " names two targets (" + std::to_string(*l.target_id) +
                       " and " + std::to_string(target) + ")");
      }
      l.target_id = target;
    }
    l.fixes.push_back(fix);
  }
  return finished(by_id, reader.origin());
}

std::vector<FlightLandmark> landmarksFromTruthCsv(const std::string& path) {
  CsvReader reader = CsvReader::open(path);
  using namespace csv_schema;
  const auto c = findColumns(reader, kTruth);
  std::map<std::string, FlightLandmark> by_id;
  CsvRow row;
  while (reader.next(row)) {
    csv_rows::RowParser p(reader, row);
    std::int64_t id = 0;
    FlightLandmark::Fix fix;
    double stamp = 0.0;
    p.integer(*c[kTruthTarget], id);
    p.number(*c[kTruthLat], fix.lat_deg);
    p.number(*c[kTruthLon], fix.lon_deg);
    p.number(*c[kTruthHeight], fix.height_m);
    if (c[kTruthStamp]) p.stamp(*c[kTruthStamp], stamp);
    if (!p.error().empty()) throw CsvError(reader.where(row) + ": " + p.error());
    if (!(std::abs(fix.lat_deg) <= 90.0) || !std::isfinite(fix.lon_deg) || !std::isfinite(fix.height_m)) {
      throw CsvError(reader.where(row) + ": truth position is not a valid latitude/longitude/height");
    }
    if (c[kTruthStamp]) fix.stamp = stamp;
    FlightLandmark& l = by_id["truth " + std::to_string(id)];
    l.id = "truth " + std::to_string(id);
    l.target_id = id;
    l.fixes.push_back(fix);
  }
  return finished(by_id, reader.origin());
}

}  // namespace sea_target_geolocation
