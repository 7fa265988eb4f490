// Installation calibration (docs/cli.md): exact recovery, honest sigmas under noise,
// degenerate geometry and outliers named.
#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/Geodesic.hpp>
#include <gtest/gtest.h>

#include <random>

#include "sea_target_geolocation/estimation/calibration.h"
#include "sea_target_geolocation/geometry/gimbal.h"
#include "sea_target_geolocation/io/config_yaml.h"
#include "sea_target_geolocation/io/geoid_files.h"
#include "support.h"

namespace sea_target_geolocation {
namespace {

// (A named default configuration: GCC 12 warns of uninitialised strings in some
// inlined Config{} temporaries.)
const Config kDefaults;

struct Noise {
  double heading_deg = 0, pitch_deg = 0, roll_deg = 0, pan_deg = 0, tilt_deg = 0, pixel_px = 0, position_m = 0;
};

Noise table21() { return {0.04, 0.02, 0.02, 0.02, 0.02, 1.0, 0.02}; }

/// Surveyed points seen from a platform on a hill: @p n points spread over azimuth
/// (or within @p cone_deg of one direction) and over the image, with the true
/// installation @p truth; the observations carry @p noise.
/// With @p max_roll_deg the gimbal rolls by up to that much at each point (docs/frames.md).
std::vector<CalibrationPoint> surveyedPoints(const InstallConfig& truth, int n, std::uint64_t seed, const Noise& noise = {},
                                             double cone_deg = 360.0, double max_roll_deg = 0.0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0, 1);
  std::normal_distribution<double> normal;
  Config true_config;
  true_config.install = truth;
  const Geolocator locator{true_config, loadGeoidGrids(true_config)};
  std::vector<CalibrationPoint> points;
  for (int trial = 0; static_cast<int>(points.size()) < n && trial < 100 * n; ++trial) {
    InsPose ins{38.9, 121.6, 120.0, 360 * u01(rng), -3 + 6 * u01(rng), -3 + 6 * u01(rng)};
    const double azimuth = cone_deg >= 360 ? 360 * u01(rng) : 40.0 + cone_deg * (u01(rng) - 0.5);
    if (cone_deg < 360) ins.heading_deg = 30.0;  // a fixed platform looking one way
    GeodeticPoint target;
    GeographicLib::Geodesic::WGS84().Direct(ins.lat_deg, ins.lon_deg, azimuth, 1000 + 4000 * u01(rng), target.lat_deg,
                                            target.lon_deg);
    target.height_m = 2.0;
    const Eigen::Vector3d ecef = test::ecefFromGeodetic(target.lat_deg, target.lon_deg, target.height_m);
    Eigen::Vector3d aim = test::directionEnu(ins, ecef);
    const double half = 0.8 * std::atan(0.5 * 512 * 0.015 / 50.0);
    aim = (Az(half * (2 * u01(rng) - 1)) * Ax(half * (2 * u01(rng) - 1)) * aim).normalized();
    Observation o;
    o.ins = ins;
    o.pod = podAnglesToward(true_config, ins, aim, 50.0);
    if (max_roll_deg > 0.0) o.pod.roll_deg = max_roll_deg * (2 * u01(rng) - 1);
    const auto pixel = locator.project(locator.prepare(o.ins, o.pod), ecef);
    if (!pixel || !locator.camera().contains(*pixel)) continue;
    o.pixel = *pixel;
    // What the instruments report.
    o.ins.heading_deg = wrapDeg360(o.ins.heading_deg + noise.heading_deg * normal(rng));
    o.ins.pitch_deg += noise.pitch_deg * normal(rng);
    o.ins.roll_deg += noise.roll_deg * normal(rng);
    o.pod.pan_deg += noise.pan_deg * normal(rng);
    o.pod.tilt_deg += noise.tilt_deg * normal(rng);
    o.pixel.u += noise.pixel_px * normal(rng);
    o.pixel.v += noise.pixel_px * normal(rng);
    o.ins.lat_deg += noise.position_m * normal(rng) / 111000.0;
    points.push_back({"p" + std::to_string(points.size() + 1), o, target});
  }
  return points;
}

double angleError(double a, double b) { return std::abs(wrapDeg180(a - b)); }

void expectRecovered(const CalibrationResult& r, const InstallConfig& truth, double tolerance_deg) {
  EXPECT_LT(angleError(r.heading_deg, truth.heading_deg), tolerance_deg);
  EXPECT_LT(angleError(r.pitch_deg, truth.pitch_deg), tolerance_deg);
  EXPECT_LT(angleError(r.roll_deg, truth.roll_deg), tolerance_deg);
}

TEST(Calibration, NoiseFreeRecoveryFromTwoAndThirtyPoints) {
  const InstallConfig truth{173.1, -0.97, -0.42, std::nullopt};
  for (int n : {2, 30}) {
    const auto points = surveyedPoints(truth, n, 1);
    ASSERT_EQ(static_cast<int>(points.size()), n);
    const CalibrationResult r = calibrateInstallation(kDefaults, {}, points);
    expectRecovered(r, truth, 0.01);
    EXPECT_LT(r.rms_deg, 1e-6) << n;
    EXPECT_EQ(r.used, static_cast<std::size_t>(n));
  }
}

// A three-axis gimbal's roll turns each point's pixel about the image centre: the
// calibration must take it through the chain (and is far off when it is dropped).
TEST(Calibration, NoiseFreeRecoveryWithARollingGimbal) {
  const InstallConfig truth{173.1, -0.97, -0.42, std::nullopt};
  auto points = surveyedPoints(truth, 30, 3, {}, 360.0, 60.0);
  ASSERT_EQ(points.size(), 30u);
  expectRecovered(calibrateInstallation(kDefaults, {}, points), truth, 0.01);
  for (auto& p : points) p.observation.pod.roll_deg = 0.0;
  EXPECT_GT(calibrateInstallation(kDefaults, {}, points).rms_deg, 0.1);
}

TEST(Calibration, NoiseFreeRecoveryOfRandomInstallations) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> heading(-180, 180), tilt(-20, 20);
  for (int trial = 0; trial < 20; ++trial) {
    const InstallConfig truth{heading(rng), tilt(rng), tilt(rng), std::nullopt};
    const auto points = surveyedPoints(truth, trial % 2 ? 2 : 30, 100 + trial);
    const CalibrationResult r = calibrateInstallation(kDefaults, {}, points);
    expectRecovered(r, truth, 0.01);
  }
}

