// libFuzzer: MISB ST 0601 KLV through our reader: BER lengths and tags
// checked against the bytes there are, the checksum, resynchronisation. Any bytes
// give packets whose values are finite and within their tags' ranges, counts that
// add up within the input, and the same packets when re-encoded and read again.
#include <cmath>
#include <cstdint>

#include "sea_target_geolocation/io/klv.h"

using namespace sea_target_geolocation;

namespace {

void requireWithin(const std::optional<double>& v, double lo, double hi) {
  if (v && !(std::isfinite(*v) && *v >= lo && *v <= hi)) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  klv::ReadStats stats;
  const auto packets = klv::readPackets(data, size, stats);
  if (packets.size() != stats.packets) __builtin_trap();
  if (stats.skipped_bytes + stats.truncated_bytes > size) __builtin_trap();
  if (16 * (stats.packets + stats.bad_checksum + stats.malformed + stats.other_sets) > size + 16) __builtin_trap();
  for (const auto& r : packets) {
    const klv::UasPacket& k = r.packet;
    if (r.offset + 16 > size) __builtin_trap();
    requireWithin(k.platform_heading_deg, 0.0, 360.0);
    requireWithin(k.platform_pitch_deg, -90.0, 90.0);
    requireWithin(k.platform_roll_deg, -90.0, 90.0);
    requireWithin(k.sensor_lat_deg, -90.0, 90.0);
    requireWithin(k.sensor_lon_deg, -180.0, 180.0);
    requireWithin(k.sensor_msl_m, -900.0, 19000.0);
    requireWithin(k.sensor_hae_m, -900.0, 40000.0);
    requireWithin(k.hfov_deg, 0.0, 180.0);
    requireWithin(k.relative_azimuth_deg, 0.0, 360.0);
    requireWithin(k.relative_elevation_deg, -180.0, 180.0);
    requireWithin(k.relative_roll_deg, 0.0, 360.0);
    requireWithin(k.slant_range_m, 0.0, 5e6);
    // Re-encoded, a packet reads back as one packet with the same time.
    const auto bytes = klv::encode(k);
    klv::ReadStats again;
    const auto back = klv::readPackets(bytes.data(), bytes.size(), again);
    if (back.size() != 1 || back[0].packet.time_us != k.time_us) __builtin_trap();
  }
  return 0;
}
