// A transport stream with video beside its KLV (as a pod streams it): the pictures written
// are decoded where they were drawn, each stamped on the KLV clock; a stream with video
// lost in it is still read, its KLV whole, the damage counted; no video is said.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>

#include "sea_target_geolocation/io/klv.h"

namespace sea_target_geolocation {
namespace {

constexpr int kWidth = 320, kHeight = 256;
constexpr std::uint64_t kStart_us = 1682906400000000u;
constexpr double kSpacing_s = 0.0334;  // (not a whole number of 90 kHz ticks: stamps are rounded)

/// Where picture @p i has its one bright square (5 × 5 px, its top-left corner).
int spotX(std::size_t i) { return 10 + static_cast<int>(i * 7) % (kWidth - 30); }
int spotY(std::size_t i) { return 20 + static_cast<int>(i * 3) % (kHeight - 40); }

struct Written {
  std::string path;
  std::vector<std::uint64_t> times_us;
};

Written writeStream(std::size_t count, bool video) {
  Written w;
  w.path = ::testing::TempDir() + "/video_" + std::to_string(::getpid()) + (video ? "_v" : "_k") + ".ts";
  std::vector<std::vector<std::uint8_t>> packets;
  std::vector<double> stamps;
  for (std::size_t i = 0; i < count; ++i) {
    klv::UasPacket k;
    k.time_us = kStart_us + static_cast<std::uint64_t>(std::llround(i * kSpacing_s * 1e6));
    k.sensor_lat_deg = 38.9;
    k.sensor_lon_deg = 121.6;
    packets.push_back(klv::encode(k));
    stamps.push_back(static_cast<double>(*k.time_us) * 1e-6);
    w.times_us.push_back(*k.time_us);
  }
  klv::VideoTrack track;
  track.width = kWidth;
  track.height = kHeight;
  track.nominal_hz = 1.0 / kSpacing_s;
  track.draw = [](std::size_t i, std::vector<std::uint8_t>& luma) {
    std::fill(luma.begin(), luma.end(), 40);
    for (int y = spotY(i); y < spotY(i) + 5; ++y) {
      for (int x = spotX(i); x < spotX(i) + 5; ++x) luma[static_cast<std::size_t>(y) * kWidth + x] = 230;
    }
  };
  klv::writeTransportStream(w.path, packets, stamps, video ? &track : nullptr);
  return w;
}

struct Read {
  std::vector<klv::VideoFrame> frames;
  std::size_t klv_packets = 0;
  klv::VideoStats stats;
};

Read readStream(const std::string& url, bool video) {
  Read r;
  klv::TransportStreamReader reader(url, video);
  std::vector<klv::ReadPacket> packets;
  while (reader.next(packets)) {
    r.klv_packets += packets.size();
    for (klv::VideoFrame& f : reader.frames()) r.frames.push_back(std::move(f));
    reader.frames().clear();
  }
  r.stats = reader.videoStats();
  return r;
}

/// The centre of the picture's bright pixels (grey level of the blue channel > 128).
std::pair<double, double> brightCentre(const klv::VideoFrame& f) {
  double sx = 0, sy = 0, n = 0;
  for (int y = 0; y < f.height; ++y) {
    for (int x = 0; x < f.width; ++x) {
      if (f.bgr[(static_cast<std::size_t>(y) * f.width + x) * 3] > 128) sx += x, sy += y, ++n;
    }
  }
  return {n ? sx / n : -1, n ? sy / n : -1};
}

TEST(KlvVideo, PicturesAreDecodedWhereTheyWereDrawnAtTheirPacketsTimes) {
  const Written w = writeStream(90, true);
  const Read r = readStream(w.path, true);
  std::remove(w.path.c_str());
  EXPECT_EQ(r.klv_packets, 90u);
  ASSERT_EQ(r.frames.size(), 90u);
  EXPECT_EQ(r.stats.frames, 90u);
  EXPECT_EQ(r.stats.damaged, 0u);
  EXPECT_TRUE(r.stats.problem.empty()) << r.stats.problem;
  for (std::size_t i = 0; i < r.frames.size(); ++i) {
    const klv::VideoFrame& f = r.frames[i];
    ASSERT_EQ(f.width, kWidth);
    ASSERT_EQ(f.height, kHeight);
    ASSERT_EQ(f.bgr.size(), static_cast<std::size_t>(kWidth) * kHeight * 3);
    // Stamped on the KLV clock: the picture's 90 kHz time placed by its packet's tag 2;
    // the two roundings (1 µs, 1/90000 s) leave ≤ 12 µs.
    EXPECT_NEAR(f.stamp, static_cast<double>(w.times_us[i]) * 1e-6, 12e-6) << "picture " << i;
    // MPEG-2 at a fixed quantiser keeps a 5 × 5 square to a fraction of a pixel.
    const auto [x, y] = brightCentre(f);
    EXPECT_NEAR(x, spotX(i) + 2, 0.5) << "picture " << i;
    EXPECT_NEAR(y, spotY(i) + 2, 0.5) << "picture " << i;
    // The sea's Y' 40 is (40 − 16)·255/219 = 27.9 in full-range RGB (MPEG-2's luma is
    // BT.601's limited range, 16–235): ± 3 for the quantiser.
    const std::uint8_t sea = f.bgr[(static_cast<std::size_t>(kHeight - 3) * kWidth + 3) * 3 + 1];
    EXPECT_NEAR(sea, 27.9, 3.0) << "the sea's grey, picture " << i;
  }
}

TEST(KlvVideo, VideoLostInTheStreamLeavesItsKlvWholeAndIsCounted) {
  const Written w = writeStream(90, true);
  std::ifstream in(w.path, std::ios::binary);
  std::vector<std::uint8_t> ts((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::remove(w.path.c_str());
  // Drops every 9th transport packet of the video's PID (libavformat's first stream: 0x100).
  std::vector<std::uint8_t> cut;
  std::size_t video_packets = 0;
  for (std::size_t at = 0; at + 188 <= ts.size(); at += 188) {
    const int pid = ((ts[at + 1] & 0x1F) << 8) | ts[at + 2];
    if (pid == 0x100 && ++video_packets % 9 == 0) continue;
    cut.insert(cut.end(), ts.begin() + at, ts.begin() + at + 188);
  }
  ASSERT_GT(video_packets, 90u);
  const std::string path = w.path + ".cut.ts";
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(cut.data()), cut.size());
  const Read r = readStream(path, true);
  std::remove(path.c_str());
  EXPECT_EQ(r.klv_packets, 90u) << "the KLV's transport packets are all there";
  EXPECT_GT(r.frames.size(), 0u);
  // Each lost transport packet damages its picture (or takes it whole).
  EXPECT_GT(r.stats.damaged + (90 - r.frames.size()), 0u) << r.frames.size() << " pictures, none damaged";
  for (const klv::VideoFrame& f : r.frames) EXPECT_EQ(f.bgr.size(), static_cast<std::size_t>(kWidth) * kHeight * 3);
}

TEST(KlvVideo, NoVideoIsSaidAndTheKlvIsRead) {
  const Written w = writeStream(30, false);
  const Read with = readStream(w.path, true);
  EXPECT_EQ(with.klv_packets, 30u);
  EXPECT_TRUE(with.frames.empty());
  EXPECT_EQ(with.stats.problem, "the stream has no video");
  const Written v = writeStream(30, true);
  const Read without = readStream(v.path, false);  // (video there, not asked for)
  EXPECT_EQ(without.klv_packets, 30u);
  EXPECT_TRUE(without.frames.empty());
  EXPECT_EQ(without.stats.frames, 0u);
  klv::ReadStats stats;
  EXPECT_EQ(klv::readFile(v.path, stats).size(), 30u) << "process --klv reads the KLV of a stream with video";
  std::remove(w.path.c_str());
  std::remove(v.path.c_str());
}

}  // namespace
}  // namespace sea_target_geolocation
