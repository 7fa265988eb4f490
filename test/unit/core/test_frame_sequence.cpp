// Image numbers: lost images and restarts.
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

#include "sea_target_geolocation/core/frame_sequence.h"

namespace sea_target_geolocation {
namespace {

TEST(FrameSequence, SkippedNumbersAreLostImagesAndStepsBackAreRestarts) {
  FrameSequence frames;
  for (std::int64_t f : {10, 11, 12, 15, 16}) frames.add(f);
  EXPECT_EQ(frames.images(), 5u);
  EXPECT_EQ(frames.skipped(), 2u);  // 13, 14
  EXPECT_EQ(frames.restarts(), 0u);
  frames.add(16);  // a repeat
  frames.add(1);   // the detector started again
  frames.add(2);
  EXPECT_EQ(frames.skipped(), 2u);
  EXPECT_EQ(frames.restarts(), 2u);
  // A jump past kMaxSkip (a new numbering), and the extremes of int64: restarts, no overflow.
  frames.add(2 + FrameSequence::kMaxSkip + 1);
  frames.add(std::numeric_limits<std::int64_t>::min());
  frames.add(std::numeric_limits<std::int64_t>::max());
  EXPECT_EQ(frames.restarts(), 5u);
  EXPECT_EQ(frames.skipped(), 2u);
  // Resumed after an earlier instance's last frame: the images in between were lost.
  FrameSequence resumed;
  resumed.resumeAfter(100);
  resumed.add(104);
  EXPECT_EQ(resumed.skipped(), 3u);
  EXPECT_EQ(resumed.images(), 1u);
}

}  // namespace
}  // namespace sea_target_geolocation