TEST(Calibration, TableTwoOneNoiseTwentyPointsWithinFiveHundredthsAndHonestSigma) {
  const InstallConfig truth{173.1, -0.97, -0.42, std::nullopt};
  std::array<double, 3> sum_sq_error{}, sum_sq_sigma{};
  const int trials = 200;
  int within = 0;
  for (int t = 0; t < trials; ++t) {
    const CalibrationResult r = calibrateInstallation(kDefaults, {}, surveyedPoints(truth, 20, 1000 + t, table21()));
    const double errors[] = {wrapDeg180(r.heading_deg - truth.heading_deg), r.pitch_deg - truth.pitch_deg,
                             r.roll_deg - truth.roll_deg};
    bool all = true;
    for (int a = 0; a < 3; ++a) {
      sum_sq_error[a] += errors[a] * errors[a];
      sum_sq_sigma[a] += r.sigma_deg[a] * r.sigma_deg[a];
      all &= std::abs(errors[a]) <= 0.05;
    }
    within += all;
  }
  // The bound asked of calibration, per angle, in (nearly) every trial.
  EXPECT_GE(within, trials * 98 / 100);
  for (int a = 0; a < 3; ++a) {
    // Honest 1σ: the spread of the errors matches the reported sigma (a 200-trial
    // RMS is good to ~5 %; 25 % allows for the outlier screening trimming tails).
    const double ratio = std::sqrt(sum_sq_error[a] / trials) / std::sqrt(sum_sq_sigma[a] / trials);
    EXPECT_GT(ratio, 0.75) << "angle " << a;
    EXPECT_LT(ratio, 1.25) << "angle " << a;
  }
}

TEST(Calibration, MorePointsCalibrateBetter) {
  const InstallConfig truth{173.1, -0.97, -0.42, std::nullopt};
  auto rms_error = [&](int n) {
    double sum = 0;
    for (int t = 0; t < 40; ++t) {
      const CalibrationResult r = calibrateInstallation(kDefaults, {}, surveyedPoints(truth, n, 5000 + t, table21()));
      sum += std::pow(wrapDeg180(r.heading_deg - truth.heading_deg), 2) + std::pow(r.pitch_deg - truth.pitch_deg, 2) +
             std::pow(r.roll_deg - truth.roll_deg, 2);
    }
    return std::sqrt(sum / 40);
  };
  const double e3 = rms_error(3), e10 = rms_error(10), e30 = rms_error(30);
  EXPECT_GT(e3, e10);
  EXPECT_GT(e10, e30);
  EXPECT_GT(e3, 1.8 * e30);  // ~√10 in theory
}

