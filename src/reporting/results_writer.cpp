#include "sea_target_geolocation/reporting/results_writer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>

#include "sea_target_geolocation/core/numbers.h"
#include "sea_target_geolocation/io/truth.h"

namespace sea_target_geolocation {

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
                           bool with_truth, std::vector<std::string> trailing_columns)
    : out_(out), format_(format), key_columns_(std::move(key_columns)), with_truth_(with_truth) {
  if (format_ == OutputFormat::Csv) {
    for (const auto& key : key_columns_) buffer_ += key + ",";
    buffer_ += "u_px,v_px,status,lat_deg,lon_deg,height_m,slant_range_m,ground_range_m,sigma_east_m,sigma_north_m,cep95_m";
    if (with_truth_) buffer_ += ",error_m,rel_error";
    for (const auto& column : trailing_columns) buffer_ += "," + column;
    buffer_ += ",range_sea_height_m\n";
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

using Fields = std::array<Field, 8>;

/// One CSV row: the numbers go into one row on the stack, appended at once (room for
/// each field at its widest, the status and the separators).
void appendCsvRow(std::string& buffer, std::initializer_list<std::string_view> keys, const Pixel& pixel,
                  const Geolocation& r, const std::optional<TruthError>& truth_error, bool with_truth,
                  const Fields& fields, std::initializer_list<std::string_view> trailing) {
  const bool ok = r.ok();
  const bool with_error = ok && truth_error.has_value();
  for (const auto& key : keys) {
    buffer.append(key);
    buffer.push_back(',');
  }
  char row[(2 + std::tuple_size_v<Fields> + 2) * (kFixedChars + 1) + 32];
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
  if (with_truth) {
    *p++ = ',';
    if (with_error) p = writeFixed(p, truth_error->error_m, 4);
    *p++ = ',';
    if (with_error) p = writeFixed(p, truth_error->rel_error, 8);
  }
  buffer.append(row, static_cast<std::size_t>(p - row));
  for (const auto& value : trailing) {
    buffer.push_back(',');
    buffer.append(value);
  }
  buffer.push_back(',');
  if (ok && r.range_sea_height_m) appendFixed(buffer, *r.range_sea_height_m, 4);
  buffer.push_back('\n');
}

/// One JSON object: the key columns named, the numbers that have a value, the reason
/// of a row that is not OK.
void appendJsonRow(std::string& buffer, std::initializer_list<std::string_view> keys,
                   const std::vector<std::string>& key_columns, const Pixel& pixel, const Geolocation& r,
                   const std::optional<TruthError>& truth_error, const Fields& fields) {
  const bool ok = r.ok();
  buffer.push_back('{');
  std::size_t i = 0;
  for (const auto& key : keys) {
    if (i >= key_columns.size()) break;
    appendJsonString(buffer, key_columns[i++]);
    buffer.push_back(':');
    appendJsonString(buffer, key);
    buffer.push_back(',');
  }
  auto number = [&buffer](const char* name, double value, int decimals) {
    if (!std::isfinite(value)) return;
    buffer += ",\"";
    buffer += name;
    buffer += "\":";
    appendFixed(buffer, value, decimals);
  };
  buffer += "\"status\":";
  appendJsonString(buffer, statusName(r.status));
  if (!ok || *r.detail) {  // an OK row's detail is a note (a laser range's, docs/formats.md)
    buffer += ",\"detail\":";
    appendJsonString(buffer, r.detail);
  }
  number("u_px", pixel.u, 3);
  number("v_px", pixel.v, 3);
  if (ok) {
    for (const Field& f : fields) number(f.name, f.value, f.decimals);
    number("corr_east_north", r.corr_east_north, 6);
    number("ray_heading_deg", r.rayHeadingDeg(), 6);
    number("ray_elevation_deg", r.rayElevationDeg(), 6);
  }
  if (ok && r.range_sea_height_m) {
    number("range_sea_height_m", *r.range_sea_height_m, 4);
    number("range_sea_height_sigma_m", r.range_sea_height_sigma_m, 4);
  }
  if (ok && truth_error) {
    number("error_m", truth_error->error_m, 4);
    number("rel_error", truth_error->rel_error, 8);
  }
  buffer += "}\n";
}

}  // namespace

void ResultWriter::write(std::initializer_list<std::string_view> keys, const Pixel& pixel, const Geolocation& r,
                         const std::optional<TruthError>& truth_error, std::initializer_list<std::string_view> trailing) {
  // Decimals: 1e-9° ≈ 0.1 mm; metres to 0.1 mm; relative error to 1e-8.
  const Fields fields = {{
      {"lat_deg", r.lat_deg, 9},        {"lon_deg", r.lon_deg, 9},
      {"height_m", r.height_m, 4},      {"slant_range_m", r.slant_range_m, 4},
      {"ground_range_m", r.ground_range_m, 4}, {"sigma_east_m", r.sigma_east_m, 4},
      {"sigma_north_m", r.sigma_north_m, 4},   {"cep95_m", r.cep95_m, 4},
  }};
  if (format_ == OutputFormat::Csv) {
    appendCsvRow(buffer_, keys, pixel, r, truth_error, with_truth_, fields, trailing);
  } else {
    appendJsonRow(buffer_, keys, key_columns_, pixel, r, truth_error, fields);
  }
  ++rows_;
  if (buffer_.size() > (1u << 20)) flush();
}

}  // namespace sea_target_geolocation
