/**
 * @file csv.h
 * @brief The strict CSV dialect of docs/formats.md: one header row, columns by name in any
 * order, unknown columns ignored, blank and `#` lines ignored, `.` decimal point.
 */
#pragma once

#include <cstddef>
#include <deque>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace sea_target_geolocation {

/// A file that cannot be read as CSV at all; the message starts with "file:line:".
class CsvError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One data row. Fields are views into the reader's buffer, valid while it lives; a
/// quoted field that held a "" (unescaped) is valid until the reader's next row.
struct CsvRow {
  std::size_t line = 0;                 ///< 1-based line number in the file
  std::vector<std::string_view> fields; ///< trimmed of surrounding blanks
  /// Why the line is not a row of the dialect (static text; fields then empty): a
  /// quoted field left open (with the lines its line breaks took: one record, one
  /// error) or followed by text, control or NUL bytes (binary data, a power-loss
  /// tail), a line too long.
  const char* error = nullptr;
};

/// Longest line a reader accepts (our rows are ~100 bytes); a longer one is a row error.
constexpr std::size_t kMaxCsvLineBytes = 4096;

/**
 * @brief Reads a CSV file row by row. A later line that is a header (two exports joined
 * with `cat`, the second in another column order) is taken as one: the rows after it
 * are re-mapped to the first header's columns by name (and a note says so), or, when
 * it lacks one of them, reading stops with a CsvError naming the line. The whole file is held in memory once (a
 * regular file is mapped; a pipe is read once, to its end); rows are split on demand
 * into a caller-owned CsvRow, so memory does not grow with the number of rows beyond
 * the file itself. A UTF-8 byte-order mark is skipped; UTF-16 text is refused by name.
 */
class CsvReader {
 public:
  /// Reads a whole file. Throws CsvError when it cannot be opened or has no header.
  static CsvReader open(const std::string& path);
  /// Parses text; @p origin names it in messages.
  static CsvReader fromText(std::string text, const std::string& origin);

  const std::string& origin() const { return origin_; }
  const std::vector<std::string>& header() const { return header_; }

  /// Index of a column, if the header has it.
  std::optional<std::size_t> column(std::string_view name) const;
  /// Index of a column; throws CsvError "file:line: missing column 'name'" otherwise,
  /// naming the columns the header has (and what it looks like: another separator,
  /// upper case).
  std::size_t requireColumn(std::string_view name) const;

  /// The next data row (blank and comment lines skipped); false at the end. A line
  /// that is not a row of the dialect comes back with row.error set.
  bool next(CsvRow& row);
  /// True when a row has exactly as many fields as the header.
  bool complete(const CsvRow& row) const { return row.fields.size() == header_.size(); }
  /// "file:line" for messages about a row.
  std::string where(const CsvRow& row) const;
  std::size_t sizeBytes() const { return buffer_.size(); }
  /// What reading did that a person should know, "file:line: …" (a second header row
  /// re-mapped).
  const std::vector<std::string>& notes() const { return notes_; }
  /// Fraction of the file consumed, for progress bars.
  double progress() const { return buffer_.empty() ? 1.0 : static_cast<double>(position_) / buffer_.size(); }

 private:
  bool nextLine(std::string_view& line);
  /// After a line whose quoted field stays open: past the lines that close it.
  void skipQuotedLineBreaks();
  /// A data line that is a header (files joined with `cat`): re-maps the columns by name,
  /// or throws CsvError when it lacks one of the first header's.
  bool takeHeaderRow(const CsvRow& row);
  static CsvReader fromStorage(std::shared_ptr<const void> storage, std::string_view text, const std::string& origin);

  std::string origin_;
  std::shared_ptr<const void> storage_;  ///< a memory-mapped file, or a string
  std::string_view buffer_;
  std::size_t position_ = 0;
  std::size_t line_number_ = 0;
  std::size_t header_line_ = 0;
  std::vector<std::string> header_;
  /// After a second header: for each column of the first, its index in the rows now;
  /// empty while the rows follow the first header.
  std::vector<std::size_t> remap_;
  std::size_t width_ = 0;  ///< fields in a row under the header in force
  std::size_t remap_line_ = 0;
  std::vector<std::string_view> raw_;
  /// The current row's quoted fields that held a "", unescaped: its views point here.
  std::deque<std::string> unescaped_;
  std::vector<std::string> notes_;
};

}  // namespace sea_target_geolocation
