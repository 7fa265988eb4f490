/**
 * @file lcm_log.h
 * @brief LCM log files (as written by lcm-logger) as pipeline input and simulator
 * output: channels INS, POD, DETECTIONS carrying the types of lcm/ (SPEC §4).
 */
#pragma once

#include <cstdint>
#include <string>

#include "sea_target_geolocation/simulator.h"
#include "sea_target_geolocation/streams.h"

namespace sea_target_geolocation {

/// One detections_t message: the image's stamp and frame (also when it saw nothing)
/// and its detections.
struct DetectionImage {
  double stamp = 0.0;
  std::int64_t frame = 0;
  std::vector<Detection> detections;
};

struct LcmChannels {
  std::string ins = "INS";
  std::string pod = "POD";
  std::string detections = "DETECTIONS";
};

/// Microseconds ↔ seconds. The division is correctly rounded, so a stamp read from a
/// log equals the same stamp parsed from its CSV text with six decimals.
inline double secondsFromUtime(std::int64_t utime) { return static_cast<double>(utime) / 1e6; }
std::int64_t utimeFromSeconds(double seconds);

/**
 * @brief Decoding of one message of each type, shared by the log reader and the live
 * LCM bridge. Empty when it decoded, else why not: wrong size or fingerprint, a
 * detections count that does not fit the message (checked before the generated
 * decoder sizes its arrays from it).
 */
std::string decodeIns(const void* data, std::size_t size, InsSample& out);
std::string decodePod(const void* data, std::size_t size, PodSample& out);
std::string decodeDetections(const void* data, std::size_t size, DetectionImage& out);

/// The inverse of the decoders: one message's bytes (the simulator's log writer and
/// the tests that publish over LCM use these).
std::vector<std::uint8_t> encodeIns(const InsSample& sample);
std::vector<std::uint8_t> encodePod(const PodSample& sample);
/// One image: @p detections all share its stamp and frame (they must not be empty
/// unless @p stamp and @p frame say which image saw nothing).
std::vector<std::uint8_t> encodeDetections(double stamp, std::int64_t frame, const Detection* detections,
                                           std::size_t count);

/**
 * @brief Reads a log. Events that do not decode, or decode to a detections_t whose
 * arrays disagree with its count, are reported in the rejected lists ("log event N:
 * …"), never dropped silently; other channels are ignored. Throws std::runtime_error
 * when the file cannot be opened.
 */
RecordedStreams readLcmLog(const std::string& path, const LcmChannels& channels = LcmChannels());

/// Writes the streams of a flight as an LCM log, events in time order.
void writeLcmLog(const std::string& path, const std::vector<InsSample>& ins, const std::vector<PodSample>& pod,
                 const std::vector<Detection>& detections, const LcmChannels& channels = LcmChannels());

}  // namespace sea_target_geolocation
