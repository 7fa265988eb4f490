/**
 * @file results_writer.h
 * @brief The results CSV and JSON of docs/formats.md: one row per detection, no NaN ever.
 */
#pragma once

#include <cstdint>
#include <initializer_list>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "sea_target_geolocation/geometry/geolocator.h"
#include "sea_target_geolocation/io/truth.h"

namespace sea_target_geolocation {

enum class OutputFormat { Csv, Json };

/**
 * @brief Writes results rows: the key columns given (`id`, or `stamp,frame,target_id`),
 * then the result columns of docs/formats.md, then `error_m,rel_error` when with_truth.
 * Fields that have no value (a failed row, NaN input) are left empty in CSV and
 * omitted in JSON, so no NaN ever reaches the output. JSON adds the correlation,
 * the ray direction and the reason of a non-OK status.
 */
class ResultWriter {
 public:
  /// @p trailing_columns (CSV) come after the truth's, and range_sea_height_m (a laser
  /// range's, empty without one) last: a column added to the contract goes at the end,
  /// so that tools reading by position keep working.
  ResultWriter(std::ostream& out, OutputFormat format, std::vector<std::string> key_columns, bool with_truth,
               std::vector<std::string> trailing_columns = {});
  ~ResultWriter();
  ResultWriter(const ResultWriter&) = delete;
  ResultWriter& operator=(const ResultWriter&) = delete;

  /// @p keys (and @p trailing, one per trailing column) are written verbatim (CSV) or
  /// as strings (JSON, keys only).
  void write(std::initializer_list<std::string_view> keys, const Pixel& pixel, const Geolocation& result,
             const std::optional<TruthError>& truth_error, std::initializer_list<std::string_view> trailing = {});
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
