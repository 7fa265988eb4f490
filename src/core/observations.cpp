#include "sea_target_geolocation/observations.h"

#include "sea_target_geolocation/numbers.h"
#include "sea_target_geolocation/text.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <string_view>

namespace sea_target_geolocation {

ObservationColumns observationColumns(const CsvReader& table, bool require_truth) {
  ObservationColumns c;
  c.id = table.requireColumn("id");
  c.lat = table.requireColumn("ins_lat_deg");
  c.lon = table.requireColumn("ins_lon_deg");
  c.height = table.requireColumn("ins_height_m");
  c.heading = table.requireColumn("heading_deg");
  c.pitch = table.requireColumn("pitch_deg");
  c.roll = table.requireColumn("roll_deg");
  c.pan = table.requireColumn("pan_deg");
  c.tilt = table.requireColumn("tilt_deg");
  c.focal = table.requireColumn("focal_mm");
  c.u = table.requireColumn("u_px");
  c.v = table.requireColumn("v_px");
  c.surface = table.column("surface_height_m");
  if (require_truth) {
    c.truth_lat = table.requireColumn("truth_lat_deg");
    c.truth_lon = table.requireColumn("truth_lon_deg");
    c.truth_height = table.requireColumn("truth_height_m");
  } else {
    c.truth_lat = table.column("truth_lat_deg");
    c.truth_lon = table.column("truth_lon_deg");
    c.truth_height = table.column("truth_height_m");
    if (c.truth_lat.has_value() != c.truth_lon.has_value() || c.truth_lat.has_value() != c.truth_height.has_value()) {
      throw CsvError(table.origin() + ": truth needs all three columns truth_lat_deg, truth_lon_deg, truth_height_m");
    }
  }
  return c;
}

ObservationRecord parseObservation(const CsvReader& table, const ObservationColumns& c, const CsvRow& row) {
  ObservationRecord record;
  record.line = row.line;
  if (row.error) {
    record.parse_error = row.error;
    return record;
  }
  if (c.id < row.fields.size()) {
    record.id = std::string(printableField(row.fields[c.id]));
    if (record.id.empty() && !row.fields[c.id].empty()) {
      record.parse_error = "column 'id': not printable text of at most 64 bytes";
      return record;
    }
  }
  if (!table.complete(row)) {
    record.parse_error = "expected " + std::to_string(table.header().size()) + " fields, found " +
                         std::to_string(row.fields.size());
    return record;
  }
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
  number(c.u, o.pixel.u);
  number(c.v, o.pixel.v);
  // An empty surface_height_m means "use the surface model" for that row.
  if (c.surface && !row.fields[*c.surface].empty()) {
    double surface = 0.0;
    number(*c.surface, surface);
    o.surface_height_m = surface;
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

TruthError compareWithTruth(const Geolocation& estimate, const InsPose& platform, const GeodeticPoint& truth) {
  TruthError error;
  // The short-line geodesic (GeographicLib's to 1 µm, GeographicLib itself past
  // 100 km): a fifth of the cost of two Geodesic::Inverse.
  const GeodeticEcefPoint target = geodeticEcefPoint(truth.lat_deg, truth.lon_deg, truth.height_m);
  error.error_m = geodesicDistance(geodeticEcefPoint(estimate.lat_deg, estimate.lon_deg, estimate.height_m), target);
  const double range = geodesicDistance(geodeticEcefPoint(platform.lat_deg, platform.lon_deg, platform.height_m), target);
  error.rel_error = range > 0.0 ? error.error_m / range : 0.0;
  return error;
}

void appendJsonString(std::string& out, std::string_view text) {
  out.push_back('"');
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (c < 0x20) {
          static const char* hex = "0123456789abcdef";
          out += "\\u00";
          out.push_back(hex[c >> 4]);
          out.push_back(hex[c & 15]);
        } else {
          out.push_back(ch);
        }
    }
  }
  out.push_back('"');
}

ResultWriter::ResultWriter(std::ostream& out, OutputFormat format, std::vector<std::string> key_columns,
                           bool with_truth)
    : out_(out), format_(format), key_columns_(std::move(key_columns)), with_truth_(with_truth) {
  if (format_ == OutputFormat::Csv) {
    for (const auto& key : key_columns_) buffer_ += key + ",";
    buffer_ += "u_px,v_px,status,lat_deg,lon_deg,height_m,slant_range_m,ground_range_m,sigma_east_m,sigma_north_m,cep95_m";
    if (with_truth_) buffer_ += ",error_m,rel_error";
    buffer_ += "\n";
  }
}

ResultWriter::~ResultWriter() { flush(); }

void ResultWriter::flush() {
  out_.write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
  out_.flush();
  buffer_.clear();
}

namespace {

struct Field {
  const char* name;
  double value;
  int decimals;
};

}  // namespace

void ResultWriter::write(std::initializer_list<std::string_view> keys, const Pixel& pixel, const Geolocation& r,
                         const std::optional<TruthError>& truth_error) {
  const bool ok = r.ok();
  const bool with_error = ok && truth_error.has_value();
  // Decimals: 1e-9° ≈ 0.1 mm; metres to 0.1 mm; relative error to 1e-8.
  const Field fields[] = {
      {"lat_deg", r.lat_deg, 9},        {"lon_deg", r.lon_deg, 9},
      {"height_m", r.height_m, 4},      {"slant_range_m", r.slant_range_m, 4},
      {"ground_range_m", r.ground_range_m, 4}, {"sigma_east_m", r.sigma_east_m, 4},
      {"sigma_north_m", r.sigma_north_m, 4},   {"cep95_m", r.cep95_m, 4},
  };
  if (format_ == OutputFormat::Csv) {
    for (const auto& key : keys) {
      buffer_.append(key);
      buffer_.push_back(',');
    }
    // The numbers go into one row on the stack, appended at once: room for each field
    // at its widest, the status and the separators.
    char row[(2 + std::size(fields) + 2) * (kFixedChars + 1) + 32];
    char* p = row;
    if (std::isfinite(pixel.u)) p = writeFixed(p, pixel.u, 3);
    *p++ = ',';
    if (std::isfinite(pixel.v)) p = writeFixed(p, pixel.v, 3);
    *p++ = ',';
    const std::string_view status = statusName(r.status);
    p = std::copy(status.begin(), status.end(), p);
    for (const Field& f : fields) {
      *p++ = ',';
      if (ok && std::isfinite(f.value)) p = writeFixed(p, f.value, f.decimals);
    }
    if (with_truth_) {
      *p++ = ',';
      if (with_error) p = writeFixed(p, truth_error->error_m, 4);
      *p++ = ',';
      if (with_error) p = writeFixed(p, truth_error->rel_error, 8);
    }
    *p++ = '\n';
    buffer_.append(row, static_cast<std::size_t>(p - row));
  } else {
    buffer_.push_back('{');
    std::size_t i = 0;
    for (const auto& key : keys) {
      if (i >= key_columns_.size()) break;
      appendJsonString(buffer_, key_columns_[i++]);
      buffer_.push_back(':');
      appendJsonString(buffer_, key);
      buffer_.push_back(',');
    }
    auto number = [this](const char* name, double value, int decimals) {
      if (!std::isfinite(value)) return;
      buffer_ += ",\"";
      buffer_ += name;
      buffer_ += "\":";
      appendFixed(buffer_, value, decimals);
    };
    buffer_ += "\"status\":";
    appendJsonString(buffer_, statusName(r.status));
    if (!ok) {
      buffer_ += ",\"detail\":";
      appendJsonString(buffer_, r.detail);
    }
    number("u_px", pixel.u, 3);
    number("v_px", pixel.v, 3);
    if (ok) {
      for (const Field& f : fields) number(f.name, f.value, f.decimals);
      number("corr_east_north", r.corr_east_north, 6);
      number("ray_heading_deg", r.rayHeadingDeg(), 6);
      number("ray_elevation_deg", r.rayElevationDeg(), 6);
    }
    if (with_error) {
      number("error_m", truth_error->error_m, 4);
      number("rel_error", truth_error->rel_error, 8);
    }
    buffer_ += "}\n";
  }
  ++rows_;
  if (buffer_.size() > (1u << 20)) flush();
}

}  // namespace sea_target_geolocation
