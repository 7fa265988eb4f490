#include "sea_target_geolocation/io/csv.h"

#include "sea_target_geolocation/core/text.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <iterator>
#include <utility>
#include <cstdint>
#include <cmath>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sstream>

namespace sea_target_geolocation {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

constexpr const char* kOpenQuote = "a quoted field not closed on its line (line breaks inside quotes are not read)";
constexpr const char* kAfterQuote = "text after the closing quote of a field";
constexpr const char* kBinary = "control or NUL bytes in the line (binary data)";
constexpr const char* kTooLong = "line longer than 4096 bytes";

/// A byte no line of text holds: control bytes but a tab, a carriage return but one
/// ending the line at @p end, DEL.
bool binaryAt(const char* p, const char* end) {
  const auto c = static_cast<unsigned char>(*p);
  return (c < 0x20 && c != '\t' && !(c == '\r' && p + 1 == end)) || c == 0x7F;
}

/// The quoted field whose opening quote is at @p p (RFC 4180: "" is one quote), its
/// text into @p text (unescaped into @p unescaped when it holds a ""); @p p ends past
/// the blanks after its closing quote. Null, or why the line is not of the dialect.
const char* quotedField(const char*& p, const char* end, std::string_view& text, std::deque<std::string>& unescaped) {
  const char* const open = ++p;
  bool escapes = false;
  for (;; ++p) {
    if (p == end) return kOpenQuote;
    if (binaryAt(p, end)) return kBinary;
    if (*p != '"') continue;
    if (p + 1 == end || p[1] != '"') break;
    escapes = true;
    ++p;
  }
  text = std::string_view(open, static_cast<std::size_t>(p - open));
  for (++p; p != end && (*p == ' ' || *p == '\t' || (*p == '\r' && p + 1 == end)); ++p) {
  }
  if (p != end && *p != ',') return kAfterQuote;
  if (escapes) {
    std::string& plain = unescaped.emplace_back();
    for (std::size_t i = 0; i < text.size(); ++i) {
      plain += text[i];
      if (text[i] == '"') ++i;  // (the second of a pair)
    }
    text = plain;
  }
  return nullptr;
}

/// Splits at commas; the reason when the line is not of the dialect (control bytes, a
/// quoted field left open or followed by text; a tab, or a carriage return ending the
/// line, are blanks). A field that begins with a quote is quoted (its text as written,
/// blanks included); a quote inside an unquoted field is a character of it.
const char* splitFieldsExactly(std::string_view line, std::vector<std::string_view>& fields,
                               std::deque<std::string>& unescaped) {
  const char* p = line.data();
  const char* const end = p + line.size();
  for (;;) {
    const char* const start = p;
    while (p != end && (*p == ' ' || *p == '\t')) ++p;
    if (p != end && *p == '"') {
      std::string_view text;
      if (const char* why = quotedField(p, end, text, unescaped)) return why;
      fields.push_back(text);
    } else {
      for (; p != end && *p != ','; ++p) {
        if (binaryAt(p, end)) return kBinary;
      }
      fields.push_back(trim(std::string_view(start, static_cast<std::size_t>(p - start))));
    }
    if (p == end) return nullptr;
    ++p;  // (the comma)
  }
}

/// Whether a line that continues a quoted field (inside its quotes at the start) ends
/// outside quotes: the state of RFC 4180's quotes along it.
bool closesQuotes(std::string_view line) {
  bool inside = true;
  for (std::size_t i = 0; i < line.size(); ++i) {
    if (line[i] != '"') continue;
    if (inside && i + 1 < line.size() && line[i + 1] == '"') {
      ++i;
    } else {
      inside = !inside;
    }
  }
  return !inside;
}

/// splitFieldsExactly's result. Most lines hold no byte below 0x20, '"' or DEL at all:
/// one pass without branches finds that (the compiler vectorises it), then memchr
/// finds the commas. A line with any such byte (a tab, a CR, a quote…) takes the exact
/// pass, which decides.
const char* splitFields(std::string_view line, std::vector<std::string_view>& fields,
                        std::deque<std::string>& unescaped) {
  fields.clear();
  if (line.size() > kMaxCsvLineBytes) return kTooLong;
  unsigned special = 0;
  for (const char byte : line) {
    const auto c = static_cast<unsigned char>(byte);
    special |= static_cast<unsigned>(c < 0x20) | static_cast<unsigned>(c == '"') | static_cast<unsigned>(c == 0x7F);
  }
  if (special) return splitFieldsExactly(line, fields, unescaped);
  const char* start = line.data();
  const char* const end = start + line.size();
  while (const void* comma = std::memchr(start, ',', static_cast<std::size_t>(end - start))) {
    const char* const at = static_cast<const char*>(comma);
    fields.push_back(trim(std::string_view(start, static_cast<std::size_t>(at - start))));
    start = at + 1;
  }
  fields.push_back(trim(std::string_view(start, static_cast<std::size_t>(end - start))));
  return nullptr;
}

bool ignorable(std::string_view line) {
  const std::string_view t = trim(line);
  return t.empty() || t.front() == '#';
}

}  // namespace

