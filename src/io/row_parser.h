// Fields of a CSV row parsed by column (internal to the core: the stream and truth
// readers): the first failure kept as text with the offending field, for messages,
// and as a category without it, for counts.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "sea_target_geolocation/io/csv.h"
#include "sea_target_geolocation/core/numbers.h"
#include "sea_target_geolocation/io/output_file.h"
#include "sea_target_geolocation/core/text.h"

namespace sea_target_geolocation::csv_rows {

inline std::optional<std::int64_t> parseInteger(std::string_view text) {
  std::int64_t value = 0;
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  const auto r = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size()) return std::nullopt;
  return value;
}

/// Parses the named fields of a row; the first failure is kept as text (with the
/// offending field, for messages) and as a category (without it, for counts).
class RowParser {
 public:
  RowParser(const CsvReader& reader, const CsvRow& row) : reader_(reader), row_(row) {
    if (row.error) {
      fail(row.error, "");
    } else if (!reader.complete(row)) {
      fail("wrong number of fields", "expected " + std::to_string(reader.header().size()) + " fields, found " +
                                         std::to_string(row.fields.size()));
    }
  }
  void number(std::size_t column, double& into) { field(column, "not a number", into, parseNumber); }
  void stamp(std::size_t column, double& into) { field(column, "not a time stamp", into, parseStamp); }
  void integer(std::size_t column, std::int64_t& into) { field(column, "not an integer", into, parseInteger); }
  bool ok() const { return category_ == nullptr; }
  const std::string& error() const { return error_; }
  const char* category() const { return category_; }

 private:
  template <typename T, typename Parse>
  void field(std::size_t column, const char* what, T& into, Parse parse) {
    if (!ok()) return;
    if (auto v = parse(row_.fields[column])) {
      into = *v;
      return;
    }
    const std::string kind = "column '" + reader_.header()[column] + "': " + what;
    fail(internText(kind), kind + ": " + quotedForMessage(row_.fields[column]));
  }
  void fail(const char* category, std::string error) {
    category_ = category;
    error_ = error.empty() ? category : std::move(error);
  }
  const CsvReader& reader_;
  const CsvRow& row_;
  std::string error_;
  const char* category_ = nullptr;
};

/// The stamp of a row that did not parse, if that field did: the refused sample still
/// closes its bracket.
inline double stampOf(const CsvRow& row, std::size_t column) {
  if (row.error || column >= row.fields.size()) return NAN;
  return parseStamp(row.fields[column]).value_or(NAN);
}

inline void writeFile(const std::string& path, const std::string& text) { writeFileAtomically(path, text); }

}  // namespace sea_target_geolocation::csv_rows
