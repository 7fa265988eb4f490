#include "sea_target_geolocation/io/klv.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <type_traits>

#include "sea_target_geolocation/core/streams.h"

#include "libav.h"

namespace sea_target_geolocation {
namespace klv {

namespace {

// --- The standard's integer mappings (ST 0601 §6, per tag) ------------------------

/// An unsigned integer of @p bytes bytes over [lo, hi]: lo + code·(hi − lo)/(2^n − 1).
struct Unsigned {
  int bytes;
  double lo, hi;
};
/// A signed integer of @p bytes bytes over ±range: code·range/(2^(n−1) − 1); the
/// most negative code is the standard's error value ("out of range").
struct Signed {
  int bytes;
  double range;
};

constexpr Unsigned kHeading{2, 0.0, 360.0};
constexpr Signed kPitch{2, 20.0};
constexpr Signed kRoll{2, 50.0};
constexpr Signed kLatitude{4, 90.0};
constexpr Signed kLongitude{4, 180.0};
constexpr Unsigned kAltitude{2, -900.0, 19000.0};
constexpr Unsigned kFieldOfView{2, 0.0, 180.0};
constexpr Unsigned kAzimuth{4, 0.0, 360.0};  // also the relative roll
constexpr Signed kElevation{4, 180.0};
constexpr Unsigned kSlantRange{4, 0.0, 5e6};
constexpr Signed kCornerOffset{2, 0.075};
constexpr Signed kFullAngle{4, 90.0};  // tags 90, 91
// Tag 104, sensor ellipsoid height extended: IMAPB(−900, 40 000), 3 bytes here.
constexpr double kExtendedLo = -900.0, kExtendedHi = 40000.0;
constexpr int kExtendedBytes = 3;

double maxCode(int bytes) { return std::ldexp(1.0, 8 * bytes) - 1.0; }

std::uint64_t bigEndian(const std::uint8_t* p, int n) {
  std::uint64_t v = 0;
  for (int k = 0; k < n; ++k) v = v << 8 | p[k];
  return v;
}

std::optional<double> decodeUnsigned(const Unsigned& m, const std::uint8_t* p) {
  return m.lo + static_cast<double>(bigEndian(p, m.bytes)) * (m.hi - m.lo) / maxCode(m.bytes);
}

std::optional<double> decodeSigned(const Signed& m, const std::uint8_t* p) {
  const std::uint64_t raw = bigEndian(p, m.bytes);
  const std::uint64_t sign = std::uint64_t{1} << (8 * m.bytes - 1);
  if (raw == sign) return std::nullopt;  // the error value
  const auto code = static_cast<std::int64_t>(raw ^ sign) - static_cast<std::int64_t>(sign);
  return static_cast<double>(code) * m.range / static_cast<double>(sign - 1);
}

void putBigEndian(std::vector<std::uint8_t>& out, std::uint64_t v, int n) {
  for (int k = n - 1; k >= 0; --k) out.push_back(static_cast<std::uint8_t>(v >> (8 * k)));
}

std::uint64_t encodeUnsigned(const Unsigned& m, double v) {
  const double scaled = std::round((std::clamp(v, m.lo, m.hi) - m.lo) / (m.hi - m.lo) * maxCode(m.bytes));
  return static_cast<std::uint64_t>(scaled);
}

std::uint64_t encodeSigned(const Signed& m, double v) {
  const double top = std::ldexp(1.0, 8 * m.bytes - 1) - 1.0;
  const auto code = static_cast<std::int64_t>(std::round(std::clamp(v, -m.range, m.range) / m.range * top));
  return static_cast<std::uint64_t>(code) & static_cast<std::uint64_t>(maxCode(m.bytes));
}

// --- BER lengths and BER-OID tags (SMPTE ST 336) ---------------------------------

/// A BER length at p (short form, or 0x80 | n then n bytes): its value and size.
bool readLength(const std::uint8_t* p, const std::uint8_t* end, std::uint64_t& length, std::size_t& used) {
  if (p >= end) return false;
  if (*p < 0x80) {
    length = *p;
    used = 1;
    return true;
  }
  const int n = *p & 0x7f;
  if (n == 0 || n > 8 || end - p < 1 + n) return false;
  length = bigEndian(p + 1, n);
  used = 1 + static_cast<std::size_t>(n);
  return true;
}

/// A BER-OID tag (7 bits a byte, high bit = more follow), at most 4 bytes.
bool readTag(const std::uint8_t* p, const std::uint8_t* end, std::uint32_t& tag, std::size_t& used) {
  tag = 0;
  for (std::size_t k = 0; k < 4 && p + k < end; ++k) {
    tag = tag << 7 | (p[k] & 0x7f);
    if (!(p[k] & 0x80)) {
      used = k + 1;
      return true;
    }
  }
  return false;
}

void putLength(std::vector<std::uint8_t>& out, std::uint64_t length) {
  if (length < 0x80) {
    out.push_back(static_cast<std::uint8_t>(length));
    return;
  }
  int n = 1;
  while (n < 8 && length >> (8 * n)) ++n;
  out.push_back(static_cast<std::uint8_t>(0x80 | n));
  putBigEndian(out, length, n);
}

void putTag(std::vector<std::uint8_t>& out, std::uint32_t tag) {
  std::uint8_t groups[4];
  int n = 0;
  do {
    groups[n++] = tag & 0x7f;
    tag >>= 7;
  } while (tag && n < 4);
  for (int k = n - 1; k >= 0; --k) out.push_back(static_cast<std::uint8_t>(groups[k] | (k > 0 ? 0x80 : 0)));
}

// --- One packet ------------------------------------------------------------------

/// A tag that is one number of a fixed length: its field and its mapping (IMAPA).
struct PlainItem {
  std::uint32_t tag;
  std::optional<double> UasPacket::*field;
  const Unsigned* as_unsigned;
  const Signed* as_signed;
};

const PlainItem kPlainItems[] = {
    {5, &UasPacket::platform_heading_deg, &kHeading, nullptr},
    {13, &UasPacket::sensor_lat_deg, nullptr, &kLatitude},
    {14, &UasPacket::sensor_lon_deg, nullptr, &kLongitude},
    {15, &UasPacket::sensor_msl_m, &kAltitude, nullptr},
    {16, &UasPacket::hfov_deg, &kFieldOfView, nullptr},
    {17, &UasPacket::vfov_deg, &kFieldOfView, nullptr},
    {18, &UasPacket::relative_azimuth_deg, &kAzimuth, nullptr},
    {19, &UasPacket::relative_elevation_deg, nullptr, &kElevation},
    {20, &UasPacket::relative_roll_deg, &kAzimuth, nullptr},
    {21, &UasPacket::slant_range_m, &kSlantRange, nullptr},
    {23, &UasPacket::frame_lat_deg, nullptr, &kLatitude},
    {24, &UasPacket::frame_lon_deg, nullptr, &kLongitude},
    {25, &UasPacket::frame_msl_m, &kAltitude, nullptr},
    {78, &UasPacket::frame_hae_m, &kAltitude, nullptr},
    {90, &UasPacket::platform_pitch_deg, nullptr, &kFullAngle},
    {91, &UasPacket::platform_roll_deg, nullptr, &kFullAngle},
};

/// Decodes one item into @p packet; false when a known tag has a length the standard
/// does not give it (the item is then ignored).
bool decodeItem(std::uint32_t tag, const std::uint8_t* v, std::uint64_t length, UasPacket& packet) {
  auto fits = [length](int n) { return length == static_cast<std::uint64_t>(n); };
  auto unsignedTo = [&](std::optional<double>& into, const Unsigned& m) {
    if (!fits(m.bytes)) return false;
    into = decodeUnsigned(m, v);
    return true;
  };
  auto signedTo = [&](std::optional<double>& into, const Signed& m) {
    if (!fits(m.bytes)) return false;
    into = decodeSigned(m, v);
    return true;
  };
  for (const PlainItem& item : kPlainItems) {
    if (item.tag != tag) continue;
    return item.as_unsigned ? unsignedTo(packet.*item.field, *item.as_unsigned)
                            : signedTo(packet.*item.field, *item.as_signed);
  }
  switch (tag) {
    case 2:
      if (!fits(8)) return false;
      packet.time_us = bigEndian(v, 8);
      return true;
    case 6:
      // The full-range tag 90 wins when a packet has both (ST 0601: the same quantity).
      if (packet.platform_pitch_deg && !fits(kPitch.bytes)) return false;
      if (packet.platform_pitch_deg) return true;
      return signedTo(packet.platform_pitch_deg, kPitch);
    case 7:
      if (packet.platform_roll_deg && !fits(kRoll.bytes)) return false;
      if (packet.platform_roll_deg) return true;
      return signedTo(packet.platform_roll_deg, kRoll);
    case 26: case 27: case 28: case 29: case 30: case 31: case 32: case 33: {
      const int corner = static_cast<int>(tag - 26) / 2;
      return signedTo(tag % 2 == 0 ? packet.corner_dlat_deg[corner] : packet.corner_dlon_deg[corner], kCornerOffset);
    }
    case 65:
      if (!fits(1)) return false;
      packet.version = v[0];
      return true;
    case 75:
      if (packet.sensor_hae_m) return fits(kAltitude.bytes);  // tag 104 was finer
      return unsignedTo(packet.sensor_hae_m, kAltitude);
    case 104:
      if (length < 1 || length > 8) return false;
      packet.sensor_hae_m = imapbDecode(bigEndian(v, static_cast<int>(length)), static_cast<int>(length), kExtendedLo,
                                        kExtendedHi);
      return true;
    default:
      ++packet.unknown_tags;
      return true;
  }
}

enum class SetResult { Ok, BadChecksum, Malformed };

/// The local set of @p length bytes at @p value, its packet starting at @p start.
SetResult decodeSet(const std::uint8_t* start, const std::uint8_t* value, std::uint64_t length, UasPacket& packet) {
  const std::uint8_t* end = value + length;
  // The checksum is the last item: tag 1, length 2, over everything before its value.
  if (length < 4 || end[-4] != 0x01 || end[-3] != 0x02) return SetResult::BadChecksum;
  const auto stored = static_cast<std::uint16_t>(end[-2] << 8 | end[-1]);
  if (checksum(start, static_cast<std::size_t>(end - 2 - start)) != stored) return SetResult::BadChecksum;
  // Tags 90/91 and 104 are preferred to 6/7 and 75: read them first.
  for (int pass = 0; pass < 2; ++pass) {
    for (const std::uint8_t* p = value; p < end - 4;) {
      std::uint32_t tag;
      std::size_t tag_size, length_size;
      std::uint64_t item_length;
      if (!readTag(p, end - 4, tag, tag_size) || !readLength(p + tag_size, end - 4, item_length, length_size)) {
        return SetResult::Malformed;
      }
      const std::uint8_t* v = p + tag_size + length_size;
      if (item_length > static_cast<std::uint64_t>(end - 4 - v)) return SetResult::Malformed;
      const bool preferred = tag == 90 || tag == 91 || tag == 104;
      if (pass == static_cast<int>(!preferred) && tag != 1) {
        if (!decodeItem(tag, v, item_length, packet)) ++packet.unknown_tags;
      }
      p = v + item_length;
    }
  }
  return SetResult::Ok;
}

bool isSmpteKey(const std::uint8_t* p, const std::uint8_t* end) {
  return end - p >= 16 && p[0] == 0x06 && p[1] == 0x0E && p[2] == 0x2B && p[3] == 0x34;
}

}  // namespace

std::uint16_t checksum(const std::uint8_t* data, std::size_t size) {
  std::uint16_t sum = 0;
  for (std::size_t i = 0; i < size; ++i) sum = static_cast<std::uint16_t>(sum + (data[i] << (8 * ((i + 1) % 2))));
  return sum;
}

std::optional<double> imapbDecode(std::uint64_t code, int bytes, double lo, double hi) {
  // ST 1201 §8.1: the top bit of the code marks the special values (NaN, ±∞, user).
  if (code >> (8 * bytes - 1)) return std::nullopt;
  const int b_pow = static_cast<int>(std::ceil(std::log2(hi - lo)));
  const int d_pow = 8 * bytes - 1;
  const double s_r = std::ldexp(1.0, b_pow - d_pow);
  const double s_f = std::ldexp(1.0, d_pow - b_pow);
  const double z_offset = lo < 0.0 && hi > 0.0 ? s_f * lo - std::floor(s_f * lo) : 0.0;
  // The codes reach past hi (to lo + 2^b_pow): such a value is outside the item's range,
  // as an error code would be (fuzz_klv found a sensor height of 45,828 m).
  const double value = s_r * (static_cast<double>(code) - z_offset) + lo;
  if (!(value >= lo && value <= hi)) return std::nullopt;
  return value;
}

std::uint64_t imapbEncode(double value, int bytes, double lo, double hi) {
  const int b_pow = static_cast<int>(std::ceil(std::log2(hi - lo)));
  const int d_pow = 8 * bytes - 1;
  const double s_f = std::ldexp(1.0, d_pow - b_pow);
  const double z_offset = lo < 0.0 && hi > 0.0 ? s_f * lo - std::floor(s_f * lo) : 0.0;
  return static_cast<std::uint64_t>(std::floor(s_f * (std::clamp(value, lo, hi) - lo) + z_offset));
}

namespace {

constexpr std::uint8_t kLabelPrefix[4] = {0x06, 0x0E, 0x2B, 0x34};

void noteAt(ReadStats& stats, std::uint64_t at, const std::string& why) {
  if (stats.notes.size() < InputDamage::kMaxNotes) stats.notes.push_back("byte " + std::to_string(at) + ": " + why);
}

/// Not at a universal label: where the next one begins (the bytes between skipped), or
/// the end when a last label is cut short.
const std::uint8_t* skipToLabel(const std::uint8_t* p, const std::uint8_t* data, const std::uint8_t* end,
                                ReadStats& stats) {
  const auto left = static_cast<std::size_t>(end - p);
  if (left < 16 && std::equal(p, p + std::min<std::size_t>(4, left), kLabelPrefix)) {
    stats.truncated_bytes += left;  // a last label, cut short
    noteAt(stats, static_cast<std::uint64_t>(p - data), "a KLV set cut short by the end of the data");
    return end;
  }
  // Resynchronise on the next universal label's first four bytes.
  const std::uint8_t* next = std::search(p + 1, end, kLabelPrefix, kLabelPrefix + 4);
  stats.skipped_bytes += static_cast<std::uint64_t>(next - p);
  noteAt(stats, static_cast<std::uint64_t>(p - data), std::to_string(next - p) + " bytes that begin no KLV set");
  return next;
}

/// A length past the end: the last set cut short, or a damaged length. Looks for a later
/// set from just after this label (a damaged length must not swallow it).
const std::uint8_t* skipBadLength(const std::uint8_t* p, std::uint64_t at, const std::uint8_t* end, ReadStats& stats) {
  const std::uint8_t* next = std::search(p + 16, end, kLabelPrefix, kLabelPrefix + 4);
  if (next == end) {
    stats.truncated_bytes += static_cast<std::uint64_t>(end - p);
    noteAt(stats, at, "a KLV set cut short by the end of the data");
  } else {
    ++stats.malformed;
    stats.skipped_bytes += static_cast<std::uint64_t>(next - p);
    noteAt(stats, at, "a KLV set whose length runs past the next set");
  }
  return next;
}

}  // namespace

std::vector<ReadPacket> readPackets(const std::uint8_t* data, std::size_t size, ReadStats& stats) {
  std::vector<ReadPacket> packets;
  const std::uint8_t* end = data + size;
  const std::uint8_t* p = data;
  while (p < end) {
    if (!isSmpteKey(p, end)) {
      p = skipToLabel(p, data, end, stats);
      continue;
    }
    const std::uint64_t at = static_cast<std::uint64_t>(p - data);
    std::uint64_t length;
    std::size_t length_size;
    const bool uas = std::equal(kUasLocalSetKey.begin(), kUasLocalSetKey.end(), p);
    if (!readLength(p + 16, end, length, length_size) || length > static_cast<std::uint64_t>(end - p - 16 - length_size)) {
      p = skipBadLength(p, at, end, stats);
      continue;
    }
    const std::uint8_t* value = p + 16 + length_size;
    if (!uas) {
      ++stats.other_sets;
      p = value + length;
      continue;
    }
    UasPacket packet;
    switch (decodeSet(p, value, length, packet)) {
      case SetResult::Ok:
        ++stats.packets;
        packets.push_back({at, packet});
        p = value + length;
        break;
      case SetResult::BadChecksum:
        ++stats.bad_checksum;
        noteAt(stats, at, "ST 0601 packet with a wrong or missing checksum: not used");
        p += 16;  // its length may be the damaged byte: look again right after the label
        break;
      case SetResult::Malformed:
        ++stats.malformed;
        noteAt(stats, at, "ST 0601 packet whose items run past the set: not used");
        p += 16;
        break;
    }
  }
  return packets;
}

std::vector<std::uint8_t> encode(const UasPacket& k) {
  std::vector<std::uint8_t> items;
  auto item = [&items](std::uint32_t tag, std::uint64_t code, int bytes) {
    putTag(items, tag);
    putLength(items, static_cast<std::uint64_t>(bytes));
    putBigEndian(items, code, bytes);
  };
  auto positiveAngle = [](double deg) { return deg - 360.0 * std::floor(deg / 360.0); };
  if (k.time_us) item(2, *k.time_us, 8);
  if (k.platform_heading_deg) item(5, encodeUnsigned(kHeading, positiveAngle(*k.platform_heading_deg)), 2);
  if (k.platform_pitch_deg && std::abs(*k.platform_pitch_deg) <= kPitch.range) {
    item(6, encodeSigned(kPitch, *k.platform_pitch_deg), 2);
  }
  if (k.platform_roll_deg && std::abs(*k.platform_roll_deg) <= kRoll.range) {
    item(7, encodeSigned(kRoll, *k.platform_roll_deg), 2);
  }
  if (k.sensor_lat_deg) item(13, encodeSigned(kLatitude, *k.sensor_lat_deg), 4);
  if (k.sensor_lon_deg) item(14, encodeSigned(kLongitude, *k.sensor_lon_deg), 4);
  if (k.sensor_msl_m) item(15, encodeUnsigned(kAltitude, *k.sensor_msl_m), 2);
  if (k.hfov_deg) item(16, encodeUnsigned(kFieldOfView, *k.hfov_deg), 2);
  if (k.vfov_deg) item(17, encodeUnsigned(kFieldOfView, *k.vfov_deg), 2);
  if (k.relative_azimuth_deg) item(18, encodeUnsigned(kAzimuth, positiveAngle(*k.relative_azimuth_deg)), 4);
  if (k.relative_elevation_deg) item(19, encodeSigned(kElevation, *k.relative_elevation_deg), 4);
  if (k.relative_roll_deg) item(20, encodeUnsigned(kAzimuth, positiveAngle(*k.relative_roll_deg)), 4);
  if (k.slant_range_m) item(21, encodeUnsigned(kSlantRange, *k.slant_range_m), 4);
  if (k.frame_lat_deg) item(23, encodeSigned(kLatitude, *k.frame_lat_deg), 4);
  if (k.frame_lon_deg) item(24, encodeSigned(kLongitude, *k.frame_lon_deg), 4);
  if (k.frame_msl_m) item(25, encodeUnsigned(kAltitude, *k.frame_msl_m), 2);
  for (int c = 0; c < 4; ++c) {
    if (k.corner_dlat_deg[c]) item(26 + 2 * c, encodeSigned(kCornerOffset, *k.corner_dlat_deg[c]), 2);
    if (k.corner_dlon_deg[c]) item(27 + 2 * c, encodeSigned(kCornerOffset, *k.corner_dlon_deg[c]), 2);
  }
  if (k.version) item(65, static_cast<std::uint64_t>(*k.version), 1);
  if (k.sensor_hae_m) item(75, encodeUnsigned(kAltitude, *k.sensor_hae_m), 2);
  if (k.frame_hae_m) item(78, encodeUnsigned(kAltitude, *k.frame_hae_m), 2);
  if (k.platform_pitch_deg) item(90, encodeSigned(kFullAngle, *k.platform_pitch_deg), 4);
  if (k.platform_roll_deg) item(91, encodeSigned(kFullAngle, *k.platform_roll_deg), 4);
  if (k.sensor_hae_m) item(104, imapbEncode(*k.sensor_hae_m, kExtendedBytes, kExtendedLo, kExtendedHi), kExtendedBytes);

  std::vector<std::uint8_t> out(kUasLocalSetKey.begin(), kUasLocalSetKey.end());
  putLength(out, items.size() + 4);
  out.insert(out.end(), items.begin(), items.end());
  out.push_back(0x01);
  out.push_back(0x02);
  const std::uint16_t sum = checksum(out.data(), out.size());
  out.push_back(static_cast<std::uint8_t>(sum >> 8));
  out.push_back(static_cast<std::uint8_t>(sum & 0xff));
  return out;
}

namespace {

bool looksLikeTransportStream(const std::vector<std::uint8_t>& bytes) {
  if (bytes.size() < 2 * 188) return false;
  for (std::size_t k = 0; k < 4 && k * 188 < bytes.size(); ++k) {
    if (bytes[k * 188] != 0x47) return false;
  }
  return true;
}

/// Places where the continuity counter of one of @p pids skips (ISO/IEC 13818-1
/// §2.4.3.3: it counts the packets with a payload of each PID modulo 16; a packet may
/// be repeated once, and a discontinuity indicator in the adaptation field resets it):
/// transport packets lost there. (libavformat only logs these, and clears the flag it
/// sets when the gap falls between two whole PES packets.)
std::uint64_t continuityGaps(const std::vector<std::uint8_t>& ts, const std::vector<int>& pids) {
  std::vector<int> last(0x2000, -1);
  std::uint64_t gaps = 0;
  for (std::size_t at = 0; at + 188 <= ts.size(); at += 188) {
    const std::uint8_t* p = ts.data() + at;
    if (p[0] != 0x47) continue;
    const int pid = ((p[1] & 0x1F) << 8) | p[2];
    if (std::find(pids.begin(), pids.end(), pid) == pids.end()) continue;
    const int control = (p[3] >> 4) & 0x3, cc = p[3] & 0xF;
    const bool payload = control & 1;
    const bool discontinuity = (control & 2) && p[4] > 0 && (p[5] & 0x80);
    const int previous = last[pid];
    last[pid] = cc;
    if (previous < 0 || discontinuity || !payload) continue;
    if (cc != ((previous + 1) & 0xF) && cc != previous) ++gaps;
  }
  return gaps;
}

/// The KLV data streams of a transport stream, their packets' payloads in order.
std::vector<std::uint8_t> demuxKlv(const std::string& path, const std::vector<std::uint8_t>& ts, ReadStats& stats) {
  const LibAv& av = LibAv::get();
  AVFormatContext* format = nullptr;
  if (av.open_input(&format, path.c_str(), nullptr, nullptr) < 0) {
    throw InputError(path + ": libavformat cannot open it as a transport stream");
  }
  struct Close {
    const LibAv& av;
    AVFormatContext*& f;
    ~Close() { av.close_input(&f); }
  } close{av, format};
  if (av.find_stream_info(format, nullptr) < 0) throw InputError(path + ": no streams found in it");
  std::vector<bool> klv(format->nb_streams, false);
  bool any = false;
  for (unsigned i = 0; i < format->nb_streams; ++i) {
    klv[i] = format->streams[i]->codecpar->codec_id == AV_CODEC_ID_SMPTE_KLV;
    any = any || klv[i];
  }
  if (!any) throw InputError(path + ": the transport stream has no KLV data stream (SMPTE 336M)");
  std::vector<int> pids;  // (libavformat's MPEG-TS streams carry their PID as the stream id)
  for (unsigned i = 0; i < format->nb_streams; ++i) {
    if (klv[i]) pids.push_back(format->streams[i]->id);
  }
  stats.continuity_gaps += continuityGaps(ts, pids);
  std::vector<std::uint8_t> bytes;
  AVPacket* packet = av.packet_alloc();
  while (av.read_frame(format, packet) >= 0) {
    if (packet->stream_index >= 0 && static_cast<unsigned>(packet->stream_index) < klv.size() &&
        klv[static_cast<std::size_t>(packet->stream_index)]) {
      bytes.insert(bytes.end(), packet->data, packet->data + packet->size);
    }
    av.packet_unref(packet);
  }
  av.packet_free(&packet);
  return bytes;
}

}  // namespace

namespace {

/// Adds the KLV data stream to @p format.
AVStream* addKlvStream(const LibAv& av, AVFormatContext* format, const std::string& path) {
  AVStream* stream = av.new_stream(format, nullptr);
  if (!stream) throw std::runtime_error(path + ": cannot add a KLV stream");
  stream->codecpar->codec_type = AVMEDIA_TYPE_DATA;
  stream->codecpar->codec_id = AV_CODEC_ID_SMPTE_KLV;
  stream->time_base = AVRational{1, 90000};
  return stream;
}

/// Presentation times on the 90 kHz clock from the first packet (the KLV's own tag 2
/// carries the absolute time).
std::int64_t pts90k(double stamp, double first) { return std::llround((stamp - first) * 90000.0); }

}  // namespace

void writeTransportStream(const std::string& path, const std::vector<std::vector<std::uint8_t>>& packets,
                          const std::vector<double>& stamps, const VideoTrack* video) {
  const LibAv& av = video ? LibAv::withVideo() : LibAv::get();
  AVFormatContext* format = nullptr;
  if (av.alloc_output_context2(&format, nullptr, "mpegts", path.c_str()) < 0 || !format) {
    throw std::runtime_error(path + ": libavformat has no MPEG-TS muxer");
  }
  struct Free {
    const LibAv& av;
    AVFormatContext* f;
    ~Free() {
      if (f->pb) av.io_closep(&f->pb);
      av.free_context(f);
    }
  } free_format{av, format};
  std::unique_ptr<VideoEncoder> encoder;
  AVStream* picture_stream = nullptr;
  if (video) {  // (the video first: players take the first stream's clock)
    encoder = std::make_unique<VideoEncoder>(av, video->width, video->height, video->nominal_hz);
    picture_stream = av.new_stream(format, nullptr);
    if (!picture_stream) throw std::runtime_error(path + ": cannot add a video stream");
    encoder->describe(picture_stream);
    picture_stream->time_base = AVRational{1, 90000};
  }
  AVStream* stream = addKlvStream(av, format, path);
  if (av.io_open(&format->pb, path.c_str(), AVIO_FLAG_WRITE) < 0) throw std::runtime_error(path + ": cannot be written");
  if (av.write_header(format, nullptr) < 0) throw std::runtime_error(path + ": MPEG-TS header not written");
  const double first = stamps.empty() ? 0.0 : stamps.front();
  auto write = [&](AVPacket* p, AVStream* to, std::int64_t pts) {
    p->pts = p->dts = pts;
    p->stream_index = to->index;
    if (av.interleaved_write_frame(format, p) < 0) throw std::runtime_error(path + ": a packet was not written");
  };
  auto writePicture = [&](AVPacket* p) {  // (no B pictures: pts = dts = the picture's index)
    write(p, picture_stream, pts90k(stamps[static_cast<std::size_t>(p->pts)], first));
  };
  struct Packet {
    const LibAv& av;
    AVPacket* p;
    ~Packet() { av.packet_free(&p); }
    AVPacket* get() const { return p; }
    AVPacket* operator->() const { return p; }
  } packet{av, av.packet_alloc()};
  std::vector<std::uint8_t> luma;
  for (std::size_t i = 0; i < packets.size(); ++i) {
    if (encoder) {
      luma.assign(static_cast<std::size_t>(video->width) * video->height, 0);
      video->draw(i, luma);
      encoder->encode(luma.data(), static_cast<std::int64_t>(i), writePicture);
    }
    if (av.new_packet(packet.get(), static_cast<int>(packets[i].size())) < 0) throw std::runtime_error(path + ": out of memory");
    std::memcpy(packet->data, packets[i].data(), packets[i].size());
    write(packet.get(), stream, pts90k(stamps[i], first));
    av.packet_unref(packet.get());
  }
  if (encoder) encoder->encode(nullptr, 0, writePicture);
  if (av.write_trailer(format) < 0) throw std::runtime_error(path + ": MPEG-TS trailer not written");
}

struct TransportStreamReader::State {
  const LibAv& av;
  AVFormatContext* format = nullptr;
  AVPacket* packet = nullptr;
  std::vector<bool> klv;
  int video_index = -1;
  std::unique_ptr<VideoDecoder> decoder;
  /// Tag 2 − presentation time of the latest KLV packet (s), once one has come.
  std::optional<double> klv_clock_s;
  std::vector<VideoFrame> waiting;  ///< pictures before the first KLV time
  explicit State(bool video) : av(video ? LibAv::withVideo() : LibAv::get()) {}
  ~State() {
    decoder.reset();
    if (packet) av.packet_free(&packet);
    if (format) av.close_input(&format);
  }
};

TransportStreamReader::TransportStreamReader(const std::string& url, bool video)
    : state_(std::make_unique<State>(video)) {
  State& s = *state_;
  if (s.av.open_input(&s.format, url.c_str(), nullptr, nullptr) < 0) {
    s.format = nullptr;
    throw InputError(url + ": libavformat cannot open it");
  }
  if (s.av.find_stream_info(s.format, nullptr) < 0) throw InputError(url + ": no streams found in it");
  bool any = false;
  for (unsigned i = 0; i < s.format->nb_streams; ++i) {
    const AVCodecParameters* par = s.format->streams[i]->codecpar;
    s.klv.push_back(par->codec_id == AV_CODEC_ID_SMPTE_KLV);
    any = any || s.klv.back();
    if (video && s.video_index < 0 && par->codec_type == AVMEDIA_TYPE_VIDEO) s.video_index = static_cast<int>(i);
  }
  if (!any) throw InputError(url + ": the transport stream has no KLV data stream (SMPTE 336M)");
  if (video && s.video_index < 0) video_stats_.problem = "the stream has no video";
  if (s.video_index >= 0) {
    try {
      s.decoder = std::make_unique<VideoDecoder>(s.av, s.format->streams[s.video_index]);
    } catch (const InputError& e) {
      video_stats_.problem = e.what();
    }
  }
  s.packet = s.av.packet_alloc();
}

TransportStreamReader::~TransportStreamReader() = default;

bool TransportStreamReader::next(std::vector<ReadPacket>& out) {
  out.clear();
  State& s = *state_;
  if (s.av.read_frame(s.format, s.packet) < 0) {
    if (s.decoder) {
      readVideo(true);  // (the decoder's last pictures)
      s.decoder.reset();
    }
    return false;
  }
  const int index = s.packet->stream_index;
  if (index >= 0 && static_cast<std::size_t>(index) < s.klv.size() && s.klv[static_cast<std::size_t>(index)]) {
    const AVRational base = s.format->streams[index]->time_base;
    const double pts_s = s.packet->pts == AV_NOPTS_VALUE ? NAN : static_cast<double>(s.packet->pts) * base.num / base.den;
    readKlv(pts_s, out);
  } else if (index == s.video_index && s.decoder) {
    readVideo(false);
  }
  s.av.packet_unref(s.packet);
  return true;
}

void TransportStreamReader::readKlv(double pts_s, std::vector<ReadPacket>& out) {
  State& s = *state_;
  if (s.packet->flags & AV_PKT_FLAG_CORRUPT) {
    ++corrupt_;
    return;
  }
  out = readPackets(s.packet->data, static_cast<std::size_t>(s.packet->size), stats_);
  countMissing(out);
  if (!s.decoder || !std::isfinite(pts_s)) return;
  for (const ReadPacket& r : out) {
    if (!r.packet.time_us) continue;
    s.klv_clock_s = static_cast<double>(*r.packet.time_us) * 1e-6 - pts_s;
    break;
  }
  if (!s.klv_clock_s) return;
  for (VideoFrame& p : s.waiting) stamp(p);
  s.waiting.clear();
}

void TransportStreamReader::stamp(VideoFrame& picture) {
  ++video_stats_.frames;
  if (picture.damaged) ++video_stats_.damaged;
  picture.stamp += *state_->klv_clock_s;
  frames_.push_back(std::move(picture));
}

void TransportStreamReader::readVideo(bool end) {
  State& s = *state_;
  // Pictures wait for the first KLV time (a picture and its metadata may come in either
  // order), at most a second's worth at 30 Hz.
  constexpr std::size_t kMaxWaiting = 30;
  for (VideoFrame& p : s.decoder->decode(end ? nullptr : s.packet)) {
    if (s.klv_clock_s) {
      stamp(p);
    } else if (s.waiting.size() < kMaxWaiting) {
      s.waiting.push_back(std::move(p));
    } else {
      ++video_stats_.unstamped;
    }
  }
  video_stats_.refused = s.decoder->refused();
}

void TransportStreamReader::countMissing(const std::vector<ReadPacket>& packets) {
  for (const ReadPacket& r : packets) {
    if (!r.packet.time_us) continue;
    const std::uint64_t t = *r.packet.time_us;
    if (last_us_ && t > *last_us_) {
      const std::uint64_t dt = t - *last_us_;
      if (!spacing_us_ || dt < *spacing_us_) spacing_us_ = dt;
      const double steps = static_cast<double>(dt) / static_cast<double>(*spacing_us_);
      if (steps > 1.5) missing_ += static_cast<std::uint64_t>(std::llround(steps)) - 1;
    }
    last_us_ = t;  // (a stream going back in time starts its count again from there)
  }
}

std::vector<ReadPacket> readFile(const std::string& path, ReadStats& stats) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot be opened");
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(path + ": read error");
  if (looksLikeTransportStream(bytes)) bytes = demuxKlv(path, bytes, stats);
  return readPackets(bytes.data(), bytes.size(), stats);
}

}  // namespace klv
}  // namespace sea_target_geolocation
