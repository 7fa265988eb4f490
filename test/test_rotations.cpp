// The Euler forms of SPEC §2: directions of each angle, recovery, wrapping.
#include <gtest/gtest.h>

#include <random>

#include "sea_target_geolocation/rotations.h"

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

TEST(Gimbal, ReferencePodPanCcwTiltUp) {
  const GimbalSigns reference;
  const Eigen::Vector3d left = podBaseFromCamera(deg2rad(90), 0, reference) * kForward;
  EXPECT_TRUE(left.isApprox(-kRight, 1e-12));  // ccw seen from above: forward → left
  const Eigen::Vector3d up = podBaseFromCamera(0, deg2rad(30), reference) * kForward;
  EXPECT_NEAR(up.z(), 0.5, 1e-12);
  const GimbalSigns flipped{-1.0, -1.0};
  EXPECT_TRUE((podBaseFromCamera(deg2rad(-90), deg2rad(-30), flipped) * kForward)
                  .isApprox(podBaseFromCamera(deg2rad(90), deg2rad(30), reference) * kForward, 1e-12));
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
