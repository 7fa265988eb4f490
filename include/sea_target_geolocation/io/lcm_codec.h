/**
 * @file lcm_codec.h
 * @brief The LCM types of lcm/ (docs/formats.md): one message decoded (checked before the
 * generated decoder allocates) and encoded, the fingerprints that name a message's
 * type, and the channels the live bridge and the writers use.
 */
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "sea_target_geolocation/core/maybe.h"
#include "sea_target_geolocation/core/pose.h"
#include "sea_target_geolocation/core/streams.h"

namespace sea_target_geolocation {

/// One detections_t message: the image's stamp and frame (also when it saw nothing)
/// and its detections.
struct DetectionImage {
  double stamp = 0.0;
  std::int64_t frame = 0;
  std::vector<Detection> detections;
};

/// The channels the live bridge subscribes and the writers use.
struct LcmChannels {
  std::string ins = "INS";
  std::string pod = "POD";
  std::string detections = "DETECTIONS";
};

/// LCM type names as lcm-gen knows them, and the 8-byte fingerprints every encoded
/// message of that type starts with.
namespace lcm_types {
constexpr const char* kIns = "seageo_lcm.ins_t";
constexpr const char* kPod = "seageo_lcm.pod_t";
constexpr const char* kDetections = "seageo_lcm.detections_t";
std::int64_t insFingerprint();
std::int64_t podFingerprint();
/// seageo_lcm.gimbal3_t: a three-axis pod on the pod channel (pod_t + roll_deg).
std::int64_t gimbal3Fingerprint();
std::int64_t detectionsFingerprint();
/// seageo_lcm.ranged_detections_t: detections with laser ranges (detections_t + range_m).
std::int64_t rangedDetectionsFingerprint();
/// The type name for the fingerprint a message starts with, or "unknown type".
std::string typeOf(std::string_view data);
}  // namespace lcm_types

/// Microseconds ↔ seconds. The division is correctly rounded, so a stamp read from a
/// log equals the same stamp parsed from its CSV text with six decimals.
inline double secondsFromUtime(std::int64_t utime) { return static_cast<double>(utime) / 1e6; }
std::int64_t utimeFromSeconds(double seconds);

/**
 * @brief Decoding of one message of each type, shared by the log reader and the live
 * LCM bridge: the message, or why not (wrong size or fingerprint, a detections count
 * that does not fit the message — checked before the generated decoder sizes its
 * arrays from it).
 */
Maybe<InsSample> decodeIns(const void* data, std::size_t size);
Maybe<PodSample> decodePod(const void* data, std::size_t size);
Maybe<DetectionImage> decodeDetections(const void* data, std::size_t size);

/// The inverse of the decoders: one message's bytes (the log writer and the tests
/// that publish over LCM use these).
std::vector<std::uint8_t> encodeIns(const InsSample& sample);
std::vector<std::uint8_t> encodePod(const PodSample& sample);
/// One image: @p detections all share its stamp and frame (they must not be empty
/// unless @p stamp and @p frame say which image saw nothing). @p ranged: as
/// ranged_detections_t (a flight whose pod ranges; 0 for a detection without a range).
std::vector<std::uint8_t> encodeDetections(double stamp, std::int64_t frame, const Detection* detections,
                                           std::size_t count, bool ranged = false);

}  // namespace sea_target_geolocation