CsvReader CsvReader::open(const std::string& path) {
  // A regular file is mapped, not copied: an hour of flight is ~80 MB of CSV.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw CsvError(path + ": cannot open file: " + std::strerror(errno));
  struct stat info {};
  if (::fstat(fd, &info) == 0 && S_ISDIR(info.st_mode)) {
    ::close(fd);
    throw CsvError(path + ": is a directory, not a CSV file");
  }
  if (S_ISREG(info.st_mode) && info.st_size > 0) {
    const auto size = static_cast<std::size_t>(info.st_size);
    // Populated at once: one call instead of a page fault every 64 kB.
    void* map = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
    ::close(fd);
    if (map == MAP_FAILED) throw CsvError(path + ": cannot map file");
    ::madvise(map, size, MADV_SEQUENTIAL);
    std::shared_ptr<const void> storage(map, [size](const void* p) { ::munmap(const_cast<void*>(p), size); });
    return fromStorage(std::move(storage), std::string_view(static_cast<const char*>(map), size), path);
  }
  // A pipe, or an empty file: read to the end from the descriptor already open (a
  // named pipe opened twice would wait for a second writer).
  std::string text;
  char chunk[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int error = errno;
      ::close(fd);
      throw CsvError(path + ": read error: " + std::strerror(error));
    }
    if (n == 0) break;
    text.append(chunk, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return fromText(std::move(text), path);
}

void CsvReader::skipQuotedLineBreaks() {
  // RFC 4180 lets a quoted field hold line breaks; this dialect does not. The lines up
  // to where the quotes close are the same record, one row error, never rows of their
  // own. Looked for within a row's length: a quote that never closes is an error of its
  // line alone, and reading goes on at the next.
  std::size_t at = position_, lines = 0;
  while (at < buffer_.size() && at - position_ <= kMaxCsvLineBytes) {
    std::size_t end = buffer_.find('\n', at);
    if (end == std::string_view::npos) end = buffer_.size();
    ++lines;
    if (closesQuotes(buffer_.substr(at, end - at))) {
      position_ = end + 1;
      line_number_ += lines;
      return;
    }
    at = end + 1;
  }
}

bool CsvReader::nextLine(std::string_view& line) {
  while (position_ < buffer_.size()) {
    std::size_t end = buffer_.find('\n', position_);
    if (end == std::string_view::npos) end = buffer_.size();
    line = buffer_.substr(position_, end - position_);
    position_ = end + 1;
    ++line_number_;
    if (ignorable(line)) continue;
    return true;
  }
  position_ = buffer_.size();
  return false;
}

CsvReader CsvReader::fromText(std::string text, const std::string& origin) {
  auto owned = std::make_shared<const std::string>(std::move(text));
  const std::string_view view(*owned);
  return fromStorage(std::move(owned), view, origin);
}

CsvReader CsvReader::fromStorage(std::shared_ptr<const void> storage, std::string_view text, const std::string& origin) {
  CsvReader reader;
  reader.origin_ = origin;
  reader.storage_ = std::move(storage);
  // A byte-order mark (spreadsheets write one) is not part of the first column's name.
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  if (text.substr(0, 2) == "\xFF\xFE" || text.substr(0, 2) == "\xFE\xFF") {
    throw CsvError(origin + ":1: UTF-16 text: save the file as UTF-8 (or ASCII) CSV");
  }
  reader.buffer_ = text;
  std::string_view line;
  if (!reader.nextLine(line)) throw CsvError(origin + ":1: empty file (no header row)");
  std::vector<std::string_view> fields;
  reader.header_line_ = reader.line_number_;
  const std::string here = origin + ":" + std::to_string(reader.header_line_);
  if (const char* why = splitFields(line, fields, reader.unescaped_)) throw CsvError(here + ": header: " + why);
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (fields[i].empty()) throw CsvError(here + ": header column " + std::to_string(i + 1) + " has no name");
    for (const auto& previous : reader.header_) {
      if (previous == fields[i]) {
        throw CsvError(here + ": column '" + std::string(fields[i]) + "' appears twice in the header");
      }
    }
    reader.header_.emplace_back(fields[i]);
  }
  return reader;
}

