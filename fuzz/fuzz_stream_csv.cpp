// libFuzzer: the stream CSV readers (SPEC §4). Built once per file kind
// (SEAGEO_FUZZ_KIND = ins, pod, detections, truth). Every data row comes back either as
// a sample/record or as a rejection with a reason; accepted samples are finite; a
// malformed file is a CsvError, nothing else.
#include <cstdint>

#include "fuzz_support.h"
#include "sea_target_geolocation/csv.h"
#include "sea_target_geolocation/streams.h"

using namespace sea_target_geolocation;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = fuzz::writeInput(data, size, ".csv");
  try {
    std::vector<RejectedRow> rejected;
#if SEAGEO_FUZZ_KIND == 1
    for (const InsSample& s : readInsCsv(path, rejected)) {
      for (double v : {s.stamp, s.pose.lat_deg, s.pose.lon_deg, s.pose.height_m, s.pose.heading_deg, s.pose.pitch_deg,
                       s.pose.roll_deg}) {
        fuzz::requireFinite(v);
      }
    }
    for (const RejectedRow& r : rejected) if (r.why.empty()) __builtin_trap();
#elif SEAGEO_FUZZ_KIND == 2
    for (const PodSample& s : readPodCsv(path, rejected)) {
      for (double v : {s.stamp, s.pod.pan_deg, s.pod.tilt_deg, s.pod.focal_mm}) fuzz::requireFinite(v);
    }
    for (const RejectedRow& r : rejected) if (r.why.empty()) __builtin_trap();
#elif SEAGEO_FUZZ_KIND == 3
    for (const DetectionRecord& r : readDetectionsCsv(path)) {
      if (r.parsed()) {
        fuzz::requireFinite(r.detection.stamp);
      } else if (r.parseError().empty()) {
        __builtin_trap();  // a failed row says why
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
