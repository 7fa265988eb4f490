/**
 * @file klv.h
 * @brief MISB ST 0601 "UAS Datalink Local Set" KLV: the packets full-motion video
 * carries its pose in, read and written by our own code (SMPTE ST 336 framing, BER
 * lengths and BER-OID tags, the 16-bit checksum of tag 1, the standard's integer
 * mappings and ST 1201 IMAPB). Which tag goes where in the locator: README, "MISB ST
 * 0601".
 */
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <memory>
#include <string>
#include <vector>

namespace sea_target_geolocation {
namespace klv {

/// The universal label every ST 0601 packet starts with.
constexpr std::array<std::uint8_t, 16> kUasLocalSetKey{0x06, 0x0E, 0x2B, 0x34, 0x02, 0x0B, 0x01, 0x01,
                                                       0x0E, 0x01, 0x03, 0x01, 0x01, 0x00, 0x00, 0x00};

/// The items of one packet that the locator uses; absent when the packet does not
/// carry the tag or carries its error value ("out of range").
struct UasPacket {
  std::optional<std::uint64_t> time_us;  ///< tag 2: microseconds since 1970 (UTC, no leap seconds)
  std::optional<double> platform_heading_deg, platform_pitch_deg, platform_roll_deg;  ///< 5, 6 / 90, 7 / 91
  std::optional<double> sensor_lat_deg, sensor_lon_deg;                               ///< 13, 14
  std::optional<double> sensor_msl_m, sensor_hae_m;                                   ///< 15, 75 / 104
  std::optional<double> hfov_deg, vfov_deg;                                           ///< 16, 17
  std::optional<double> relative_azimuth_deg, relative_elevation_deg, relative_roll_deg;  ///< 18, 19, 20
  std::optional<double> slant_range_m;                                                ///< 21
  std::optional<double> frame_lat_deg, frame_lon_deg, frame_msl_m, frame_hae_m;       ///< 23, 24, 25, 78
  /// Tags 26–33: the corners' latitude and longitude offsets from the frame centre.
  std::array<std::optional<double>, 4> corner_dlat_deg, corner_dlon_deg;
  std::optional<int> version;  ///< tag 65
  int unknown_tags = 0;        ///< items skipped: tags we do not read, or a known tag of a wrong length
};

/// What reading a byte stream found, besides the packets.
struct ReadStats {
  std::uint64_t packets = 0;           ///< ST 0601 packets whose checksum held
  std::uint64_t bad_checksum = 0;      ///< ST 0601 packets refused: checksum wrong or missing
  std::uint64_t malformed = 0;         ///< ST 0601 packets refused: an item runs past the set
  std::uint64_t other_sets = 0;        ///< other SMPTE KLV sets skipped (security, VMTI, …)
  std::uint64_t skipped_bytes = 0;     ///< bytes that began no KLV set (resynchronised past)
  std::uint64_t truncated_bytes = 0;   ///< a last set cut short
  /// Places where a transport stream's continuity counters show transport packets of
  /// a KLV stream lost.
  std::uint64_t continuity_gaps = 0;
  std::vector<std::string> notes;      ///< the first problems, "byte N: why"
};

/// One packet read, with where it began.
struct ReadPacket {
  std::uint64_t offset = 0;
  UasPacket packet;
};

/**
 * @brief Every ST 0601 packet of @p data in order. A packet whose checksum fails or
 * whose items do not fit is counted in @p stats and not returned; bytes between sets
 * are skipped to the next universal label; other SMPTE sets are skipped by their
 * length. Never throws on content.
 */
std::vector<ReadPacket> readPackets(const std::uint8_t* data, std::size_t size, ReadStats& stats);

/// The packets of a file: raw KLV, or MPEG-TS (by its 0x47 sync bytes), whose KLV
/// data streams are demultiplexed with libavformat. Throws InputError when the file
/// cannot be read or a transport stream holds no KLV data stream.
std::vector<ReadPacket> readFile(const std::string& path, ReadStats& stats);

/// A picture of a transport stream's video, decoded (TransportStreamReader with video).
struct VideoFrame {
  double stamp = 0.0;  ///< s since 1970 on the KLV clock (TransportStreamReader::frames)
  int width = 0, height = 0;
  bool damaged = false;  ///< the decoder concealed lost data in it
  std::vector<std::uint8_t> bgr;  ///< width × height × 3 bytes, blue first, rows from the top
};

/// What reading a transport stream's video found.
struct VideoStats {
  std::uint64_t frames = 0;     ///< pictures decoded and stamped (damaged ones included)
  std::uint64_t damaged = 0;    ///< of them, pictures the decoder concealed lost data in
  std::uint64_t unstamped = 0;  ///< pictures dropped: no KLV time stamp had come yet to place them
  std::uint64_t refused = 0;    ///< packets the decoder refused, pictures it could not convert
  std::string problem;          ///< why there is no video: no video stream, no decoder for it
};

/**
 * @brief A transport stream read as it comes (the KlvBridge): libavformat opens @p url —
 * `udp://HOST:PORT` (its UDP protocol; add `?timeout=US` to give up after that silence) or
 * a file — and each PES packet of its KLV data streams is read into its ST 0601 packets;
 * with video, its first video stream is decoded (libavcodec, any codec it has) into BGR
 * pictures (libswscale).
 * A PES packet that libavformat flags corrupt (transport packets lost) or whose sets fail
 * their checksum is counted, never returned. Throws InputError when @p url cannot be opened
 * or holds no KLV data stream; after that, never on content.
 */
class TransportStreamReader {
 public:
  /// With @p video, the stream's first video stream is decoded too (frames()).
  explicit TransportStreamReader(const std::string& url, bool video = false);
  ~TransportStreamReader();
  TransportStreamReader(const TransportStreamReader&) = delete;
  TransportStreamReader& operator=(const TransportStreamReader&) = delete;
  /// The packets of the next KLV PES packet into @p out (cleared first; empty for a packet
  /// of another stream); false at the end: end of file, the timeout, or a read error.
  bool next(std::vector<ReadPacket>& out);
  const ReadStats& stats() const { return stats_; }
  /// KLV PES packets flagged corrupt by the demultiplexer (their datagrams were lost).
  std::uint64_t corrupt() const { return corrupt_; }
  /// Packets missing between those read, by their precision time stamps (tag 2): a gap of
  /// n times the shortest spacing seen is n − 1 packets lost (a pod sends at a fixed rate;
  /// a datagram lost whole takes its packets with it, and the demultiplexer never sees them).
  std::uint64_t missing() const { return missing_; }

