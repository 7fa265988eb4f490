#include "sea_target_geolocation/io/lcm_codec.h"

#include <cmath>
#include <limits>

#include "seageo_lcm/detections_t.hpp"
#include "seageo_lcm/ins_t.hpp"
#include "seageo_lcm/gimbal3_t.hpp"
#include "seageo_lcm/pod_t.hpp"
#include "seageo_lcm/ranged_detections_t.hpp"

namespace sea_target_geolocation {

std::int64_t utimeFromSeconds(double seconds) { return static_cast<std::int64_t>(std::llround(seconds * 1e6)); }

namespace {

std::uint32_t be32(const char* p) {
  const auto* b = reinterpret_cast<const unsigned char*>(p);
  return (std::uint32_t(b[0]) << 24) | (std::uint32_t(b[1]) << 16) | (std::uint32_t(b[2]) << 8) | std::uint32_t(b[3]);
}
std::int64_t be64(const char* p) { return static_cast<std::int64_t>((std::uint64_t(be32(p)) << 32) | be32(p + 4)); }
template <typename Message>
bool decode(const void* data, std::size_t size, Message& message) {
  if (size > static_cast<std::size_t>(std::numeric_limits<int>::max())) return false;
  return message.decode(data, 0, static_cast<int>(size)) == static_cast<int>(size);
}

/// detections_t is fingerprint(8) utime(8) frame(8) count(4) then @p arrays arrays of
/// count × 8 bytes (three; ranged_detections_t four). The generated decoder sizes its
/// arrays from count before it checks the buffer, so a corrupt count is rejected here
/// first.
bool plausibleDetections(const void* data, std::size_t size, int arrays) {
  if (size < 28) return false;
  const auto count = static_cast<std::int32_t>(be32(static_cast<const char*>(data) + 24));
  return count >= 0 && static_cast<std::int64_t>(count) * 8 * arrays <= static_cast<std::int64_t>(size) - 28;
}

}  // namespace

namespace lcm_types {
std::int64_t insFingerprint() { return seageo_lcm::ins_t::getHash(); }
std::int64_t podFingerprint() { return seageo_lcm::pod_t::getHash(); }
std::int64_t gimbal3Fingerprint() { return seageo_lcm::gimbal3_t::getHash(); }
std::int64_t detectionsFingerprint() { return seageo_lcm::detections_t::getHash(); }
std::int64_t rangedDetectionsFingerprint() { return seageo_lcm::ranged_detections_t::getHash(); }
std::string typeOf(std::string_view data) {
  if (data.size() < 8) return "unknown type";
  const std::int64_t hash = be64(data.data());
  if (hash == insFingerprint()) return kIns;
  if (hash == podFingerprint() || hash == gimbal3Fingerprint()) return kPod;
  if (hash == detectionsFingerprint() || hash == rangedDetectionsFingerprint()) return kDetections;
  return "unknown type";
}
}  // namespace lcm_types

Maybe<InsSample> decodeIns(const void* data, std::size_t size) {
  seageo_lcm::ins_t m{};
  if (!decode(data, size, m)) return Maybe<InsSample>::failed("does not decode as seageo_lcm.ins_t");
  return InsSample{secondsFromUtime(m.utime), {m.lat_deg, m.lon_deg, m.height_m, m.heading_deg, m.pitch_deg, m.roll_deg}};
}

namespace {

/// The fields pod_t and gimbal3_t share (the roll is gimbal3_t's own).
template <typename Message>
PodSample podSampleOf(const Message& m) {
  return {secondsFromUtime(m.utime), {m.pan_deg, m.tilt_deg, m.focal_mm}};
}

template <typename Message>
Message podMessageOf(const PodSample& s) {
  Message m{};
  m.utime = utimeFromSeconds(s.stamp);
  m.pan_deg = s.pod.pan_deg;
  m.tilt_deg = s.pod.tilt_deg;
  m.focal_mm = s.pod.focal_mm;
  return m;
}

}  // namespace

Maybe<PodSample> decodePod(const void* data, std::size_t size) {
  if (size >= 8 && be64(static_cast<const char*>(data)) == lcm_types::gimbal3Fingerprint()) {
    seageo_lcm::gimbal3_t m{};
    if (!decode(data, size, m)) return Maybe<PodSample>::failed("does not decode as seageo_lcm.gimbal3_t");
    PodSample s = podSampleOf(m);
    s.pod.roll_deg = m.roll_deg;
    return s;
  }
  seageo_lcm::pod_t m{};
  if (!decode(data, size, m)) return Maybe<PodSample>::failed("does not decode as seageo_lcm.pod_t");
  return podSampleOf(m);
}

namespace {

/// The fields detections_t and ranged_detections_t share.
template <typename Message>
DetectionImage imageOf(const Message& m) {
  DetectionImage out;
  out.stamp = secondsFromUtime(m.utime);
  out.frame = m.frame;
  out.detections.reserve(static_cast<std::size_t>(m.count));
  for (int i = 0; i < m.count; ++i) out.detections.push_back({out.stamp, m.frame, m.target_id[i], {m.u_px[i], m.v_px[i]}});
  return out;
}

}  // namespace

Maybe<DetectionImage> decodeDetections(const void* data, std::size_t size) {
  if (size >= 8 && be64(static_cast<const char*>(data)) == lcm_types::rangedDetectionsFingerprint()) {
    seageo_lcm::ranged_detections_t m{};
    if (!plausibleDetections(data, size, 4) || !decode(data, size, m) ||
        m.target_id.size() != static_cast<std::size_t>(m.count)) {
      return Maybe<DetectionImage>::failed("does not decode as seageo_lcm.ranged_detections_t");
    }
    DetectionImage out = imageOf(m);
    // 0: not ranged; anything else is a range, checked by the locator (≤ 0 refused).
    for (int i = 0; i < m.count; ++i) {
      if (m.range_m[i] != 0.0) out.detections[i].range_m = m.range_m[i];
    }
    return out;
  }
  seageo_lcm::detections_t m{};
  if (!plausibleDetections(data, size, 3) || !decode(data, size, m) ||
      m.target_id.size() != static_cast<std::size_t>(m.count)) {
    return Maybe<DetectionImage>::failed("does not decode as seageo_lcm.detections_t");
  }
  return imageOf(m);
}

namespace {
template <typename Message>
std::vector<std::uint8_t> bytesOf(const Message& m) {
  std::vector<std::uint8_t> bytes(m.getEncodedSize());
  m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return bytes;
}
}  // namespace

std::vector<std::uint8_t> encodeIns(const InsSample& s) {
  seageo_lcm::ins_t m{};
  m.utime = utimeFromSeconds(s.stamp);
  m.lat_deg = s.pose.lat_deg;
  m.lon_deg = s.pose.lon_deg;
  m.height_m = s.pose.height_m;
  m.heading_deg = s.pose.heading_deg;
  m.pitch_deg = s.pose.pitch_deg;
  m.roll_deg = s.pose.roll_deg;
  return bytesOf(m);
}

std::vector<std::uint8_t> encodePod(const PodSample& s) {
  if (s.pod.roll_deg != 0.0) {  // a rolling gimbal needs the three-axis type
    auto m = podMessageOf<seageo_lcm::gimbal3_t>(s);
    m.roll_deg = s.pod.roll_deg;
    return bytesOf(m);
  }
  return bytesOf(podMessageOf<seageo_lcm::pod_t>(s));
}

namespace {

template <typename Message>
Message detectionsMessageOf(double stamp, std::int64_t frame, const Detection* detections, std::size_t count) {
  Message m{};
  m.utime = utimeFromSeconds(stamp);
  m.frame = frame;
  for (std::size_t k = 0; k < count; ++k) {
    m.target_id.push_back(detections[k].target_id);
    m.u_px.push_back(detections[k].pixel.u);
    m.v_px.push_back(detections[k].pixel.v);
  }
  m.count = static_cast<std::int32_t>(count);
  return m;
}

}  // namespace

std::vector<std::uint8_t> encodeDetections(double stamp, std::int64_t frame, const Detection* detections,
                                           std::size_t count, bool ranged) {
  if (!ranged) return bytesOf(detectionsMessageOf<seageo_lcm::detections_t>(stamp, frame, detections, count));
  auto m = detectionsMessageOf<seageo_lcm::ranged_detections_t>(stamp, frame, detections, count);
  for (std::size_t k = 0; k < count; ++k) m.range_m.push_back(detections[k].range_m.value_or(0.0));
  return bytesOf(m);
}

}  // namespace sea_target_geolocation
