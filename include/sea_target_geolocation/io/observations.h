/**
 * @file observations.h
 * @brief The observations CSV of `locate --input` and `calibrate --points` (docs/formats.md):
 * every row parsed, or kept with why not.
 */
#pragma once

#include <cstdint>
#include <initializer_list>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "sea_target_geolocation/io/csv.h"
#include "sea_target_geolocation/io/csv_schema.h"
#include "sea_target_geolocation/geometry/geodesy.h"
#include "sea_target_geolocation/geometry/geolocator.h"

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
  /// pod_roll_deg: a three-axis gimbal's roll (roll_deg is the INS's here); range_m: a
  /// laser range.
  std::optional<std::size_t> surface, pod_roll, range, truth_lat, truth_lon, truth_height;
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

}  // namespace sea_target_geolocation
