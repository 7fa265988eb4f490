// libFuzzer: LCM messages through the bridge's own path (LcmReceiver::onMessage:
// decode, validate, count, hand on). The first byte picks the channel. Whatever the
// bytes, a message is handed on with valid values or rejected with a reason, and a
// detections count never allocates beyond what the message holds.
#include <cstdint>
#include <cstdlib>

#include "sea_target_geolocation/geometry/geolocator.h"
#include "sea_target_geolocation/io/lcm_codec.h"
#include "sea_target_geolocation/io/lcm_receiver.h"
#include "sea_target_geolocation/core/validation.h"

using namespace sea_target_geolocation;

namespace {

std::size_t g_size = 0;  // bytes of the message being handed in

LcmReceiver& receiver() {
  static LcmReceiver r("memq://", LcmChannels(), [] {
    LcmReceiver::Handlers h;
    h.ins = [](const InsSample& s) {
      if (invalidIns(s.pose) || !(s.stamp > 0)) std::abort();  // passed on, so it must be valid
    };
    h.pod = [](const PodSample& s) {
      if (invalidPod(s.pod) || !(s.stamp > 0)) std::abort();
    };
    h.detections = [](DetectionImage&& image) {
      if (image.detections.size() * 24 > g_size) std::abort();
    };
    h.rejected = [](const std::string&, const std::string& why) {
      if (why.empty()) std::abort();
    };
    return h;
  }());
  return r;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* channels[] = {"INS", "POD", "DETECTIONS"};
  g_size = size - 1;
  receiver().onMessage(data + 1, size - 1, channels[data[0] % 3]);
  return 0;
}
