// The Euler form (docs/frames.md): the direction of each angle, recovery, wrapping,
// and REP-103's orientations read as INS attitudes.
#include <gtest/gtest.h>

#include <array>
#include <random>

#include "sea_target_geolocation/geometry/frame_chain.h"
#include "sea_target_geolocation/geometry/rotations.h"

namespace sea_target_geolocation {
namespace {

const Eigen::Vector3d kRight = Eigen::Vector3d::UnitX(), kForward = Eigen::Vector3d::UnitY(),
                      kUp = Eigen::Vector3d::UnitZ();

TEST(Euler, ElementaryRotationsAreActiveAndCounterClockwise) {
  EXPECT_TRUE((Az(deg2rad(90)) * kRight).isApprox(kForward, 1e-12));  // x → y seen from +z
  EXPECT_TRUE((Ax(deg2rad(90)) * kForward).isApprox(kUp, 1e-12));     // y → z seen from +x
  EXPECT_TRUE((Ay(deg2rad(90)) * kUp).isApprox(kRight, 1e-12));       // z → x seen from +y
}

TEST(Euler, ElementaryRotationsEqualEigenAngleAxis) {
  for (double a : {-3.0, -0.5, 0.0, 0.3, 2.9}) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Matrix3d expected = Eigen::AngleAxisd(a, Eigen::Vector3d::Unit(k)).toRotationMatrix();
      EXPECT_TRUE(elementaryRotation(static_cast<Axis>(k), a).isApprox(expected, 1e-14));
    }
  }
}

TEST(Euler, HeadingClockwisePitchNoseUpRollRightWingDown) {
  // ENU: x east, y north, z up; body: x right, y forward, z up.
  EXPECT_TRUE((rotationFromHeadingPitchRoll(deg2rad(90), 0, 0) * kForward).isApprox(kRight, 1e-12));  // nose east
  const Eigen::Vector3d nose = rotationFromHeadingPitchRoll(0, deg2rad(10), 0) * kForward;
  EXPECT_NEAR(nose.z(), std::sin(deg2rad(10)), 1e-12);
  const Eigen::Vector3d right_wing = rotationFromHeadingPitchRoll(0, 0, deg2rad(10)) * kRight;
  EXPECT_NEAR(right_wing.z(), -std::sin(deg2rad(10)), 1e-12);
}

TEST(Euler, RecoveryRoundTripsIncludingNorth) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> heading(0, 360), pitch(-89, 89), roll(-179, 179);
  for (int i = 0; i < 2000; ++i) {
    double h = i < 4 ? std::array<double, 4>{0.0, 0.01, 359.99, 180.0}[i] : heading(rng);
    const double p = pitch(rng), r = roll(rng);
    const auto back = headingPitchRollFromRotation(rotationFromHeadingPitchRoll(deg2rad(h), deg2rad(p), deg2rad(r)));
    EXPECT_NEAR(wrapDeg180(rad2deg(back.heading_rad) - h), 0.0, 1e-9);
    EXPECT_NEAR(rad2deg(back.pitch_rad), p, 1e-9);
    EXPECT_NEAR(rad2deg(back.roll_rad), r, 1e-9);
  }
}

TEST(Wrap, Ranges) {
  EXPECT_DOUBLE_EQ(wrapDeg180(190), -170);
  EXPECT_DOUBLE_EQ(wrapDeg180(-180), 180);
  EXPECT_DOUBLE_EQ(wrapDeg180(180), 180);
  EXPECT_NEAR(wrapDeg180(359.9 - 0.1), -0.2, 1e-12);
  EXPECT_DOUBLE_EQ(wrapDeg360(-0.5), 359.5);
  EXPECT_DOUBLE_EQ(wrapDeg360(720), 0);
}

}  // namespace
}  // namespace sea_target_geolocation

// REP-103: base_link is x forward, y left, z up, its orientation the rotation ENU ← base_link.
namespace {
sea_target_geolocation::HeadingPitchRoll fromRep103(const Eigen::Quaterniond& q) {
  return sea_target_geolocation::insAttitudeFromEnuOrientation(q);
}
Eigen::Quaterniond about(const Eigen::Vector3d& axis, double deg) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(deg * M_PI / 180.0, axis));
}
}  // namespace

TEST(Rep103, YawZeroFacesEastAndYawCounterClockwiseTurnsTheHeadingBack) {
  using sea_target_geolocation::rad2deg;
  EXPECT_NEAR(rad2deg(fromRep103(Eigen::Quaterniond::Identity()).heading_rad), 90.0, 1e-9) << "x forward = east";
  EXPECT_NEAR(rad2deg(fromRep103(about(Eigen::Vector3d::UnitZ(), 90)).heading_rad), 0.0, 1e-9) << "yaw +90° = north";
  EXPECT_NEAR(rad2deg(fromRep103(about(Eigen::Vector3d::UnitZ(), -30)).heading_rad), 120.0, 1e-9);
  EXPECT_NEAR(rad2deg(fromRep103(about(Eigen::Vector3d::UnitZ(), 180)).heading_rad), 270.0, 1e-9) << "west";
}

TEST(Rep103, NoseUpIsNegativeRotationAboutLeftAndRightWingDownIsPositiveAboutForward) {
  using sea_target_geolocation::rad2deg;
  // Facing north (yaw 90°), then the body's own pitch and roll.
  const Eigen::Quaterniond north = about(Eigen::Vector3d::UnitZ(), 90);
  const auto up = fromRep103(north * about(Eigen::Vector3d::UnitY(), -10));
  EXPECT_NEAR(rad2deg(up.pitch_rad), 10.0, 1e-9) << "REP-103 pitch about y (left) is nose-down positive";
  EXPECT_NEAR(rad2deg(up.roll_rad), 0.0, 1e-9);
  EXPECT_NEAR(rad2deg(up.heading_rad), 0.0, 1e-9);
  const auto right_down = fromRep103(north * about(Eigen::Vector3d::UnitX(), 5));
  EXPECT_NEAR(rad2deg(right_down.roll_rad), 5.0, 1e-9) << "about x forward, +: the left wing rises";
  EXPECT_NEAR(rad2deg(right_down.pitch_rad), 0.0, 1e-9);
}

TEST(Rep103, RoundTripThroughTheChainsBaseLinkRotation) {
  using namespace sea_target_geolocation;
  std::mt19937 rng(103);
  std::uniform_real_distribution<double> heading(0.0, 360.0), pitch(-80.0, 80.0), roll(-170.0, 170.0);
  for (int i = 0; i < 1000; ++i) {
    const double h = heading(rng), p = pitch(rng), r = roll(rng);
    // What FrameChain publishes as map ← base_link: ENU ← RFU body · RFU ← FLU.
    const Eigen::Matrix3d enu_from_flu =
        rotationFromHeadingPitchRoll(deg2rad(h), deg2rad(p), deg2rad(r)) * rfuFromFlu();
    const HeadingPitchRoll back = insAttitudeFromEnuOrientation(Eigen::Quaterniond(enu_from_flu));
    EXPECT_NEAR(wrapDeg180(rad2deg(back.heading_rad) - h), 0.0, 1e-9);
    EXPECT_NEAR(rad2deg(back.pitch_rad), p, 1e-9);
    EXPECT_NEAR(wrapDeg180(rad2deg(back.roll_rad) - r), 0.0, 1e-9);
  }
}
