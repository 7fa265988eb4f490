// The TF frame chain (docs/frames.md): a pixel ray taken through tf2 from
// pod_camera_optical to earth equals the core's line of sight to 1e-9.
#include <gtest/gtest.h>
#include <tf2/buffer_core.h>
#include <tf2_eigen/tf2_eigen.h>

#include <GeographicLib/Geodesic.hpp>
#include <random>

#include "sea_target_geolocation/ros/frame_chain.h"
#include "sea_target_geolocation/geometry/geolocator.h"
#include "sea_target_geolocation/io/geoid_files.h"

namespace sea_target_geolocation {
namespace {

TEST(FrameChain, TfChainAndCoreGiveTheSameRay) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u01(0, 1);
  for (int trial = 0; trial < 200; ++trial) {
    Config config;
    config.pod.pan = u01(rng) < 0.5 ? 1.0 : -1.0;
    config.pod.tilt = u01(rng) < 0.5 ? 1.0 : -1.0;
    config.install = {360 * u01(rng) - 180, 40 * u01(rng) - 20, 40 * u01(rng) - 20, std::nullopt};
    const InsPose ins{-60 + 120 * u01(rng), 360 * u01(rng) - 180, 20 + 3000 * u01(rng),
                      trial % 7 == 0 ? 359.99 : 360 * u01(rng), 30 * u01(rng) - 15, 40 * u01(rng) - 20};
    // Every other trial on a rolling (three-axis) gimbal, either roll sign.
    config.pod.roll = u01(rng) < 0.5 ? 1.0 : -1.0;
    const PodAngles pod{360 * u01(rng) - 180, -90 + 100 * u01(rng), 25 + 125 * u01(rng),
                        trial % 2 == 0 ? 360 * u01(rng) - 180 : 0.0};
    // The map datum up to 30 km from the platform: the ENU frames differ by ~0.3°.
    GeodeticPoint datum;
    GeographicLib::Geodesic::WGS84().Direct(ins.lat_deg, ins.lon_deg, 360 * u01(rng), 30000 * u01(rng), datum.lat_deg,
                                            datum.lon_deg);
    datum.height_m = 0.0;
    const FrameChain chain = frameChain(config, datum, ins, pod);

    tf2::BufferCore buffer;
    const ros::Time stamp(1682906400, 0);
    for (const auto& t : staticTransforms(chain)) buffer.setTransform(t, "test", true);
    for (const auto& t : movingTransforms(chain, stamp)) buffer.setTransform(t, "test", false);
    const Eigen::Isometry3d earth_from_optical =
        tf2::transformToEigen(buffer.lookupTransform(frames::kEarth, frames::kPodCameraOptical, stamp));

    const Geolocator locator(config, loadGeoidGrids(config));
    const PoseGeometry pose = locator.prepare(ins, pod);
    ASSERT_TRUE(pose.ok());
    const Pixel pixel{640 * u01(rng), 512 * u01(rng)};
    const Eigen::Vector3d core = (pose.ecef_from_camera * locator.camera().rayFromPixel(pixel, pod.focal_mm)).normalized();
    const Eigen::Vector3d via_tf = earth_from_optical.linear() * opticalRay(locator.camera(), pixel, pod.focal_mm);
    EXPECT_LT((core - via_tf).norm(), 1e-9) << "trial " << trial;
    // And the camera sits at the INS position (to a micrometre of ECEF).
    EXPECT_LT((earth_from_optical.translation() - pose.ecef).norm(), 1e-6) << "trial " << trial;
    // The attitude the Geolocator takes from TF is the core's own.
    EXPECT_LT((enuFromCamera(pose.ecef_from_enu, earth_from_optical.linear()) - pose.enu_from_camera).norm(), 1e-9)
        << "trial " << trial;
  }
}

TEST(FrameChain, OpticalFrameIsZForwardXRightYDown) {
  const Config config;
  const CameraModel camera(config.camera);
  EXPECT_TRUE(opticalRay(camera, {320, 256}, 50).isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
  const Eigen::Vector3d below_right = opticalRay(camera, {400, 300}, 50);
  EXPECT_GT(below_right.x(), 0.0);
  EXPECT_GT(below_right.y(), 0.0);
}

TEST(FrameChain, BaseLinkIsForwardLeftUp) {
  // Heading 90° (east), level: base_link x points east and y north in the map.
  const GeodeticPoint datum{38.0, 121.0, 0.0};
  const FrameChain chain = frameChain(Config{}, datum, {38.0, 121.0, 100.0, 90.0, 0.0, 0.0}, {0.0, 0.0, 50.0});
  EXPECT_TRUE((chain.map_from_base_link.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitX(), 1e-12));
  EXPECT_TRUE((chain.map_from_base_link.linear() * Eigen::Vector3d::UnitY()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_NEAR(chain.map_from_base_link.translation().z(), 100.0, 1e-6);
  // The reference installation (ψ_i = 180°) points the pod's zero azimuth aft.
  EXPECT_TRUE((chain.base_link_from_pod_base.linear() * Eigen::Vector3d::UnitX()).isApprox(-Eigen::Vector3d::UnitX(), 1e-12));
  EXPECT_THROW(frameChain(Config{}, datum, {95.0, 121.0, 100.0, 0.0, 0.0, 0.0}, {0, 0, 50}), std::invalid_argument);
}

}  // namespace
}  // namespace sea_target_geolocation
