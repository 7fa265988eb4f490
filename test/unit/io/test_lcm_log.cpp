// LCM: messages through LCM's own memq:// provider and log files written by its
// file:// provider decode into the same samples (SPEC §4, §9: no network in tests).
#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <unistd.h>

#include "sea_target_geolocation/lcm_log.h"
#include "sea_target_geolocation/lcm_codec.h"
#include "seageo_lcm/detections_t.hpp"
#include "seageo_lcm/ins_t.hpp"
#include "seageo_lcm/pod_t.hpp"

namespace sea_target_geolocation {
namespace {

seageo_lcm::ins_t insMessage() {
  seageo_lcm::ins_t m{};
  m.utime = 1682906400123456;
  m.lat_deg = 38.864295959;
  m.lon_deg = 121.640563965;
  m.height_m = 86.9;
  m.heading_deg = 246.54;
  m.pitch_deg = -0.22;
  m.roll_deg = 2.09;
  return m;
}

seageo_lcm::detections_t detectionsMessage() {
  seageo_lcm::detections_t m{};
  m.utime = 1682906400200000;
  m.frame = 7;
  m.count = 2;
  m.target_id = {3, 9};
  m.u_px = {240.0, 100.5};
  m.v_px = {336.0, 20.25};
  return m;
}

struct Received {
  std::vector<InsSample> ins;
  std::vector<std::vector<Detection>> images;
  std::vector<std::string> errors;
};

void onMessage(const lcm::ReceiveBuffer* rbuf, const std::string& channel, Received* out) {
  if (channel == "INS") {
    const auto s = decodeIns(rbuf->data, rbuf->data_size);
    if (s) out->ins.push_back(*s); else out->errors.push_back(s.why());
  } else {
    const auto d = decodeDetections(rbuf->data, rbuf->data_size);
    if (d) out->images.push_back(d->detections); else out->errors.push_back(d.why());
  }
}

TEST(Lcm, MessagesThroughMemqDecode) {
  lcm::LCM lcm("memq://");
  ASSERT_TRUE(lcm.good());
  Received received;
  lcm.subscribeFunction("INS", &onMessage, &received);
  lcm.subscribeFunction("DETECTIONS", &onMessage, &received);
  const auto ins = insMessage();
  const auto det = detectionsMessage();
  ASSERT_EQ(lcm.publish("INS", &ins), 0);
  ASSERT_EQ(lcm.publish("DETECTIONS", &det), 0);
  const std::uint8_t garbage[40] = {1, 2, 3};
  ASSERT_EQ(lcm.publish("DETECTIONS", garbage, sizeof garbage), 0);
  for (int i = 0; i < 3; ++i) ASSERT_GT(lcm.handleTimeout(1000), 0);
  ASSERT_EQ(received.ins.size(), 1u);
  EXPECT_DOUBLE_EQ(received.ins[0].stamp, 1682906400.123456);
  EXPECT_DOUBLE_EQ(received.ins[0].pose.heading_deg, 246.54);  // -fno-strict-aliasing at work
  ASSERT_EQ(received.images.size(), 1u);
  ASSERT_EQ(received.images[0].size(), 2u);
  EXPECT_EQ(received.images[0][1].target_id, 9);
  EXPECT_DOUBLE_EQ(received.images[0][1].pixel.v, 20.25);
  ASSERT_EQ(received.errors.size(), 1u);  // the garbage is reported, not decoded
}

TEST(Lcm, CorruptCountIsRejectedBeforeDecoding) {
  auto det = detectionsMessage();
  std::vector<std::uint8_t> bytes(det.getEncodedSize());
  det.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  bytes[24] = 0x7f;  // count ≈ 2^31: the generated decoder would try to allocate 48 GB
  EXPECT_FALSE(decodeDetections(bytes.data(), bytes.size()));
  EXPECT_STREQ(decodeDetections(bytes.data(), 10).why(), "does not decode as seageo_lcm.detections_t");  // truncated
  bytes[24] = 0;
  bytes[27] = 0;  // count 0 with two detections after it: does not fit either
  EXPECT_FALSE(decodeDetections(bytes.data(), bytes.size()));
}

// A rolling gimbal goes out as gimbal3_t (pod_t keeps its fingerprint, so logs
// recorded with it still read); both come back as pod samples, the roll included.
TEST(Lcm, ARollingGimbalTravelsAsGimbal3AndPodTStillDecodes) {
  PodSample rolled{1682906400.5, {36.9, -12.25, 50.0}};
  rolled.pod.roll_deg = -33.5;
  const auto three_axis = encodePod(rolled);
  EXPECT_EQ(lcm_types::typeOf({reinterpret_cast<const char*>(three_axis.data()), three_axis.size()}), lcm_types::kPod);
  const auto back = decodePod(three_axis.data(), three_axis.size());
  ASSERT_TRUE(back);
  EXPECT_EQ(back->pod.roll_deg, -33.5);
  EXPECT_EQ(back->pod.tilt_deg, -12.25);
  EXPECT_EQ(back->pod.focal_mm, 50.0);
  EXPECT_EQ(back->stamp, 1682906400.5);
  EXPECT_FALSE(decodePod(three_axis.data(), three_axis.size() - 1));  // cut: refused
  PodSample two_axis = rolled;
  two_axis.pod.roll_deg = 0.0;
  const auto plain = encodePod(two_axis);
  EXPECT_EQ(plain.size() + 8, three_axis.size());  // pod_t: one double fewer
  const auto plain_back = decodePod(plain.data(), plain.size());
  ASSERT_TRUE(plain_back);
  EXPECT_EQ(plain_back->pod.roll_deg, 0.0);
  EXPECT_EQ(plain_back->pod.pan_deg, 36.9);
}

TEST(Lcm, LogWrittenByLcmsFileProviderIsReadBack) {
  const auto path = std::filesystem::temp_directory_path() / ("seageo_lcm_" + std::to_string(::getpid()) + ".lcmlog");
  {
    lcm::LCM writer("file://" + path.string() + "?mode=w");
    ASSERT_TRUE(writer.good());
    const auto ins = insMessage();
    const auto det = detectionsMessage();
    seageo_lcm::pod_t pod{};
    pod.utime = 1682906400150000;
    pod.pan_deg = 36.88;
    pod.tilt_deg = 1.82;
    pod.focal_mm = 50;
    writer.publish("INS", &ins);
    writer.publish("POD", &pod);
    writer.publish("DETECTIONS", &det);
    writer.publish("OTHER", &ins);  // a second channel of ins_t
  }
  // Found by type, two channels carry ins_t: which one is the INS is the user's call.
  try {
    readLcmLog(path.string());
    ADD_FAILURE() << "an ambiguous log was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'INS' (1), 'OTHER' (1); choose one with --ins-channel"), std::string::npos)
        << e.what();
  }
  StreamNames names;
  names.ins = "INS";
  const RecordedStreams s = readLcmLog(path.string(), names);
  std::filesystem::remove(path);
  ASSERT_EQ(s.ins.size(), 1u);
  ASSERT_EQ(s.pod.size(), 1u);
  ASSERT_EQ(s.detections.size(), 2u);
  EXPECT_DOUBLE_EQ(s.pod[0].pod.pan_deg, 36.88);
  EXPECT_EQ(s.detections[0].detection.frame, 7);
  EXPECT_TRUE(s.rejected_ins.empty() && s.rejected_pod.empty());
}