  /// With video: the pictures the last next() completed, stamped on the KLV clock — a
  /// picture's presentation time plus (tag 2 − presentation time) of the latest KLV
  /// packet (MISB ST 0604: synchronous metadata shares its picture's presentation time).
  /// Taken by the caller (moved from); after next() returned false, the decoder's last.
  std::vector<VideoFrame>& frames() { return frames_; }
  const VideoStats& videoStats() const { return video_stats_; }

 private:
  void countMissing(const std::vector<ReadPacket>& packets);
  void readKlv(double pts_s, std::vector<ReadPacket>& out);
  void readVideo(bool end);
  void stamp(VideoFrame& picture);
  struct State;
  std::unique_ptr<State> state_;
  ReadStats stats_;
  std::uint64_t corrupt_ = 0, missing_ = 0;
  std::optional<std::uint64_t> last_us_, spacing_us_;
  std::vector<VideoFrame> frames_;
  VideoStats video_stats_;
};

/// A grey video to mux beside the KLV: one picture per KLV packet, presented with it.
struct VideoTrack {
  int width = 0, height = 0;
  double nominal_hz = 30.0;  ///< the rate the MPEG-2 sequence header states (the nearest it knows)
  /// Draws picture @p index (of the packet of that index) into @p luma: width × height
  /// bytes of Y' (BT.601's limited range: 16 black, 235 white), rows from the top.
  std::function<void(std::size_t index, std::vector<std::uint8_t>& luma)> draw;
};

/// An MPEG-TS file (libavformat's muxer) with one KLV data stream holding @p packets,
/// presented at @p stamps (seconds, one per packet), and with @p video an MPEG-2 video
/// stream of its pictures at the same presentation times. Throws std::runtime_error.
void writeTransportStream(const std::string& path, const std::vector<std::vector<std::uint8_t>>& packets,
                          const std::vector<double>& stamps, const VideoTrack* video = nullptr);

/// The checksum of tag 1 over @p size bytes (universal label to the checksum's
/// length byte): the 16-bit sum of the bytes, even-indexed ones shifted left by 8.
std::uint16_t checksum(const std::uint8_t* data, std::size_t size);

/// One packet, every item of @p packet that is set (tag 2 first, the checksum last),
/// with the standard's mappings; values outside a tag's range are clamped to it.
std::vector<std::uint8_t> encode(const UasPacket& packet);

/// ST 1201 IMAPB of @p bytes bytes over [@p lo, @p hi]: the value, or nothing for
/// the reserved (special-value) codes. Exposed for tests.
std::optional<double> imapbDecode(std::uint64_t code, int bytes, double lo, double hi);
std::uint64_t imapbEncode(double value, int bytes, double lo, double hi);

}  // namespace klv
}  // namespace sea_target_geolocation
