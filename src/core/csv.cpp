#include "sea_target_geolocation/csv.h"

#include "sea_target_geolocation/text.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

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

constexpr const char* kQuoted = "quoted fields are not supported";
constexpr const char* kBinary = "control or NUL bytes in the line (binary data)";
constexpr const char* kTooLong = "line longer than 4096 bytes";

/// Splits at commas in one pass over the line; the reason when the line is not of the
/// dialect (quoted fields, control bytes; a tab, or a carriage return ending the line,
/// are blanks).
const char* splitFields(std::string_view line, std::vector<std::string_view>& fields) {
  fields.clear();
  if (line.size() > kMaxCsvLineBytes) return kTooLong;
  const char* start = line.data();
  const char* const end = start + line.size();
  for (const char* p = start; p != end; ++p) {
    const auto c = static_cast<unsigned char>(*p);
    if (c == ',') {
      fields.push_back(trim(std::string_view(start, static_cast<std::size_t>(p - start))));
      start = p + 1;
    } else if (c < 0x20 || c == '"' || c == 0x7F) {
      if (c == '"') return kQuoted;
      if (c != '\t' && !(c == '\r' && p + 1 == end)) return kBinary;
    }
  }
  fields.push_back(trim(std::string_view(start, static_cast<std::size_t>(end - start))));
  return nullptr;
}

bool ignorable(std::string_view line) {
  const std::string_view t = trim(line);
  return t.empty() || t.front() == '#';
}

}  // namespace

void adviseHugePages(const void* data, std::size_t bytes) {
  constexpr std::uintptr_t kHugePage = 2u << 20;
  if (bytes < 2 * kHugePage) return;
  // Only the whole 2 MB pages inside the block can be huge.
  const auto begin = (reinterpret_cast<std::uintptr_t>(data) + kHugePage - 1) & ~(kHugePage - 1);
  const auto end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(kHugePage - 1);
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);  // advice: failure is harmless
}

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
  if (const char* why = splitFields(line, fields)) throw CsvError(here + ": header: " + why);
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

bool CsvReader::next(CsvRow& row) {
  std::string_view line;
  if (!nextLine(line)) return false;
  row.line = line_number_;
  row.error = splitFields(line, row.fields);
  if (row.error) row.fields.clear();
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

std::optional<double> parseNumber(std::string_view text) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty() || text.front() == '+') return std::nullopt;
  // Fast path for the plain decimals our files hold, [-]digits[.digits]: with the
  // digits as an integer m ≤ 2^53 and k ≤ 22 decimals, m and 10^k are exact doubles
  // and one division rounds correctly (Clinger), so this equals from_chars bit for
  // bit at a third of its cost. Anything else (exponents, nan, 17 digits) goes there.
  {
    static constexpr double kPowers[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                         1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
    const char* p = text.data();
    const char* const end = p + text.size();
    const bool negative = *p == '-';
    if (negative) ++p;
    std::uint64_t m = 0;
    int digits = 0, decimals = -1;  // decimals: digits after '.', -1 before one
    for (; p != end; ++p) {
      if (*p >= '0' && *p <= '9') {
        m = m * 10 + static_cast<std::uint64_t>(*p - '0');
        ++digits;
        if (decimals >= 0) ++decimals;
      } else if (*p == '.' && decimals < 0) {
        decimals = 0;
      } else {
        break;
      }
    }
    if (p == end && digits > 0 && digits <= 19 && decimals != 0 && decimals <= 22 && m <= (std::uint64_t{1} << 53)) {
      const double value = static_cast<double>(m) / kPowers[decimals < 0 ? 0 : decimals];
      return negative ? -value : value;
    }
  }
  double value = 0.0;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  if (result.ec != std::errc() || result.ptr != text.data() + text.size()) return std::nullopt;
  return value;
}

namespace {

/// Reads exactly @p digits decimal digits at @p pos.
std::optional<int> fixedDigits(std::string_view s, std::size_t pos, int digits) {
  if (pos + digits > s.size()) return std::nullopt;
  int value = 0;
  for (int i = 0; i < digits; ++i) {
    const char c = s[pos + i];
    if (c < '0' || c > '9') return std::nullopt;
    value = value * 10 + (c - '0');
  }
  return value;
}

}  // namespace

