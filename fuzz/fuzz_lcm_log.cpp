// libFuzzer: LCM log files through our reader: resynchronisation after
// damage, lengths checked against the bytes there are, streams chosen by type. Any
// bytes end in an InputError or in streams whose samples are all valid, detections
// that parsed or carry a reason, and damage counts within the file.
#include <cstdint>

#include "fuzz_support.h"
#include "sea_target_geolocation/io/lcm_log.h"
#include "sea_target_geolocation/core/validation.h"

using namespace sea_target_geolocation;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = fuzz::writeInput(data, size, ".lcmlog");
  try {
    const auto input = openLcmLog(path);
    const RecordedStreams& s = input->streams;
    for (const auto& x : s.ins) {
      if (sampleProblem(x)) __builtin_trap();
    }
    for (const auto& x : s.pod) {
      if (sampleProblem(x)) __builtin_trap();
    }
    if (s.damage.skipped_bytes + s.damage.truncated_bytes > size) __builtin_trap();
    const auto detections = input->detections();
    while (const DetectionRecord* r = detections->next()) {
      if (!r->parsed() && r->parseError().empty()) __builtin_trap();
      if (r->parsed()) fuzz::requireFinite(r->detection.stamp);
    }
  } catch (const InputError&) {
  }
  return 0;
}