namespace {

/// A field that can be a column name: a letter or '_' first, then letters, digits, '_'.
bool isName(std::string_view f) {
  if (f.empty() || !(std::isalpha(static_cast<unsigned char>(f[0])) || f[0] == '_')) return false;
  for (char c : f) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  }
  return true;
}

}  // namespace

bool CsvReader::takeHeaderRow(const CsvRow& row) {
  // A header: names only, at least half of them columns of the first header.
  std::size_t known = 0;
  for (const auto& f : row.fields) {
    if (!isName(f)) return false;
    known += column(f).has_value();
  }
  if (2 * known < row.fields.size() || known == 0) return false;
  std::vector<std::size_t> remap;
  std::string missing;
  for (const std::string& name : header_) {
    const auto at = std::find(row.fields.begin(), row.fields.end(), name);
    if (at == row.fields.end()) missing += (missing.empty() ? "'" : ", '") + name + "'";
    remap.push_back(static_cast<std::size_t>(at - row.fields.begin()));
  }
  const std::string here = where(row);
  if (!missing.empty()) {
    throw CsvError(here + ": a second header row without the column(s) " + missing +
                   " of the first (two files joined?): read them separately");
  }
  remap_ = std::move(remap);
  width_ = row.fields.size();
  remap_line_ = row.line;
  notes_.push_back(here + ": a second header row (two files joined?): the rows after it are read by its column names");
  return true;
}

bool CsvReader::next(CsvRow& row) {
  if (!unescaped_.empty()) unescaped_.clear();  // (the last row's: memory stays that of the file)
  std::string_view line;
  for (;;) {
    if (!nextLine(line)) return false;
    row.line = line_number_;
    row.error = splitFields(line, row.fields, unescaped_);
    if (row.error == kOpenQuote) skipQuotedLineBreaks();
    if (row.error) {
      row.fields.clear();
      return true;
    }
    // (Most rows begin with a number: no header, without a call.)
    const char first = row.fields.empty() || row.fields[0].empty() ? '0' : row.fields[0][0];
    const bool could_be_name = (first >= 'a' && first <= 'z') || (first >= 'A' && first <= 'Z') || first == '_';
    if (!could_be_name || !takeHeaderRow(row)) break;
  }
  if (remap_.empty()) return true;
  if (row.fields.size() != width_) {
    row.fields.clear();
    row.error = internText("wrong number of fields for the header row at line " + std::to_string(remap_line_));
    return true;
  }
  raw_.swap(row.fields);
  row.fields.clear();
  for (std::size_t i : remap_) row.fields.push_back(raw_[i]);
  return true;
}

std::optional<std::size_t> CsvReader::column(std::string_view name) const {
  for (std::size_t i = 0; i < header_.size(); ++i) {
    if (header_[i] == name) return i;
  }
  return std::nullopt;
}

std::size_t CsvReader::requireColumn(std::string_view name) const {
  if (auto index = column(name)) return *index;
  std::string found, hint;
  for (std::size_t i = 0; i < header_.size() && i < 12; ++i) {
    found += (i ? ", " : "") + quotedForMessage(header_[i], 60);
  }
  if (header_.size() > 12) found += ", …";
  for (const auto& h : header_) {
    if (h.find(';') != std::string::npos) hint = "; it looks separated by ';': columns are separated by ','";
    if (h.find('\t') != std::string::npos) hint = "; it looks separated by tabs: columns are separated by ','";
    std::string lower = h;
    for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (hint.empty() && lower == name && h != name) hint = "; column names are lower case";
  }
  throw CsvError(origin_ + ":" + std::to_string(header_line_) + ": missing column '" + std::string(name) +
                 "' (the header has " + std::to_string(header_.size()) + " column" +
                 (header_.size() == 1 ? "" : "s") + ": " + found + hint + ")");
}

std::string CsvReader::where(const CsvRow& row) const { return origin_ + ":" + std::to_string(row.line); }

}  // namespace sea_target_geolocation
