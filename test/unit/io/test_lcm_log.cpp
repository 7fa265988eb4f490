// Our reader and writer of the LCM log format: damage costs an event, not the rest of
// the log; streams are found by type.
#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "sea_target_geolocation/io/lcm_codec.h"
#include "sea_target_geolocation/io/lcm_log.h"

namespace sea_target_geolocation {
namespace {

// --- Our reader of the log format (liblcm's stopped at the first bad header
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
