// Pixel ↔ ray: principal point, axes, distortion removal and its inverse.
#include <gtest/gtest.h>

#include "sea_target_geolocation/camera.h"

namespace sea_target_geolocation {
namespace {

TEST(Camera, CentreIsTheOpticalAxisAndAxesPointTheRightWay) {
  const CameraModel camera{CameraConfig{}};
  const Eigen::Vector3d centre = camera.rayFromPixel({320, 256}, 50);
  EXPECT_TRUE(centre.isApprox(Eigen::Vector3d(0, 50, 0), 1e-15));
  const Eigen::Vector3d below_right = camera.rayFromPixel({330, 266}, 50);
  EXPECT_NEAR(below_right.x(), 0.15, 1e-12);   // 10 px × 15 µm to the right
  EXPECT_NEAR(below_right.z(), -0.15, 1e-12);  // below the centre looks below the axis
}

TEST(Camera, ConfiguredPrincipalPoint) {
  CameraConfig config;
  config.principal_point_px = std::array<double, 2>{300.5, 250.25};
  const CameraModel camera{config};
  EXPECT_NEAR(camera.rayFromPixel({300.5, 250.25}, 75).norm(), 75.0, 1e-12);
}

TEST(Camera, ContainsIsTheSensorRectangle) {
  const CameraModel camera{CameraConfig{}};
  EXPECT_TRUE(camera.contains({0, 0}));
  EXPECT_TRUE(camera.contains({640, 512}));
  EXPECT_FALSE(camera.contains({-0.01, 10}));
  EXPECT_FALSE(camera.contains({10, 512.01}));
}

CameraConfig distorted() {
  CameraConfig config;
  config.distortion = {-0.12, 0.05, 0.001, -0.0008, 0.0};
  return config;
}

TEST(Camera, DistortionRoundTripsToAThousandthOfAPixel) {
  const CameraModel camera{distorted()};
  for (double u : {0.0, 50.0, 320.0, 600.0, 640.0}) {
    for (double v : {0.0, 128.0, 256.0, 512.0}) {
      const auto back = camera.pixelFromRay(camera.rayFromPixel({u, v}, 25.0), 25.0);
      ASSERT_TRUE(back.has_value());
      EXPECT_NEAR(back->u, u, 1e-3);
      EXPECT_NEAR(back->v, v, 1e-3);
    }
  }
}

TEST(Camera, DistortionIsRemovedNotIgnored) {
  const CameraModel plain{CameraConfig{}}, lens{distorted()};
  const Eigen::Vector3d a = plain.rayFromPixel({600, 500}, 25.0), b = lens.rayFromPixel({600, 500}, 25.0);
  // Barrel distortion (k1 < 0) pulls corners inwards; removing it pushes them out.
  EXPECT_GT(std::abs(b.x()), std::abs(a.x()) + 0.01);
}

TEST(Camera, JacobianMatchesFiniteDifferences) {
  for (const CameraConfig& config : {CameraConfig{}, distorted()}) {
    const CameraModel camera{config};
    const Pixel p{500, 100};
    const Eigen::Matrix3d j = camera.rayJacobian(p, 60.0);
    const double h = 1e-4;
    const Eigen::Vector3d du = (camera.rayFromPixel({p.u + h, p.v}, 60) - camera.rayFromPixel({p.u - h, p.v}, 60)) / (2 * h);
    const Eigen::Vector3d dv = (camera.rayFromPixel({p.u, p.v + h}, 60) - camera.rayFromPixel({p.u, p.v - h}, 60)) / (2 * h);
    const Eigen::Vector3d df = (camera.rayFromPixel(p, 60 + h) - camera.rayFromPixel(p, 60 - h)) / (2 * h);
    EXPECT_TRUE(j.col(0).isApprox(du, 1e-4));
    EXPECT_TRUE(j.col(1).isApprox(dv, 1e-4));
    EXPECT_TRUE(j.col(2).isApprox(df, 1e-4));
  }
}

TEST(Camera, BehindTheImagePlaneHasNoPixel) {
  const CameraModel camera{CameraConfig{}};
  EXPECT_FALSE(camera.pixelFromRay(Eigen::Vector3d(0, -1, 0), 50).has_value());
  EXPECT_FALSE(camera.pixelFromRay(Eigen::Vector3d(1, 0, 0), 50).has_value());
}

}  // namespace
}  // namespace sea_target_geolocation