TEST(Calibration, NarrowConeWarnsAndNamesTheAxis) {
  const InstallConfig truth{173.1, -0.97, -0.42, std::nullopt};
  const CalibrationResult r = calibrateInstallation(kDefaults, {}, surveyedPoints(truth, 10, 9, table21(), 2.0));
  bool warned = false;
  for (const auto& w : r.warnings) warned |= w.find("poorly determined") != std::string::npos;
  EXPECT_TRUE(warned);
  const CalibrationResult spread = calibrateInstallation(kDefaults, {}, surveyedPoints(truth, 10, 9, table21()));
  for (const auto& w : spread.warnings) EXPECT_EQ(w.find("lines of sight lie within"), std::string::npos) << w;
  const CalibrationResult two = calibrateInstallation(kDefaults, {}, surveyedPoints(truth, 2, 9, table21()));
  ASSERT_FALSE(two.warnings.empty());
  EXPECT_NE(two.warnings.front().find("only 2 points"), std::string::npos);
}

TEST(Calibration, GrossOutlierIsRejectedAndNamed) {
  const InstallConfig truth{173.1, -0.97, -0.42, std::nullopt};
  auto points = surveyedPoints(truth, 10, 11, table21());
  points[6].observation.pixel.u += 40.0;  // a mis-clicked pixel: 0.7° off
  const CalibrationResult r = calibrateInstallation(kDefaults, {}, points);
  EXPECT_TRUE(r.points[6].outlier);
  int rejected = 0;
  for (const auto& p : r.points) rejected += p.outlier;
  EXPECT_EQ(rejected, 1);
  bool named = false;
  for (const auto& w : r.warnings) named |= w.find("'p7'") != std::string::npos;
  EXPECT_TRUE(named);
  expectRecovered(r, truth, 0.05);
  EXPECT_EQ(r.used, 9u);
}

TEST(Calibration, LeaveOneOutPredictsWorseThanTheFitButClose) {
  const InstallConfig truth{173.1, -0.97, -0.42, std::nullopt};
  const CalibrationResult r = calibrateInstallation(kDefaults, {}, surveyedPoints(truth, 15, 12, table21()));
  EXPECT_GT(r.leave_one_out_rms_deg, r.rms_deg);
  EXPECT_LT(r.leave_one_out_rms_deg, 2.0 * r.rms_deg);
  EXPECT_GT(r.rms_m, 0.0);
}

// One point given 50 times "calibrated" with a sigma of 2e-9 degrees.
TEST(Calibration, RepeatedObservationsAreOneAndDegenerateGeometryIsRefused) {
  const InstallConfig truth{173.1, -0.97, -0.42, std::nullopt};
  const auto points = surveyedPoints(truth, 3, 21, table21());
  EXPECT_THROW(calibrateInstallation(kDefaults, {}, std::vector<CalibrationPoint>(50, points[0])), std::invalid_argument);
  // Two distinct observations, each 25 times: the sigmas of two, not of fifty.
  std::vector<CalibrationPoint> repeated;
  for (int i = 0; i < 25; ++i) repeated.insert(repeated.end(), {points[0], points[1]});
  const CalibrationResult r = calibrateInstallation(kDefaults, {}, repeated);
  const CalibrationResult two = calibrateInstallation(kDefaults, {}, {points[0], points[1]});
  EXPECT_EQ(r.used, 2u);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(r.sigma_deg[a], two.sigma_deg[a], 1e-12);
  EXPECT_TRUE(r.points[2].duplicate);
  // Never more confident than the sensors allow: noise-free points still get the
  // configured noise of one observation (0.04° heading ...), so sigmas of ~0.01°, not 0.
  const CalibrationResult clean = calibrateInstallation(kDefaults, {}, surveyedPoints(truth, 20, 22));
  for (int a = 0; a < 3; ++a) EXPECT_GT(clean.sigma_deg[a], 1e-3);
}

TEST(Calibration, YamlAppliesAsAConfigFile) {
  const InstallConfig truth{173.1, -0.97, -0.42, std::nullopt};
  const auto points = surveyedPoints(truth, 8, 13, table21());
  const CalibrationResult r = calibrateInstallation(kDefaults, {}, points);
  Config c;
  applyConfigText(c, calibrationYaml(r, points.size()), "install.yaml");
  EXPECT_NEAR(c.install.heading_deg, r.heading_deg, 1e-8);
  EXPECT_NEAR(c.install.pitch_deg, r.pitch_deg, 1e-8);
  EXPECT_NEAR(c.install.roll_deg, r.roll_deg, 1e-8);
  ASSERT_TRUE(c.install.sigma_deg.has_value());
  EXPECT_NEAR((*c.install.sigma_deg)[0], r.sigma_deg[0], 1e-9);
}

TEST(Calibration, FewerThanTwoPointsIsAnError) {
  const auto points = surveyedPoints(InstallConfig{}, 1, 14);
  EXPECT_THROW(calibrateInstallation(kDefaults, {}, points), std::invalid_argument);
}

}  // namespace
}  // namespace sea_target_geolocation
