// libFuzzer: the stream CSV readers (docs/formats.md). Built once per file kind
// (SEAGEO_FUZZ_KIND = ins, pod, detections, truth). Every data row comes back either as
// a sample/record or as a refusal with a reason; accepted samples pass sampleProblem();
// no field of a failed detection that reaches an output holds a byte that is not
// printable; a malformed file is a CsvError, nothing else.
#include <cstdint>

#include "fuzz_support.h"
#include "sea_target_geolocation/io/csv.h"
#include "sea_target_geolocation/io/stream_csv.h"
#include "sea_target_geolocation/core/streams.h"
#include "sea_target_geolocation/io/truth.h"
#include "sea_target_geolocation/core/validation.h"

using namespace sea_target_geolocation;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = fuzz::writeInput(data, size, ".csv");
  try {
    RecordedStreams streams;
#if SEAGEO_FUZZ_KIND == 1
    readInsCsv(path, streams);
    for (const InsSample& s : streams.ins) {
      if (sampleProblem(s)) __builtin_trap();
    }
    for (const RejectedRow& r : streams.rejected_ins.examples) if (r.why.empty()) __builtin_trap();
#elif SEAGEO_FUZZ_KIND == 2
    readPodCsv(path, streams);
    for (const PodSample& s : streams.pod) {
      if (sampleProblem(s)) __builtin_trap();
    }
    for (const RejectedRow& r : streams.rejected_pod.examples) if (r.why.empty()) __builtin_trap();
#elif SEAGEO_FUZZ_KIND == 3
    for (const DetectionRecord& r : readDetectionsCsv(path)) {
      if (r.parsed()) {
        fuzz::requireFinite(r.detection.stamp);
      } else if (r.parseError().empty()) {
        __builtin_trap();  // a failed row says why
      } else {
        for (const auto& key : r.failure->raw_keys) {
          for (const char c : key) {
            if (c >= 0 && c < 0x20) __builtin_trap();  // nothing binary into an output field
          }
        }
      }
    }
#elif SEAGEO_FUZZ_KIND == 4
    const TruthTable truth = readTruthCsv(path);
    (void)truth.at(1, 1682906400.0);
#else
#error "SEAGEO_FUZZ_KIND: 1 ins, 2 pod, 3 detections, 4 truth"
#endif
  } catch (const CsvError&) {
    // a file that is not a stream of this kind: the documented refusal
  }
  return 0;
}
