/**
 * @file numbers.h
 * @brief Numbers and time stamps as our files write them (docs/formats.md): strict parsing
 * (decimal numbers, Unix seconds or ISO dates in UTC) and fixed-decimal formatting,
 * both correctly rounded and bit-compatible with std::from_chars / std::to_chars.
 */
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace sea_target_geolocation {

/// Strict decimal number: optional sign, digits, `.`, exponent; also `nan` and
/// `inf` (which the validation later rejects with a status). No trailing text.
std::optional<double> parseNumber(std::string_view text);

/**
 * @brief A time stamp as seconds since the Unix epoch (UTC): either a decimal number
 * or `YYYY-MM-DD HH:MM:SS[.fff…]` with `T` allowed for the space and an optional `Z`.
 * Nothing for malformed text or impossible dates.
 */
std::optional<double> parseStamp(std::string_view text);

/// Appends @p value with @p decimals fixed decimals (no exponent, no NaN: callers
/// only pass finite numbers), correctly rounded like std::to_chars.
void appendFixed(std::string& out, double value, int decimals);
/// The same as a new string.
std::string fixed(double value, int decimals);
/// The same into @p out, which must have kFixedChars bytes of room; returns the end.
char* writeFixed(char* out, double value, int decimals);
constexpr std::size_t kFixedChars = 64;

/// A time stamp as ISO 8601 UTC, `YYYY-MM-DDTHH:MM:SS[.fff]Z` with @p decimals
/// decimals of the second (0–6), correctly rounded.
std::string isoTime(double stamp, int decimals = 0);

/// An angle split into whole degrees and minutes rounded to @p decimals (59.99996′
/// carries into the degrees), with its hemisphere letter (N/S or E/W).
struct DegreesMinutes {
  int degrees;
  double minutes;
  char hemisphere;
};
DegreesMinutes degreesMinutes(double deg, bool latitude, int decimals);

/// An angle as crews read it, degrees and decimal minutes with the hemisphere:
/// `38° 51.6000' N` (@p latitude) or `121° 38.4000' E`, minutes with @p decimals.
std::string degreesDecimalMinutes(double deg, bool latitude, int decimals = 4);

}  // namespace sea_target_geolocation