// --- Our reader of the log format (issue 12: liblcm's stopped at the first bad header
// and crashed on a length of 0x7fffffff) -------------------------------------------

/// A small flight in memory: 40 INS, 40 pod, 20 images of two targets.
struct Flight {
  std::vector<InsSample> ins;
  std::vector<PodSample> pod;
  std::vector<Detection> detections;
  Flight() {
    for (int k = 0; k < 40; ++k) {
      const double t = 1682906400.0 + 0.02 * k;
      ins.push_back({t, {38.86, 121.64, 150, 10, 0, 0}});
      pod.push_back({t, {180, -5, 50}});
      if (k % 2 == 0) {
        for (std::int64_t id : {1, 2}) detections.push_back({t + 0.001, k, id, {320.0 + id, 300.0}});
      }
    }
  }
};

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("seageo_" + std::to_string(::getpid()) + "_" + name)).string();
}

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void writeAll(const std::string& path, const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; }

/// Offsets of the events of a clean log.
std::vector<std::size_t> eventOffsets(const std::string& log) {
  std::vector<std::size_t> at;
  for (std::size_t pos = 0; pos + 28 <= log.size();) {
    at.push_back(pos);
    auto be32 = [&](std::size_t i) {
      return (std::uint32_t(std::uint8_t(log[i])) << 24) | (std::uint32_t(std::uint8_t(log[i + 1])) << 16) |
             (std::uint32_t(std::uint8_t(log[i + 2])) << 8) | std::uint32_t(std::uint8_t(log[i + 3]));
    };
    pos += 28 + be32(pos + 20) + be32(pos + 24);
  }
  return at;
}

TEST(LcmLog, OurWriterIsReadBackByLiblcm) {
  const Flight f;
  const std::string path = tempPath("ours.lcmlog");
  writeLcmLog(path, f.ins, f.pod, f.detections);
  lcm::LogFile log(path, "r");
  ASSERT_TRUE(log.good());
  int events = 0;
  while (const lcm::LogEvent* e = log.readNextEvent()) {
    EXPECT_EQ(e->eventnum, events);
    ++events;
  }
  EXPECT_EQ(events, 40 + 40 + 20);
  const RecordedStreams s = readLcmLog(path);
  EXPECT_EQ(s.ins.size(), 40u);
  EXPECT_EQ(s.detections.size(), 40u);
  EXPECT_FALSE(s.damage.any());
  std::filesystem::remove(path);
}

