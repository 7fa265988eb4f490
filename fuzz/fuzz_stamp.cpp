// libFuzzer: number and stamp parsing (both stamp forms of docs/formats.md). Numbers parse
// strictly (non-finite values only from the spellings nan/inf, which parse so that
// validation can say what is wrong with them); a stamp that parses is finite and
// prints back to one that parses to the same microsecond.
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

#include "sea_target_geolocation/io/csv.h"
#include "sea_target_geolocation/core/numbers.h"
#include "sea_target_geolocation/io/stream_csv.h"
#include "sea_target_geolocation/core/streams.h"

using namespace sea_target_geolocation;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  if (const auto v = parseNumber(text); v && !std::isfinite(*v)) {
    std::string lower;
    for (char c : text) lower += static_cast<char>(c >= 'A' && c <= 'Z' ? c + 32 : c);
    if (lower.find("nan") == std::string::npos && lower.find("inf") == std::string::npos) __builtin_trap();
  }
  if (const auto t = parseStamp(text)) {
    if (!std::isfinite(*t)) __builtin_trap();
    if (*t >= 0 && *t < 1e11) {
      std::string printed;
      appendStamp(printed, *t);
      const auto again = parseStamp(printed);
      if (!again || std::abs(*again - *t) > 1e-6 + 1e-15 * std::abs(*t)) __builtin_trap();
    }
  }
  return 0;
}