std::optional<double> parseStamp(std::string_view text) {
  if (text.size() < 19 || text[4] != '-') {
    const auto seconds = parseNumber(text);
    if (!seconds || !std::isfinite(*seconds)) return std::nullopt;
    return seconds;
  }
  // YYYY-MM-DD HH:MM:SS[.fff][Z]
  if (text.back() == 'Z') text.remove_suffix(1);
  const auto year = fixedDigits(text, 0, 4), month = fixedDigits(text, 5, 2), day = fixedDigits(text, 8, 2);
  const auto hour = fixedDigits(text, 11, 2), minute = fixedDigits(text, 14, 2), second = fixedDigits(text, 17, 2);
  if (!year || !month || !day || !hour || !minute || !second) return std::nullopt;
  if (text[7] != '-' || (text[10] != ' ' && text[10] != 'T') || text[13] != ':' || text[16] != ':') {
    return std::nullopt;
  }
  double fraction = 0.0;
  if (text.size() > 19) {
    if (text[19] != '.' || text.size() == 20) return std::nullopt;
    double scale = 0.1;
    for (std::size_t i = 20; i < text.size(); ++i) {
      if (text[i] < '0' || text[i] > '9') return std::nullopt;
      fraction += (text[i] - '0') * scale;
      scale *= 0.1;
    }
  }
  if (*month < 1 || *month > 12 || *day < 1 || *hour > 23 || *minute > 59 || *second > 59) return std::nullopt;
  std::tm tm{};
  tm.tm_year = *year - 1900;
  tm.tm_mon = *month - 1;
  tm.tm_mday = *day;
  tm.tm_hour = *hour;
  tm.tm_min = *minute;
  tm.tm_sec = *second;
  const std::time_t t = timegm(&tm);
  // timegm normalises 31 April into 1 May: a changed day means the date was impossible.
  if (tm.tm_mday != *day || tm.tm_mon != *month - 1) return std::nullopt;
  return static_cast<double>(t) + fraction;
}

namespace {

/// "00" … "99": two digits per division.
constexpr auto kDigitPairs = [] {
  std::array<char, 200> pairs{};
  for (int i = 0; i < 100; ++i) {
    pairs[2 * i] = static_cast<char>('0' + i / 10);
    pairs[2 * i + 1] = static_cast<char>('0' + i % 10);
  }
  return pairs;
}();

/// The @p width lowest decimal digits of @p value, zero-padded, written backwards
/// from @p end.
inline void writeDigits(char* end, std::uint64_t value, int width) {
  for (; width >= 2; width -= 2) {
    end -= 2;
    std::memcpy(end, &kDigitPairs[2 * (value % 100)], 2);
    value /= 100;
  }
  if (width) *--end = static_cast<char>('0' + value % 10);
}

}  // namespace

namespace {

constexpr std::int64_t kPowersOfTen[] = {1, 10, 100, 1000, 10000, 100000, 1000000, 10000000, 100000000,
                                         1000000000, 10000000000, 100000000000, 1000000000000};

/// writeFixed's fast path for D decimals (a template, so that the powers are
/// constants and the digit loop unrolls); null when the slow path must decide.
/// Correctly rounded like std::to_chars: the integer and fractional parts of |value|
/// are exact in double; the fraction scaled by 10^D (< 10^12) is within half an ulp
/// of the exact product, so its rounding is decided unless it sits within an ulp of
/// a tie. (Integer conversions truncate exactly below 2^63 and, unlike trunc/floor on
/// baseline x86-64, are not library calls.)
template <int D>
char* writeFixedFast(char* out, double value) {
  const double magnitude = std::abs(value);
  if (!(magnitude < 9e15)) return nullptr;
  auto integer = static_cast<std::int64_t>(magnitude);
  const double scaled = (magnitude - static_cast<double>(integer)) * static_cast<double>(kPowersOfTen[D]);
  const auto below = static_cast<std::int64_t>(scaled);
  const double fraction = scaled - static_cast<double>(below);
  if (!(std::abs(fraction - 0.5) > 4.5e-16 * (scaled + 1.0))) return nullptr;
  auto units = below + (fraction > 0.5 ? 1 : 0);
  if (units == kPowersOfTen[D]) {
    ++integer;
    units = 0;
  }
  if (value < 0 && (integer != 0 || units != 0)) *out++ = '-';  // never "-0.000"
  out = std::to_chars(out, out + 17, integer).ptr;
  if constexpr (D > 0) {
    *out++ = '.';
    writeDigits(out + D, static_cast<std::uint64_t>(units), D);
    out += D;
  }
  return out;
}

/// writeFixedFast<0> … writeFixedFast<12>, by number of decimals.
template <std::size_t... D>
constexpr std::array<char* (*)(char*, double), sizeof...(D)> fastPaths(std::index_sequence<D...>) {
  return {&writeFixedFast<static_cast<int>(D)>...};
}
constexpr auto kFastPaths = fastPaths(std::make_index_sequence<std::size(kPowersOfTen)>());

}  // namespace

char* writeFixed(char* out, double value, int decimals) {
  char* fast = decimals >= 0 && decimals < static_cast<int>(kFastPaths.size()) ? kFastPaths[decimals](out, value) : nullptr;
  if (fast) return fast;
  const auto result = std::to_chars(out, out + kFixedChars, value, std::chars_format::fixed, decimals);
  if (result.ec != std::errc()) {  // |value| too large for fixed notation in 64 chars
    return std::to_chars(out, out + kFixedChars, value).ptr;
  }
  // "-0.000" is zero.
  const std::string_view text(out, static_cast<std::size_t>(result.ptr - out));
  if (text.front() == '-' && text.find_first_not_of("-0.") == std::string_view::npos) {
    std::memmove(out, out + 1, text.size() - 1);
    return result.ptr - 1;
  }
  return result.ptr;
}

void appendFixed(std::string& out, double value, int decimals) {
  char buffer[kFixedChars];
  out.append(buffer, static_cast<std::size_t>(writeFixed(buffer, value, decimals) - buffer));
}

}  // namespace sea_target_geolocation
