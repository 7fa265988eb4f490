/**
 * @file observations.h
 * @brief The observations CSV (`locate --input`, `calibrate --points`) and the
 * results CSV/JSON writer (SPEC §4).
 */
#pragma once

#include <cstdint>
#include <initializer_list>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "sea_target_geolocation/csv.h"
#include "sea_target_geolocation/geolocator.h"

namespace sea_target_geolocation {

/// One data row of an observations file, parsed or not.
struct ObservationRecord {
  std::size_t line = 0;
  std::string id;
  Observation observation;
  std::optional<GeodeticPoint> truth;
  /// Empty when the row parsed; else why not (the row is then INVALID_INPUT).
  std::string parse_error;
  bool parsed() const { return parse_error.empty(); }
};

/// Column indices of an observations file.
struct ObservationColumns {
  std::size_t id = 0, lat = 0, lon = 0, height = 0, heading = 0, pitch = 0, roll = 0;
  std::size_t pan = 0, tilt = 0, focal = 0, u = 0, v = 0;
  std::optional<std::size_t> surface, truth_lat, truth_lon, truth_height;
  bool hasTruth() const { return truth_lat.has_value(); }
};

/// Finds the columns; missing required ones throw CsvError naming file, line and
/// column. With @p require_truth the truth columns are required.
ObservationColumns observationColumns(const CsvReader& reader, bool require_truth);

/// Parses one row. A row that does not parse comes back with parse_error set, so it
/// still appears in the output as INVALID_INPUT.
ObservationRecord parseObservation(const CsvReader& reader, const ObservationColumns& columns, const CsvRow& row);

/// Every data row of an observations file.
std::vector<ObservationRecord> readObservations(CsvReader& reader, bool require_truth);

/// Error against truth (SPEC §2): geodesic distance estimate → truth, and that
/// divided by the geodesic distance platform → truth.
struct TruthError {
  double error_m = 0.0;
  double rel_error = 0.0;
};
TruthError compareWithTruth(const Geolocation& estimate, const InsPose& platform, const GeodeticPoint& truth);

enum class OutputFormat { Csv, Json };

/**
 * @brief Writes results rows: the key columns given (`id`, or `stamp,frame,target_id`),
 * then the result columns of SPEC §4, then `error_m,rel_error` when with_truth.
 * Fields that have no value (a failed row, NaN input) are left empty in CSV and
 * omitted in JSON, so no NaN ever reaches the output. JSON adds the correlation,
 * the ray direction and the reason of a non-OK status.
 */
class ResultWriter {
 public:
  ResultWriter(std::ostream& out, OutputFormat format, std::vector<std::string> key_columns, bool with_truth);
  ~ResultWriter();
  ResultWriter(const ResultWriter&) = delete;
  ResultWriter& operator=(const ResultWriter&) = delete;

  /// @p keys are written verbatim (CSV) or as strings (JSON).
  void write(std::initializer_list<std::string_view> keys, const Pixel& pixel, const Geolocation& result,
             const std::optional<TruthError>& truth_error);
  void flush();
  std::uint64_t rowsWritten() const { return rows_; }

 private:
  std::ostream& out_;
  OutputFormat format_;
  std::vector<std::string> key_columns_;
  bool with_truth_;
  std::string buffer_;
  std::uint64_t rows_ = 0;
};

/// Quotes and escapes a string for JSON.
void appendJsonString(std::string& out, std::string_view text);

}  // namespace sea_target_geolocation
