// The simulator: the same seed gives the same flight, only targets in view are
// detected, and its video shows each image's detections where the detector saw them.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <map>

#include "sea_target_geolocation/app/simulator.h"
#include "sea_target_geolocation/io/klv.h"
#include "sea_target_geolocation/io/scenario.h"
#include "support.h"

namespace sea_target_geolocation {
namespace {

TEST(Simulator, SameSeedSameFlightOtherSeedOtherNoise) {
  Scenario s = test::longRangePass();
  setTable21Noise(s);
  const Simulation a = simulate(s), b = simulate(s);
  s.seed = 12;
  const Simulation c = simulate(s);
  ASSERT_EQ(a.ins.size(), b.ins.size());
  for (std::size_t i = 0; i < a.ins.size(); ++i) ASSERT_EQ(a.ins[i].pose.heading_deg, b.ins[i].pose.heading_deg);
  EXPECT_NE(a.ins[5].pose.heading_deg, c.ins[5].pose.heading_deg);
}

TEST(Simulator, OnlyTargetsInViewAreDetected) {
  Scenario s = test::longRangePass();
  s.targets.push_back({9, -3000, 0, 0, 0});  // behind the camera
  s.targets.push_back({10, 80000, 0, 0, 0});  // beyond the horizon of a 300 m platform (62 km)
  const Simulation sim = simulate(s);
  for (const auto& d : sim.detections) {
    EXPECT_NE(d.target_id, 9);
    EXPECT_NE(d.target_id, 10);
  }
}

TEST(Simulator, ItsVideoShowsEachImagesDetectionsAtTheirPixelsAndTimes) {
  Scenario s = test::longRangePass();
  s.duration_s = 3.0;
  s.video = true;
  s.detector.clutter_per_image = 1.0;  // (false alarms are seen in the picture too)
  const Simulation sim = simulate(s);
  std::map<long long, std::vector<Detection>> by_image;  // (µs)
  for (const Detection& d : sim.detections) by_image[std::llround(d.stamp * 1e6)].push_back(d);
  std::string dir = ::testing::TempDir() + "/simvideo_XXXXXX";
  ASSERT_NE(::mkdtemp(dir.data()), nullptr);
  writeKlvFiles(sim, dir);
  klv::TransportStreamReader reader(dir + "/flight.ts", true);
  std::vector<klv::ReadPacket> packets;
  std::vector<klv::VideoFrame> frames;
  while (reader.next(packets)) {
    for (klv::VideoFrame& f : reader.frames()) frames.push_back(std::move(f));
    reader.frames().clear();
  }
  for (klv::VideoFrame& f : reader.frames()) frames.push_back(std::move(f));
  ASSERT_EQ(frames.size(), by_image.size()) << "a picture per image with detections (a KLV packet each)";
  int spots = 0;
  for (const klv::VideoFrame& f : frames) {
    // The image nearest the picture's time, within the roundings of tag 2 and the 90 kHz clock.
    auto image = by_image.lower_bound(std::llround(f.stamp * 1e6) - 12);
    ASSERT_TRUE(image != by_image.end() && std::abs(image->first - std::llround(f.stamp * 1e6)) <= 12)
        << "picture at " << f.stamp << " s: no image there";
    ASSERT_EQ(f.width, sim.config.camera.width_px);
    for (const Detection& d : image->second) {
      // The spot's peak lies within a pixel of the detection (u, v), warmer than the sea.
      const int x = static_cast<int>(std::floor(d.pixel.u)), y = static_cast<int>(std::floor(d.pixel.v));
      if (x < 1 || y < 1 || x >= f.width - 1 || y >= f.height - 1) continue;
      int hottest = 0;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          hottest = std::max<int>(hottest, f.bgr[(static_cast<std::size_t>(y + dy) * f.width + x + dx) * 3]);
        }
      }
      EXPECT_GT(hottest, 200) << "detection at (" << d.pixel.u << ", " << d.pixel.v << ")";
      ++spots;
    }
    EXPECT_LT(f.bgr[(5 * static_cast<std::size_t>(f.width) + 5) * 3], 60) << "the corner is sea";
  }
  EXPECT_GT(spots, static_cast<int>(frames.size()));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace sea_target_geolocation
