#include "sea_target_geolocation/core/numbers.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <utility>

namespace sea_target_geolocation {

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
    const auto digitsFrom = [&p, end, &m] {  // the digits at p, into m; their count
      const char* const first = p;
      for (; p != end && static_cast<unsigned>(*p - '0') < 10u; ++p) m = m * 10 + static_cast<std::uint64_t>(*p - '0');
      return static_cast<int>(p - first);
    };
    int digits = digitsFrom(), decimals = -1;  // decimals: digits after '.', -1 without one
    if (p != end && *p == '.') {
      ++p;
      decimals = digitsFrom();
      digits += decimals;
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

std::string fixed(double value, int decimals) {
  std::string text;
  appendFixed(text, value, decimals);
  return text;
}

std::string isoTime(double stamp, int decimals) {
  decimals = std::clamp(decimals, 0, 6);
  // Round once, in whole units of the last decimal, so that 59.9996 s never prints as 60.
  const double scale = std::pow(10.0, decimals);
  const double units = std::round(stamp * scale);
  const double whole = std::floor(units / scale);
  const auto fraction = static_cast<std::int64_t>(units - whole * scale);
  const std::time_t t = static_cast<std::time_t>(whole);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char text[48];
  std::size_t n = 0;
  const int year = tm.tm_year + 1900;
  if (year >= 1000 && year <= 9999) {  // YYYY-MM-DDTHH:MM:SS, digit by digit
    char* const p = text;
    writeDigits(p + 4, static_cast<std::uint64_t>(year), 4);
    const int fields[] = {tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec};
    const char separators[] = {'-', '-', 'T', ':', ':'};
    for (int k = 0; k < 5; ++k) {
      p[4 + 3 * k] = separators[k];
      writeDigits(p + 7 + 3 * k, static_cast<std::uint64_t>(fields[k]), 2);
    }
    n = 19;
  } else {
    n = std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%S", &tm);
  }
  if (decimals > 0 && fraction >= 0 && static_cast<double>(fraction) < scale) {
    text[n++] = '.';
    writeDigits(text + n + decimals, static_cast<std::uint64_t>(fraction), decimals);
    n += static_cast<std::size_t>(decimals);
  } else if (decimals > 0) {
    n += static_cast<std::size_t>(std::snprintf(text + n, sizeof text - n, ".%0*lld", decimals,
                                                static_cast<long long>(fraction)));
  }
  text[n++] = 'Z';
  return std::string(text, n);
}

DegreesMinutes degreesMinutes(double deg, bool latitude, int decimals) {
  const char hemisphere = latitude ? (deg < 0 ? 'S' : 'N') : (deg < 0 ? 'W' : 'E');
  // Rounded in minutes first, so that 59.99996′ carries into the degrees.
  const double scale = std::pow(10.0, decimals);
  const double minutes_total = std::round(std::fabs(deg) * 60.0 * scale) / scale;
  const double degrees = std::floor(minutes_total / 60.0);
  return {static_cast<int>(degrees), minutes_total - degrees * 60.0, hemisphere};
}

std::string degreesDecimalMinutes(double deg, bool latitude, int decimals) {
  const DegreesMinutes dm = degreesMinutes(deg, latitude, decimals);
  std::string out = std::to_string(dm.degrees) + "\u00b0 ";
  if (dm.minutes < 10.0) out += '0';
  appendFixed(out, dm.minutes, decimals);
  out += "' ";
  out += dm.hemisphere;
  return out;
}

}  // namespace sea_target_geolocation
