/**
 * @file csv_schema.h
 * @brief The columns of the CSV files we read and write (docs/formats.md), defined once:
 * their names, order, the decimals the writers keep, and whether a reader requires them.
 * The readers find their columns from these tables, the writers write their headers and
 * numbers from them, and the command line's help lists them.
 */
#pragma once

#include <array>
#include <cstddef>
#include <initializer_list>
#include <optional>
#include <string>

#include "sea_target_geolocation/io/csv.h"

namespace sea_target_geolocation {

/// Decimals each writer keeps: stamps 6 (1 µs, LCM's unit), lat/lon 10 (≈ 10 µm),
/// heights 4, angles 8 (≈ 0.1 mm at 1 km even at grazing incidence), focal 4, pixels 6.
/// The simulator rounds its output to these, so a flight written as CSV, LCM log or
/// bag carries bit-identical numbers.
namespace precision {
constexpr int kStamp = 6, kLatLon = 10, kHeight = 4, kAngle = 8, kFocal = 4, kPixel = 6;
constexpr int kInteger = 0;  ///< frame numbers and ids, written as integers
}  // namespace precision

/// One column: its name, the decimals written, and whether a reader needs it.
struct CsvColumn {
  const char* name;
  int decimals;
  bool required;
};

template <std::size_t N>
using CsvSchema = std::array<CsvColumn, N>;

namespace csv_schema {

/// ins.csv: the INS stream (heights as ins.height_reference says).
enum Ins : std::size_t { kInsStamp, kInsLat, kInsLon, kInsHeight, kInsHeading, kInsPitch, kInsRoll };
constexpr CsvSchema<7> kIns{{{"stamp", precision::kStamp, true},
                             {"lat_deg", precision::kLatLon, true},
                             {"lon_deg", precision::kLatLon, true},
                             {"height_m", precision::kHeight, true},
                             {"heading_deg", precision::kAngle, true},
                             {"pitch_deg", precision::kAngle, true},
                             {"roll_deg", precision::kAngle, true}}};

/// pod.csv: the gimbal stream; roll_deg only for a gimbal that rolls.
enum Pod : std::size_t { kPodStamp, kPodPan, kPodTilt, kPodFocal, kPodRoll };
constexpr CsvSchema<5> kPod{{{"stamp", precision::kStamp, true},
                             {"pan_deg", precision::kAngle, true},
                             {"tilt_deg", precision::kAngle, true},
                             {"focal_mm", precision::kFocal, true},
                             {"roll_deg", precision::kAngle, false}}};

/// detections.csv: the detector's output, one row per target per image. A detection
/// without an id (empty, or no column) has target_id kNoDetectorId (docs/formats.md);
/// range_m, a laser range, only when the pod ranged (empty: this one was not).
enum Detections : std::size_t { kDetStamp, kDetFrame, kDetTarget, kDetU, kDetV, kDetRange };
constexpr CsvSchema<6> kDetections{{{"stamp", precision::kStamp, true},
                                    {"frame", precision::kInteger, true},
                                    {"target_id", precision::kInteger, false},
                                    {"u_px", precision::kPixel, true},
                                    {"v_px", precision::kPixel, true},
                                    {"range_m", precision::kHeight, false}}};

/// truth.csv: one row per static target, or a track (with stamps) per moving one.
enum Truth : std::size_t { kTruthStamp, kTruthTarget, kTruthLat, kTruthLon, kTruthHeight };
constexpr CsvSchema<5> kTruth{{{"stamp", precision::kStamp, false},
                               {"target_id", precision::kInteger, true},
                               {"lat_deg", precision::kLatLon, true},
                               {"lon_deg", precision::kLatLon, true},
                               {"height_m", precision::kHeight, true}}};

/// landmarks.csv (`calibrate --from-flight --landmarks`): known positions, one row per
/// still landmark or rows with stamps for a moving one (an AIS-reported vessel); the
/// detector id (or track id) that sees it, else the nearest target in its gate.
enum Landmarks : std::size_t { kLmId, kLmLat, kLmLon, kLmHeight, kLmStamp, kLmTarget };
constexpr CsvSchema<6> kLandmarks{{{"id", precision::kInteger, true},
                                   {"lat_deg", precision::kLatLon, true},
                                   {"lon_deg", precision::kLatLon, true},
                                   {"height_m", precision::kHeight, true},
                                   {"stamp", precision::kStamp, false},
                                   {"target_id", precision::kInteger, false}}};

/// truth_detections.csv: which truth target (or clutter: empty) each detection is.
enum TruthDetections : std::size_t { kTdFrame, kTdTarget, kTdObject };
constexpr CsvSchema<3> kTruthDetections{{{"frame", precision::kInteger, true},
                                         {"target_id", precision::kInteger, true},
                                         {"object_id", precision::kInteger, true}}};

/// The observations CSV (`locate`, `calibrate --points`): one self-contained
/// observation per row; truth columns for calibration and error analysis.
enum Observations : std::size_t {
  kObsId, kObsLat, kObsLon, kObsHeight, kObsHeading, kObsPitch, kObsRoll, kObsPan, kObsTilt, kObsFocal,
  kObsU, kObsV, kObsSurface, kObsTruthLat, kObsTruthLon, kObsTruthHeight, kObsPodRoll, kObsRange
};
constexpr CsvSchema<18> kObservations{{{"id", precision::kInteger, true},
                                       {"ins_lat_deg", precision::kLatLon, true},
                                       {"ins_lon_deg", precision::kLatLon, true},
                                       {"ins_height_m", precision::kHeight, true},
                                       {"heading_deg", precision::kAngle, true},
                                       {"pitch_deg", precision::kAngle, true},
                                       {"roll_deg", precision::kAngle, true},
                                       {"pan_deg", precision::kAngle, true},
                                       {"tilt_deg", precision::kAngle, true},
                                       {"focal_mm", precision::kFocal, true},
                                       {"u_px", precision::kPixel, true},
                                       {"v_px", precision::kPixel, true},
                                       {"surface_height_m", precision::kHeight, false},
                                       {"truth_lat_deg", precision::kLatLon, false},
                                       {"truth_lon_deg", precision::kLatLon, false},
                                       {"truth_height_m", precision::kHeight, false},
                                       {"pod_roll_deg", precision::kAngle, false},
                                       {"range_m", precision::kHeight, false}}};

}  // namespace csv_schema

/// The header line (with its newline) of the schema's columns, but @p omitted.
template <std::size_t N>
std::string csvHeader(const CsvSchema<N>& schema, std::initializer_list<std::size_t> omitted = {}) {
  std::string out;
  for (std::size_t k = 0; k < N; ++k) {
    bool skip = false;
    for (std::size_t o : omitted) skip |= o == k;
    if (skip) continue;
    if (!out.empty()) out += ',';
    out += schema[k].name;
  }
  return out + '\n';
}

/// "stamp,lat_deg,…" with the optional columns in brackets: for the command line's help.
template <std::size_t N>
std::string csvColumnsHelp(const CsvSchema<N>& schema) {
  std::string required, optional;
  for (const CsvColumn& c : schema) {
    std::string& into = c.required ? required : optional;
    if (!into.empty()) into += ',';
    into += c.name;
  }
  return optional.empty() ? required : required + " [optional: " + optional + "]";
}

/// Where each of the schema's columns is in @p reader's header: a required column
/// missing throws CsvError naming it; an optional one is empty.
template <std::size_t N>
std::array<std::optional<std::size_t>, N> findColumns(const CsvReader& reader, const CsvSchema<N>& schema) {
  std::array<std::optional<std::size_t>, N> at;
  for (std::size_t k = 0; k < N; ++k) {
    at[k] = schema[k].required ? std::optional<std::size_t>(reader.requireColumn(schema[k].name))
                               : reader.column(schema[k].name);
  }
  return at;
}

}  // namespace sea_target_geolocation
