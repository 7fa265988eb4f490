#include "sea_target_geolocation/lcm_log.h"

#include <lcm/lcm-cpp.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include "seageo_lcm/detections_t.hpp"
#include "seageo_lcm/ins_t.hpp"
#include "seageo_lcm/pod_t.hpp"

namespace sea_target_geolocation {

std::int64_t utimeFromSeconds(double seconds) { return static_cast<std::int64_t>(std::llround(seconds * 1e6)); }

namespace {

template <typename Message>
bool decode(const void* data, std::size_t size, Message& message) {
  if (size > static_cast<std::size_t>(std::numeric_limits<int>::max())) return false;
  return message.decode(data, 0, static_cast<int>(size)) == static_cast<int>(size);
}

/// detections_t is fingerprint(8) utime(8) frame(8) count(4) then three arrays of
/// count × 8 bytes. The generated decoder sizes its arrays from count before it checks
/// the buffer, so a corrupt count is rejected here first.
bool plausibleDetections(const void* data, std::size_t size) {
  if (size < 28) return false;
  const auto* b = static_cast<const std::uint8_t*>(data) + 24;
  const std::int32_t count = static_cast<std::int32_t>((std::uint32_t(b[0]) << 24) | (std::uint32_t(b[1]) << 16) |
                                                       (std::uint32_t(b[2]) << 8) | std::uint32_t(b[3]));
  return count >= 0 && static_cast<std::int64_t>(count) * 24 <= static_cast<std::int64_t>(size) - 28;
}

}  // namespace

std::string decodeIns(const void* data, std::size_t size, InsSample& out) {
  seageo_lcm::ins_t m{};
  if (!decode(data, size, m)) return "does not decode as seageo_lcm.ins_t";
  out = {secondsFromUtime(m.utime), {m.lat_deg, m.lon_deg, m.height_m, m.heading_deg, m.pitch_deg, m.roll_deg}};
  return "";
}

std::string decodePod(const void* data, std::size_t size, PodSample& out) {
  seageo_lcm::pod_t m{};
  if (!decode(data, size, m)) return "does not decode as seageo_lcm.pod_t";
  out = {secondsFromUtime(m.utime), {m.pan_deg, m.tilt_deg, m.focal_mm}};
  return "";
}

std::string decodeDetections(const void* data, std::size_t size, DetectionImage& out) {
  seageo_lcm::detections_t m{};
  if (!plausibleDetections(data, size) || !decode(data, size, m) ||
      m.target_id.size() != static_cast<std::size_t>(m.count)) {
    return "does not decode as seageo_lcm.detections_t";
  }
  out.stamp = secondsFromUtime(m.utime);
  out.frame = m.frame;
  out.detections.clear();
  for (int i = 0; i < m.count; ++i) {
    out.detections.push_back({out.stamp, m.frame, m.target_id[i], {m.u_px[i], m.v_px[i]}});
  }
  return "";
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
  seageo_lcm::pod_t m{};
  m.utime = utimeFromSeconds(s.stamp);
  m.pan_deg = s.pod.pan_deg;
  m.tilt_deg = s.pod.tilt_deg;
  m.focal_mm = s.pod.focal_mm;
  return bytesOf(m);
}

std::vector<std::uint8_t> encodeDetections(double stamp, std::int64_t frame, const Detection* detections,
                                           std::size_t count) {
  seageo_lcm::detections_t m{};
  m.utime = utimeFromSeconds(stamp);
  m.frame = frame;
  for (std::size_t k = 0; k < count; ++k) {
    m.target_id.push_back(detections[k].target_id);
    m.u_px.push_back(detections[k].pixel.u);
    m.v_px.push_back(detections[k].pixel.v);
  }
  m.count = static_cast<std::int32_t>(count);
  return bytesOf(m);
}

RecordedStreams readLcmLog(const std::string& path, const LcmChannels& channels) {
  lcm::LogFile log(path, "r");
  if (!log.good()) throw std::runtime_error(path + ": cannot open LCM log");
  RecordedStreams streams;
  streams.detections_source = path;
  streams.position_name = "log event";
  DetectionImage image;
  while (const lcm::LogEvent* event = log.readNextEvent()) {
    const std::size_t size = event->datalen > 0 ? static_cast<std::size_t>(event->datalen) : 0;
    const std::string where =
        path + ": log event " + std::to_string(event->eventnum) + " (" + event->channel + ")";
    if (event->channel == channels.ins) {
      InsSample s;
      const std::string why = decodeIns(event->data, size, s);
      if (why.empty()) {
        streams.ins.push_back(s);
      } else {
        streams.rejected_ins.push_back({where, why});
      }
    } else if (event->channel == channels.pod) {
      PodSample s;
      const std::string why = decodePod(event->data, size, s);
      if (why.empty()) {
        streams.pod.push_back(s);
      } else {
        streams.rejected_pod.push_back({where, why});
      }
    } else if (event->channel == channels.detections) {
      const auto position = static_cast<std::uint64_t>(event->eventnum);
      const std::string why = decodeDetections(event->data, size, image);
      if (!why.empty()) {
        // One record stands for the whole message: its detections cannot be counted.
        streams.detections.push_back(failedDetection(position, why));
        continue;
      }
      for (const Detection& d : image.detections) {
        DetectionRecord r;
        r.position = position;
        r.detection = d;
        streams.detections.push_back(std::move(r));
      }
    }
  }
  return streams;
}

void writeLcmLog(const std::string& path, const std::vector<InsSample>& ins, const std::vector<PodSample>& pod,
                 const std::vector<Detection>& detections, const LcmChannels& channels) {
  lcm::LogFile log(path, "w");
  if (!log.good()) throw std::runtime_error(path + ": cannot write LCM log");
  // Every message encoded, then written in time order (stable: INS before POD before
  // DETECTIONS at equal times), as a logger would have received them.
  struct Pending {
    std::int64_t utime;
    int order;
    const std::string* channel;
    std::vector<std::uint8_t> bytes;
  };
  std::vector<Pending> pending;
  for (const auto& s : ins) pending.push_back({utimeFromSeconds(s.stamp), 0, &channels.ins, encodeIns(s)});
  for (const auto& s : pod) pending.push_back({utimeFromSeconds(s.stamp), 1, &channels.pod, encodePod(s)});
  // Detections of one image (same stamp and frame) travel as one message.
  forEachImage(detections, [&](std::size_t first, std::size_t last) {
    const Detection& d = detections[first];
    pending.push_back(
        {utimeFromSeconds(d.stamp), 2, &channels.detections, encodeDetections(d.stamp, d.frame, &d, last - first)});
  });
  std::stable_sort(pending.begin(), pending.end(), [](const Pending& a, const Pending& b) {
    return a.utime != b.utime ? a.utime < b.utime : a.order < b.order;
  });
  std::int64_t number = 0;
  for (auto& p : pending) {
    lcm::LogEvent event;
    event.eventnum = number++;
    event.timestamp = p.utime;
    event.channel = *p.channel;
    event.datalen = static_cast<std::int32_t>(p.bytes.size());
    event.data = p.bytes.data();
    if (log.writeEvent(&event) != 0) throw std::runtime_error(path + ": write error");
  }
}

}  // namespace sea_target_geolocation
