#include "sea_target_geolocation/io/observations.h"

#include "sea_target_geolocation/core/numbers.h"
#include "sea_target_geolocation/core/text.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <string_view>

namespace sea_target_geolocation {

ObservationColumns observationColumns(const CsvReader& table, bool require_truth) {
  using namespace csv_schema;
  const auto at = findColumns(table, kObservations);
  ObservationColumns c;
  c.id = *at[kObsId];
  c.lat = *at[kObsLat];
  c.lon = *at[kObsLon];
  c.height = *at[kObsHeight];
  c.heading = *at[kObsHeading];
  c.pitch = *at[kObsPitch];
  c.roll = *at[kObsRoll];
  c.pan = *at[kObsPan];
  c.tilt = *at[kObsTilt];
  c.focal = *at[kObsFocal];
  c.u = *at[kObsU];
  c.v = *at[kObsV];
  c.surface = at[kObsSurface];
  c.pod_roll = at[kObsPodRoll];
  c.range = at[kObsRange];
  if (require_truth) {
    c.truth_lat = table.requireColumn(kObservations[kObsTruthLat].name);
    c.truth_lon = table.requireColumn(kObservations[kObsTruthLon].name);
    c.truth_height = table.requireColumn(kObservations[kObsTruthHeight].name);
  } else {
    c.truth_lat = at[kObsTruthLat];
    c.truth_lon = at[kObsTruthLon];
    c.truth_height = at[kObsTruthHeight];
    if (c.truth_lat.has_value() != c.truth_lon.has_value() || c.truth_lat.has_value() != c.truth_height.has_value()) {
      throw CsvError(table.origin() + ": truth needs all three columns truth_lat_deg, truth_lon_deg, truth_height_m");
    }
  }
  return c;
}

namespace {

/// The row's line and id, or why the row cannot be read at all (the record's parse_error).
bool rowUsable(const CsvReader& table, const ObservationColumns& c, const CsvRow& row, ObservationRecord& record) {
  record.line = row.line;
  if (row.error) {
    record.parse_error = row.error;
    return false;
  }
  if (c.id < row.fields.size()) {
    record.id = std::string(printableField(row.fields[c.id]));
    if (record.id.empty() && !row.fields[c.id].empty()) {
      record.parse_error = "column 'id': not printable text of at most 64 bytes";
      return false;
    }
  }
  if (!table.complete(row)) {
    record.parse_error = "expected " + std::to_string(table.header().size()) + " fields, found " +
                         std::to_string(row.fields.size());
    return false;
  }
  return true;
}

}  // namespace

ObservationRecord parseObservation(const CsvReader& table, const ObservationColumns& c, const CsvRow& row) {
  ObservationRecord record;
  if (!rowUsable(table, c, row, record)) return record;
  auto number = [&](std::size_t column, double& into) {
    if (!record.parse_error.empty()) return;
    const auto value = parseNumber(row.fields[column]);
    if (!value) {
      record.parse_error = "column '" + table.header()[column] + "': not a number: " +
                           quotedForMessage(row.fields[column]);
      return;
    }
    into = *value;
  };
  Observation& o = record.observation;
  number(c.lat, o.ins.lat_deg);
  number(c.lon, o.ins.lon_deg);
  number(c.height, o.ins.height_m);
  number(c.heading, o.ins.heading_deg);
  number(c.pitch, o.ins.pitch_deg);
  number(c.roll, o.ins.roll_deg);
  number(c.pan, o.pod.pan_deg);
  number(c.tilt, o.pod.tilt_deg);
  number(c.focal, o.pod.focal_mm);
  if (c.pod_roll) number(*c.pod_roll, o.pod.roll_deg);
  number(c.u, o.pixel.u);
  number(c.v, o.pixel.v);
  // An empty surface_height_m means "use the surface model" for that row.
  if (c.surface && !row.fields[*c.surface].empty()) {
    double surface = 0.0;
    number(*c.surface, surface);
    o.surface_height_m = surface;
  }
  // An empty range_m: the pod did not range this observation.
  if (c.range && !row.fields[*c.range].empty()) {
    double range = 0.0;
    number(*c.range, range);
    o.range_m = range;
  }
  const bool truth_blank = c.hasTruth() && row.fields[*c.truth_lat].empty() && row.fields[*c.truth_lon].empty() &&
                           row.fields[*c.truth_height].empty();
  if (c.hasTruth() && !truth_blank) {  // all three blank: no truth for this row
    GeodeticPoint truth;
    number(*c.truth_lat, truth.lat_deg);
    number(*c.truth_lon, truth.lon_deg);
    number(*c.truth_height, truth.height_m);
    const bool valid = std::abs(truth.lat_deg) <= 90.0 && std::isfinite(truth.lon_deg) && std::isfinite(truth.height_m);
    if (record.parse_error.empty() && !valid) record.parse_error = "truth position is not a valid latitude/longitude/height";
    record.truth = truth;
  }
  return record;
}

std::vector<ObservationRecord> readObservations(CsvReader& reader, bool require_truth) {
  const ObservationColumns columns = observationColumns(reader, require_truth);
  std::vector<ObservationRecord> records;
  CsvRow row;
  while (reader.next(row)) records.push_back(parseObservation(reader, columns, row));
  return records;
}

}  // namespace sea_target_geolocation
