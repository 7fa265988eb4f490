// Whether a detection's stamp can be an image time: stamps shared by two frame numbers
// are INVALID_INPUT, a clock step back makes what follows NO_POSE, a lone glitch only
// its image; the other records pass in their order, untouched.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "sea_target_geolocation/estimation/image_times.h"

namespace sea_target_geolocation {
namespace {

DetectionRecord record(double stamp, std::int64_t frame, std::int64_t id = 1) {
  DetectionRecord r;
  r.detection = {stamp, frame, id, {320.0, 256.0}};
  r.position = static_cast<std::uint64_t>(frame);
  return r;
}

struct Checked {
  std::vector<DetectionRecord> out;
  ImageTimesSummary summary;
};

Checked check(const std::vector<DetectionRecord>& in) {
  DetectionList list(in);
  CheckedDetections checked(list, 0.5, [](const DetectionRecord& r) { return "frame " + std::to_string(r.detection.frame); });
  Checked c;
  while (const DetectionRecord* r = checked.next()) c.out.push_back(*r);
  c.summary = checked.summary();
  return c;
}

std::vector<DetectionRecord> steadyImages(int n, double period_s, double start = 1000.0) {
  std::vector<DetectionRecord> in;
  for (int f = 1; f <= n; ++f) {
    in.push_back(record(start + (f - 1) * period_s, f, 1));
    in.push_back(record(start + (f - 1) * period_s, f, 2));
  }
  return in;
}

TEST(ImageTimes, SteadyImagesPassInTheirOrderUntouched) {
  const auto in = steadyImages(30, 1.0 / 30.0);
  const Checked c = check(in);
  ASSERT_EQ(c.out.size(), in.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ(c.out[i].position, in[i].position);
    EXPECT_EQ(c.out[i].detection.target_id, in[i].detection.target_id);
    EXPECT_EQ(c.out[i].refused, nullptr);
  }
  EXPECT_EQ(c.summary.images, 30u);
  EXPECT_FALSE(c.summary.any());
}

// A detector that stamps whole seconds: 30 frame numbers on each stamp.
TEST(ImageTimes, AStampSharedByTwoFrameNumbersIsNoImageTime) {
  std::vector<DetectionRecord> in;
  for (int f = 1; f <= 90; ++f) in.push_back(record(1000.0 + (f - 1) / 30, f));
  const Checked c = check(in);
  ASSERT_EQ(c.out.size(), in.size()) << "every detection accounted for";
  for (const DetectionRecord& r : c.out) {
    ASSERT_NE(r.refused, nullptr);
    EXPECT_EQ(r.refused_status, Status::InvalidInput);
  }
  EXPECT_EQ(c.summary.shared_images, 90u);
  EXPECT_NEAR(c.summary.quantum_s, 1.0, 1e-12);
  EXPECT_NE(c.summary.describe("detections.csv").find("share their stamp"), std::string::npos);
}

TEST(ImageTimes, AfterAStepBackEveryDetectionIsNoPose) {
  auto in = steadyImages(20, 0.1, 1000.0);
  const auto later = steadyImages(10, 0.1, 10.0);  // the detector's clock restarted near 0
  in.insert(in.end(), later.begin(), later.end());
  const Checked c = check(in);
  ASSERT_EQ(c.out.size(), in.size());
  for (std::size_t i = 0; i < 40; ++i) EXPECT_EQ(c.out[i].refused, nullptr) << i;
  for (std::size_t i = 40; i < c.out.size(); ++i) {
    ASSERT_NE(c.out[i].refused, nullptr) << i;
    EXPECT_EQ(c.out[i].refused_status, Status::NoPose);
  }
  ASSERT_TRUE(c.summary.jump);
  EXPECT_NEAR(c.summary.jump->back_s, 991.9, 1e-6);
  EXPECT_EQ(c.summary.after_jump, 20u);
}

TEST(ImageTimes, ALoneImageBehindTheTimeIsAGlitchAndTheRestGoesOn) {
  auto in = steadyImages(20, 0.1, 1000.0);
  in[20].detection.stamp = in[21].detection.stamp = 5.0;  // frame 11 stamped far back
  const Checked c = check(in);
  ASSERT_EQ(c.out.size(), in.size());
  EXPECT_EQ(c.out[20].refused_status, Status::NoPose);
  EXPECT_EQ(c.out[21].refused_status, Status::NoPose);
  for (std::size_t i = 22; i < c.out.size(); ++i) EXPECT_EQ(c.out[i].refused, nullptr) << i;
  EXPECT_FALSE(c.summary.jump);
  EXPECT_EQ(c.summary.glitches, 1u);
}

TEST(ImageTimes, ReorderingWithinTheWindowIsNotAJump) {
  auto in = steadyImages(20, 0.1, 1000.0);
  std::swap(in[10], in[14]);  // frames 6 and 8's first detections swapped: 0.2 s out of order
  std::swap(in[11], in[15]);
  const Checked c = check(in);
  for (const DetectionRecord& r : c.out) EXPECT_EQ(r.refused, nullptr);
  EXPECT_FALSE(c.summary.jump);
}

}  // namespace
}  // namespace sea_target_geolocation
