// Pixel ↔ ray: principal point, axes, distortion removal and its inverse.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>

#include "sea_target_geolocation/geometry/camera.h"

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

// A CameraInfo's K and D mean what OpenCV means by them: the ray of a pixel is OpenCV's
// undistorted normalised point (x', y') as (x', 1, −y') in C, whatever the pitch chosen.
TEST(Camera, IntrinsicsGiveOpenCvsRays) {
  Intrinsics k;
  k.width_px = 1280;
  k.height_px = 1024;
  k.fx_px = 3400.0;
  k.fy_px = 3380.0;  // not square pixels
  k.cx_px = 652.5;
  k.cy_px = 498.25;
  k.distortion = {-0.21, 0.08, 0.0012, -0.0007, 0.01};
  for (double pitch : {0.012, 0.0345}) {
    double focal = 0.0;
    const CameraModel camera(cameraFromIntrinsics(k, pitch, focal));
    EXPECT_DOUBLE_EQ(focal, 3400.0 * pitch);
    const cv::Matx33d K(k.fx_px, 0, k.cx_px, 0, k.fy_px, k.cy_px, 0, 0, 1);
    const std::vector<double> D(k.distortion.begin(), k.distortion.end());
    for (const Pixel& p : {Pixel{0, 0}, Pixel{1280, 0}, Pixel{640, 512}, Pixel{100, 900}, Pixel{1200, 1000}}) {
      std::vector<cv::Point2d> in{{p.u, p.v}}, out;
      cv::undistortPoints(in, out, K, D, cv::noArray(), cv::noArray(),
                          cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-12));
      const Eigen::Vector3d ray = camera.rayFromPixel(p, focal);
      // (x, f, −y) mm: x/f and −z/f are the normalised coordinates.
      EXPECT_NEAR(ray.x() / ray.y(), out[0].x, 1e-7) << p.u << "," << p.v;  // 1e-7 rad ≈ 0.3 mpx here
      EXPECT_NEAR(-ray.z() / ray.y(), out[0].y, 1e-7) << p.u << "," << p.v;
    }
  }
}

// A focal length the camera cannot have: a field of view over 170° (metres), or outside
// the lens's configured zoom range (centimetres, a zoom factor); 1 % of rounding allowed.
TEST(Camera, AFocalLengthThisCameraCannotHaveIsNamed) {
  CameraConfig config;  // 640 × 15 µm: 9.6 mm wide, 0.42 mm is 170°
  EXPECT_EQ(CameraModel(config).focalProblem(2.5), nullptr) << "a wide lens is legal without a range";
  EXPECT_NE(CameraModel(config).focalProblem(0.025), nullptr);
  EXPECT_NE(CameraModel(config).focalProblem(std::nan("")), nullptr);
  config.focal_range_mm = std::array<double, 2>{25.0, 150.0};
  const CameraModel zoom(config);
  for (double f : {25.0, 24.8, 80.0, 150.0, 151.4}) EXPECT_EQ(zoom.focalProblem(f), nullptr) << f;
  for (double f : {2.5, 15.0, 24.7, 151.6, 250.0}) {
    const char* why = zoom.focalProblem(f);
    ASSERT_NE(why, nullptr) << f;
    EXPECT_NE(std::string(why).find("camera.focal_range_mm"), std::string::npos) << why;
  }
}

TEST(Camera, IntrinsicsThatAreNoCameraAreRefused) {
  Intrinsics k;
  k.width_px = 640;
  k.height_px = 512;
  k.fx_px = k.fy_px = 1000;
  k.cx_px = 320;
  k.cy_px = 256;
  double focal = 0.0;
  EXPECT_NO_THROW(cameraFromIntrinsics(k, 0.015, focal));
  Intrinsics bad = k;
  bad.fx_px = 0;  // an uncalibrated CameraInfo has K all zero
  EXPECT_THROW(cameraFromIntrinsics(bad, 0.015, focal), ConfigError);
  bad = k;
  bad.cx_px = 700;
  EXPECT_THROW(cameraFromIntrinsics(bad, 0.015, focal), ConfigError);
  bad = k;
  bad.distortion[0] = NAN;
  EXPECT_THROW(cameraFromIntrinsics(bad, 0.015, focal), ConfigError);
  bad = k;
  bad.width_px = 0;
  EXPECT_THROW(cameraFromIntrinsics(bad, 0.015, focal), ConfigError);
}

}  // namespace
}  // namespace sea_target_geolocation
