/**
 * @file text.h
 * @brief Text that came from outside: interned reasons, fields made safe to copy into
 * an output, and quotes of bad input for messages.
 */
#pragma once

#include <string>
#include <string_view>

namespace sea_target_geolocation {

/**
 * @brief A copy of @p text that lives until the program ends, the same pointer for
 * the same text (thread-safe). For reasons built at run time (a column name in a
 * parse error) that travel as `const char*` like the static ones; only for the small,
 * bounded set of such reasons, never for values read from a file.
 */
const char* internText(std::string_view text);

/**
 * @brief @p field as it may be copied into an output field: kept when it is printable
 * text (ASCII without quotes or control bytes, or well-formed UTF-8) of at most
 * @p max_length bytes, else empty.
 */
std::string_view printableField(std::string_view field, std::size_t max_length = 64);

/// @p text quoted for a message: control and non-ASCII bytes as \xNN, cut after
/// @p max_length bytes with "…".
std::string quotedForMessage(std::string_view text, std::size_t max_length = 40);

/// @p text for XML character data or a quoted attribute: & < > " as entities.
std::string xmlEscaped(std::string_view text);

}  // namespace sea_target_geolocation