TEST(LcmLog, AFlippedSyncWordCostsOneEventNotTheRest) {
  const Flight f;
  const std::string path = tempPath("flip.lcmlog");
  writeLcmLog(path, f.ins, f.pod, f.detections);
  std::string log = readAll(path);
  const auto at = eventOffsets(log);
  log[at[10]] ^= 0x40;  // the 11th event's sync word
  writeAll(path, log);
  const RecordedStreams s = readLcmLog(path);
  EXPECT_EQ(s.ins.size() + s.pod.size() + s.detections.size() / 2, 99u);  // 100 events, one lost
  EXPECT_EQ(s.damage.resyncs, 1u);
  EXPECT_EQ(s.damage.lost_events, 1u);
  EXPECT_EQ(s.damage.skipped_bytes, at[11] - at[10]);
  ASSERT_FALSE(s.damage.notes.empty());
  EXPECT_NE(s.damage.notes[0].find("1 event lost (numbers 10)"), std::string::npos) << s.damage.notes[0];
  std::filesystem::remove(path);
}

TEST(LcmLog, ImpossibleLengthsAndACutEndAreDamageNotACrash) {
  const Flight f;
  const std::string path = tempPath("lengths.lcmlog");
  writeLcmLog(path, f.ins, f.pod, f.detections);
  const std::string clean = readAll(path);
  const auto at = eventOffsets(clean);
  for (std::size_t field : {20u, 24u}) {  // channel length, data length
    std::string log = clean;
    for (int b = 0; b < 4; ++b) log[at[50] + field + b] = b == 0 ? '\x7f' : '\xff';
    writeAll(path, log);
    const RecordedStreams s = readLcmLog(path);
    EXPECT_EQ(s.damage.lost_events, 1u) << field;
    EXPECT_EQ(s.ins.size() + s.pod.size() + s.detections.size() / 2, 99u) << field;
  }
  writeAll(path, clean.substr(0, at.back() + 30));  // the last event cut after 30 bytes
  const RecordedStreams cut = readLcmLog(path);
  EXPECT_EQ(cut.damage.truncated_bytes, 30u);
  EXPECT_EQ(cut.ins.size() + cut.pod.size() + cut.detections.size() / 2, 99u);
  std::filesystem::remove(path);
}

TEST(LcmLog, WhatIsNotALogIsNamed) {
  const std::string path = tempPath("not.lcmlog");
  for (const auto& [bytes, what] : std::vector<std::pair<std::string, std::string>>{
           {"#ROSBAG V2.0\n" + std::string(100, '\0'), "it is a rosbag"},
           {std::string("\x1f\x8b\x08\x00", 4) + std::string(100, 'x'), "gzip-compressed"},
           {"stamp,lat_deg\n1,2\n3,4\n5,6\n7,8\n9,10\n", "it is text"},
           {"", "empty file"}}) {
    writeAll(path, bytes);
    try {
      readLcmLog(path);
      ADD_FAILURE() << what;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  }
  std::filesystem::remove(path);
}

TEST(LcmLog, StreamsAreFoundByTypeOnAnyChannelOrByName) {
  const Flight f;
  const std::string path = tempPath("lower.lcmlog");
  LcmChannels lower;
  lower.ins = "ins";
  lower.pod = "pod";
  lower.detections = "seageo/detections";
  writeLcmLog(path, f.ins, f.pod, f.detections, lower);
  const RecordedStreams s = readLcmLog(path);
  EXPECT_EQ(s.ins.size(), 40u);
  EXPECT_EQ(s.detections.size(), 40u);
  EXPECT_NE(s.selection.find("detections from 'seageo/detections' (20 × seageo_lcm.detections_t)"), std::string::npos)
      << s.selection;
  // Named wrongly: the error lists what the log holds.
  StreamNames names;
  names.detections = "DETECTIONS";
  try {
    readLcmLog(path, names);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no channel 'DETECTIONS'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'ins' 40 × seageo_lcm.ins_t"), std::string::npos) << e.what();
  }
  // A log without detections fails, naming its channels.
  writeLcmLog(path, f.ins, f.pod, {});
  try {
    readLcmLog(path);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no seageo_lcm.detections_t messages"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

TEST(LcmLog, DetectionsAreStreamedInASecondPass) {
  const Flight f;
  const std::string path = tempPath("stream.lcmlog");
  writeLcmLog(path, f.ins, f.pod, f.detections);
  const auto input = openLcmLog(path);
  EXPECT_TRUE(input->streams.detections.empty());  // not held
  for (int pass = 0; pass < 2; ++pass) {
    const auto source = input->detections();
    std::size_t n = 0;
    while (const DetectionRecord* r = source->next()) {
      ASSERT_TRUE(r->parsed());
      EXPECT_EQ(r->detection.target_id, f.detections[n].target_id);
      EXPECT_EQ(r->detection.stamp, secondsFromUtime(utimeFromSeconds(f.detections[n].stamp)));  // (µs in LCM)
      ++n;
    }
    EXPECT_EQ(n, f.detections.size());
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace sea_target_geolocation
