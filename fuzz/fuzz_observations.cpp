// libFuzzer: the observations reader of `seageo locate --input` and `seageo calibrate`
// (points with surveyed truth). Rows parse or carry a reason; a malformed file is a
// CsvError.
#include <cstdint>

#include "sea_target_geolocation/io/csv.h"
#include "sea_target_geolocation/io/observations.h"

using namespace sea_target_geolocation;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (bool require_truth : {false, true}) {
    try {
      CsvReader reader = CsvReader::fromText(text, "fuzz");
      for (const ObservationRecord& r : readObservations(reader, require_truth)) (void)r;
    } catch (const CsvError&) {
    }
  }
  return 0;
}
