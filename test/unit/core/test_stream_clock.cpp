// The rule for a clock that goes back: a reordering within the tolerance, a single
// glitch either way, a step back that splits the stream; live, a jump that resets.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "sea_target_geolocation/core/stream_clock.h"

namespace sea_target_geolocation {
namespace {

using Verdict = StreamClock::Verdict;

std::vector<Verdict> verdicts(StreamClock& clock, const std::vector<double>& stamps) {
  std::vector<Verdict> out;
  for (std::size_t i = 0; i < stamps.size(); ++i) {
    out.push_back(clock.add(stamps[i], [i] { return "line " + std::to_string(i + 2); }));
  }
  return out;
}

TEST(StreamClock, ReorderingWithinTheToleranceIsInOrder) {
  StreamClock clock(clock_tolerance::kPoseStream_s);
  const auto v = verdicts(clock, {10.00, 10.02, 10.01, 10.04, 9.95, 10.06});
  for (Verdict x : v) EXPECT_EQ(x, Verdict::InOrder);
  EXPECT_FALSE(clock.jump());
  EXPECT_EQ(clock.glitches(), 0u);
}

TEST(StreamClock, ASingleStampBackIsAGlitchAndTheStreamGoesOn) {
  StreamClock clock(0.1);
  const auto v = verdicts(clock, {10.0, 10.02, 3.0, 10.04, 10.06});
  EXPECT_EQ(v[2], Verdict::Behind);
  EXPECT_EQ(v[3], Verdict::InOrder);
  EXPECT_EQ(v[4], Verdict::InOrder);
  EXPECT_FALSE(clock.jump());
  EXPECT_EQ(clock.glitches(), 1u);
}

TEST(StreamClock, ASingleStampFarAheadIsTheGlitchNotWhatFollows) {
  StreamClock clock(0.1);
  const auto v = verdicts(clock, {10.0, 10.02, 500.0, 10.04, 10.06});
  EXPECT_EQ(v[3], Verdict::InOrder) << "back to the stream's time: the one ahead was wrong";
  EXPECT_EQ(v[4], Verdict::InOrder);
  EXPECT_FALSE(clock.jump());
  EXPECT_EQ(clock.glitches(), 1u);
}

TEST(StreamClock, TwoStampsOnAnEarlierTimeAreAStepThatEndsTheStream) {
  StreamClock clock(0.1);
  const auto v = verdicts(clock, {100.0, 100.02, 100.04, 2.0, 2.02, 2.04, 100.06});
  EXPECT_EQ(v[3], Verdict::Behind);
  EXPECT_EQ(v[4], Verdict::AfterJump);
  EXPECT_EQ(v[5], Verdict::AfterJump);
  EXPECT_EQ(v[6], Verdict::AfterJump) << "after a step every sample is on an unknown clock";
  ASSERT_TRUE(clock.jump());
  EXPECT_EQ(clock.jump()->where, "line 5");
  EXPECT_NEAR(clock.jump()->back_s, 98.04, 1e-9);
  EXPECT_DOUBLE_EQ(clock.jump()->last_stamp, 100.04);
}

TEST(StreamClock, AStampThatIsNotANumberIsLeftToTheCaller) {
  StreamClock clock(0.1);
  EXPECT_EQ(clock.add(NAN, [] { return std::string("x"); }), Verdict::InOrder);
  EXPECT_EQ(clock.add(5.0, [] { return std::string("y"); }), Verdict::InOrder);
}

TEST(LiveClock, AJumpBackBeyondTheToleranceRestartsFromTheNewTime) {
  LiveClock clock(clock_tolerance::detections(0.5));
  EXPECT_DOUBLE_EQ(clock.tolerance(), 1.0) << "at least a second";
  EXPECT_FALSE(clock.jumpedBack(100.0));
  EXPECT_FALSE(clock.jumpedBack(99.5)) << "within the tolerance: late, not a jump";
  EXPECT_TRUE(clock.jumpedBack(10.0));
  EXPECT_DOUBLE_EQ(clock.lastJumpSeconds(), 90.0);
  EXPECT_FALSE(clock.jumpedBack(10.1)) << "the clock goes on from the new time";
  EXPECT_FALSE(clock.jumpedBack(NAN));
  EXPECT_EQ(clock.jumps(), 1u);
  EXPECT_DOUBLE_EQ(clock_tolerance::detections(3.0), 3.0) << "a wider reorder window widens it";
}

TEST(LiveClock, InputsLoopedTogetherAreOneJump) {
  // `rosbag play --loop`: the INS comes back first, the pod and the detections a few
  // hundredths later by about as much. One reset, not three.
  LiveClock clock(1.0);
  const std::size_t ins = 0, pod = 1, detections = 2;
  for (double t = 100.0; t <= 160.0; t += 0.02) {
    EXPECT_FALSE(clock.jumpedBack(t, ins));
    EXPECT_FALSE(clock.jumpedBack(t + 0.01, pod));
    EXPECT_FALSE(clock.jumpedBack(t + 0.005, detections));
  }
  EXPECT_TRUE(clock.jumpedBack(100.0, ins));
  EXPECT_NEAR(clock.lastJumpSeconds(), 60.0, 0.03);
  EXPECT_FALSE(clock.jumpedBack(100.03, pod)) << "back by as much: the new time";
  EXPECT_FALSE(clock.jumpedBack(100.04, detections));
  EXPECT_EQ(clock.jumps(), 1u);
  // The next loop is a jump again, whichever input comes back first.
  for (double t = 100.02; t <= 160.0; t += 0.02) {
    for (const std::size_t input : {ins, pod, detections}) clock.jumpedBack(t, input);
  }
  EXPECT_TRUE(clock.jumpedBack(100.0, detections));
  EXPECT_FALSE(clock.jumpedBack(100.0, ins));
  EXPECT_EQ(clock.jumps(), 2u);
}

TEST(LiveClock, AnInputOnAnotherClockIsNoJump) {
  // Detections on local time 8 h behind the INS, a pod on GPS time 18 s ahead, a
  // detector stamping in milliseconds: each input keeps its own time, none goes back.
  for (const double detections_offset : {-8 * 3600.0, 0.0}) {
    LiveClock clock(1.0);
    for (double t = 1.7e9; t <= 1.7e9 + 10.0; t += 0.02) {
      EXPECT_FALSE(clock.jumpedBack(t, 0));
      EXPECT_FALSE(clock.jumpedBack(t + 18.0, 1));
      EXPECT_FALSE(clock.jumpedBack(detections_offset == 0.0 ? t * 1e3 : t + detections_offset, 2));
    }
    EXPECT_EQ(clock.jumps(), 0u);
  }
}

TEST(LiveClock, OneInputGoingBackAloneIsAJump) {
  // An INS that reboots while the pod goes on: its samples are on a new time.
  LiveClock clock(1.0);
  for (double t = 100.0; t <= 110.0; t += 0.02) {
    clock.jumpedBack(t, 0);
    clock.jumpedBack(t, 1);
  }
  EXPECT_TRUE(clock.jumpedBack(106.0, 0));
  EXPECT_FALSE(clock.jumpedBack(110.02, 1));
  // Later the pod goes back by another amount: a jump of its own, not the INS's.
  EXPECT_TRUE(clock.jumpedBack(50.0, 1));
  EXPECT_EQ(clock.jumps(), 2u);
}

}  // namespace
}  // namespace sea_target_geolocation
