// The ray chain as data: the gimbal's senses, and every form derived from the one table
// (the pose, its attitude, the TF stages, the inverse) agreeing.
#include <gtest/gtest.h>

#include <random>

#include "sea_target_geolocation/geometry/chain.h"
#include "sea_target_geolocation/geometry/frame_chain.h"
#include "sea_target_geolocation/geometry/geolocator.h"
#include "sea_target_geolocation/geometry/gimbal.h"
#include "sea_target_geolocation/geometry/line_of_sight.h"
#include "support.h"

namespace sea_target_geolocation {
namespace {

const Eigen::Vector3d kRight = Eigen::Vector3d::UnitX(), kForward = Eigen::Vector3d::UnitY();

Eigen::Matrix3d gimbal(double pan_deg, double tilt_deg, const GimbalSigns& signs) {
  PodAngles pod;
  pod.pan_deg = pan_deg;
  pod.tilt_deg = tilt_deg;
  return podBaseFromCameraRotation(signs, pod);
}

TEST(Gimbal, ReferencePodPanCcwTiltUp) {
  const GimbalSigns reference;
  const Eigen::Vector3d left = gimbal(90, 0, reference) * kForward;
  EXPECT_TRUE(left.isApprox(-kRight, 1e-12));  // ccw seen from above: forward → left
  const Eigen::Vector3d up = gimbal(0, 30, reference) * kForward;
  EXPECT_NEAR(up.z(), 0.5, 1e-12);
  const GimbalSigns flipped{-1.0, -1.0};
  EXPECT_TRUE((gimbal(-90, -30, flipped) * kForward).isApprox(gimbal(90, 30, reference) * kForward, 1e-12));
}

/// A random configuration (installation, gimbal signs), INS pose and pod state.
struct Draw {
  Config config = test::ellipsoidConfig();
  InsPose ins;
  PodAngles pod;
};

Draw draw(test::Sweep& s) {
  Draw d;
  d.config.install = {s.uniform(-180, 180), s.uniform(-10, 10), s.uniform(-10, 10), std::nullopt};
  d.config.pod = {s.uniform(0, 1) < 0.5 ? 1.0 : -1.0, s.uniform(0, 1) < 0.5 ? 1.0 : -1.0,
                  s.uniform(0, 1) < 0.5 ? 1.0 : -1.0};
  d.ins = {s.uniform(-80, 80), s.uniform(-180, 180), s.uniform(10, 3000),
           s.uniform(0, 360),  s.uniform(-30, 30),   s.uniform(-40, 40)};
  d.pod = {s.uniform(-180, 180), s.uniform(-90, 30), 50.0, s.uniform(-45, 45)};
  return d;
}

// The locator's pose, the line of sight the filter measures and the TF stages are all
// products of the one table: equal to the rounding of nine 3×3 products (1e-12).
TEST(Chain, ThePoseTheLineOfSightAndTheTfStagesAreTheSameProduct) {
  test::Sweep s;
  for (int i = 0; i < 200; ++i) {
    const Draw d = draw(s);
    const Eigen::Matrix3d chain = enuFromCameraRotation(rayChain(d.config, d.ins, d.pod));
    const Geolocator locator(d.config, GeoidGrids{});
    const PoseGeometry pose = locator.prepare(d.ins, d.pod);
    ASSERT_TRUE(pose.ok()) << pose.detail;
    EXPECT_LT((pose.enu_from_camera - chain).norm(), 1e-12);
    EXPECT_LT((enuFromCamera(d.config, d.ins, d.pod) - chain).norm(), 1e-12);
    // The TF tree's forward-left-up frames, with the map at the platform: each stage is
    // the FLU twin Fᵀ·R·F of the core's, so the product is C_enu←camera·F.
    const FrameChain tf = frameChain(d.config, {d.ins.lat_deg, d.ins.lon_deg, d.ins.height_m}, d.ins, d.pod);
    const Eigen::Matrix3d tf_product = tf.map_from_base_link.linear() * tf.base_link_from_pod_base.linear() *
                                       tf.pod_base_from_pod_pan.linear() * tf.pod_pan_from_pod_camera.linear();
    EXPECT_LT((tf_product * rfuFromFlu().transpose() - chain).norm(), 1e-12);
  }
}

// The Jacobian's rotation axes come from the same steps: turning step k's angle by h
// turns the optical axis by h·(axis_k × d), to first order (h = 1e-6 rad: the second
// order is 1e-12, the differencing error ~1e-10 of the unit vector).
TEST(Chain, EachStepsAxisIsTheDerivativeOfTheRay) {
  test::Sweep s;
  for (int i = 0; i < 50; ++i) {
    const Draw d = draw(s);
    const Geolocator locator(d.config, GeoidGrids{});
    const PoseGeometry pose = locator.prepare(d.ins, d.pod);
    ASSERT_TRUE(pose.ok());
    const Eigen::Vector3d ray = pose.ecef_from_camera * Eigen::Vector3d::UnitY();
    Chain chain = rayChain(d.config, d.ins, d.pod);
    const double h = 1e-6;
    for (int k = 0; k < kChainAngles; ++k) {
      Chain turned = chain;
      turned[k].angle_rad += h;
      const Eigen::Vector3d moved = pose.ecef_from_enu * enuFromCameraRotation(turned) * Eigen::Vector3d::UnitY();
      const Eigen::Vector3d expected = h * pose.rotation_axis_ecef[k].cross(ray);
      EXPECT_LT((moved - ray - expected).norm(), 1e-9 * h * 1e3) << "step " << k;
    }
  }
}

// The inverse (pointing) undoes the gimbal stage for either sign convention: the
// optical axis of the angles found is the direction asked for.
TEST(Chain, TheGimbalInversePointsTheOpticalAxisAlongTheDirection) {
  test::Sweep s;
  for (int i = 0; i < 200; ++i) {
    const Draw d = draw(s);
    Eigen::Vector3d direction(s.uniform(-1, 1), s.uniform(-1, 1), s.uniform(-1, 1));
    direction.normalize();
    const PodAngles pod = podAnglesToward(d.config, d.ins, direction, 50.0);
    EXPECT_LT((enuFromCamera(d.config, d.ins, pod) * Eigen::Vector3d::UnitY() - direction).norm(), 1e-12);
    EXPECT_EQ(pod.roll_deg, 0.0);
  }
}

}  // namespace
}  // namespace sea_target_geolocation
