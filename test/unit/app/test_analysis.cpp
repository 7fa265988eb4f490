// Error analysis: sensitivity agrees with the analytic Jacobian, the Monte Carlo is
// deterministic for a seed, and the error budget adds up to the reported sigma.
#include <gtest/gtest.h>

#include "sea_target_geolocation/app/analysis.h"
#include "sea_target_geolocation/geometry/gimbal.h"
#include "sea_target_geolocation/io/geoid_files.h"
#include "support.h"

namespace sea_target_geolocation {
namespace {

/// A helicopter at 150 m, target 2 km away, pixel off-centre.
Observation geometry() {
  Observation o;
  o.ins = {38.86, 121.64, 150.0, 70.0, 1.0, -2.0};
  const double depression = std::atan2(150.0, 2000.0);
  const Eigen::Vector3d aim(std::sin(deg2rad(100)) * std::cos(depression), std::cos(deg2rad(100)) * std::cos(depression),
                            -std::sin(depression));
  o.pod = podAnglesToward(Config{}, o.ins, aim, 50.0);
  o.pixel = {400.0, 300.0};
  return o;
}

// Also on a rolled three-axis gimbal: the roll is the chain's ninth rotation and turns
// every axis after it, so its column and the others' are checked there too.
TEST(Sensitivity, SmallStepsMatchTheAnalyticJacobian) {
  for (const double roll : {0.0, 25.0, -140.0}) {
  const Config config;
  Observation o = geometry();
  o.pod.roll_deg = roll;
  const auto jacobian = Geolocator(config, loadGeoidGrids(config)).positionJacobian(o);
  ASSERT_TRUE(jacobian.has_value());
  // input, step (its unit), Jacobian column, step in the Jacobian's unit
  const struct {
    const char* input;
    double step;
    int column;
    double scale;
  } cases[] = {{"height", 0.01, kInsUp, 1.0},           {"heading", 0.001, kInsHeading, kDegToRad},
               {"pitch", 0.001, kInsPitch, kDegToRad},  {"roll", 0.001, kInsRoll, kDegToRad},
               {"pan", 0.001, kPodPan, kDegToRad},      {"tilt", 0.001, kPodTilt, kDegToRad},
               {"gimbal_roll", 0.001, kPodRoll, kDegToRad},
               {"pixel_u", 0.05, kPixelU, 1.0},         {"pixel_v", 0.05, kPixelV, 1.0},
               {"focal", 0.005, kFocal, 1.0}};
  for (const auto& c : cases) {
    const auto rows = sensitivity(config, o, {{c.input, {c.step}}});
    ASSERT_EQ(rows.size(), 1u);
    ASSERT_TRUE(rows[0].located);
    const double first_order = jacobian->col(c.column).norm() * c.step * c.scale;
    // Steps this small are in the linear regime: 1 % agreement (plus 0.1 mm for the
    // geodesic's rounding) checks both the Jacobian and the perturbation.
    EXPECT_NEAR(rows[0].error_m, first_order, 0.01 * first_order + 1e-4) << c.input << " roll " << roll;
    EXPECT_GT(rows[0].error_m, 0.0) << c.input << " roll " << roll;
  }
  }
}

TEST(Sensitivity, SeedStepsGrowAndRelativeErrorIsOverGroundRange) {
  const Config config;  // (one named default: GCC 12 warns, wrongly, of temporaries here)
  const auto rows = sensitivity(config, geometry(), defaultSensitivitySteps());
  ASSERT_EQ(rows.size(), 27u);
  for (std::size_t i = 0; i + 1 < rows.size(); ++i) {
    if (rows[i].input == rows[i + 1].input && rows[i + 1].located) {
      EXPECT_GT(rows[i + 1].error_m, rows[i].error_m) << rows[i].input;
    }
  }
  const Geolocation nominal = Geolocator(config, loadGeoidGrids(config)).locate(geometry());
  EXPECT_NEAR(rows[0].rel_error, rows[0].error_m / nominal.ground_range_m, 1e-12);
  EXPECT_THROW(sensitivity(config, geometry(), {{"yaw", {1.0}}}), std::invalid_argument);
  Observation sky = geometry();
  sky.pod.tilt_deg += 30.0;
  EXPECT_THROW(sensitivity(config, sky, defaultSensitivitySteps()), std::invalid_argument);
}

TEST(MonteCarlo, DeterministicForASeedAndStableAcrossSeeds) {
  MonteCarloOptions options;
  options.slant_ranges_m = {1000, 3000};
  options.heights_m = {150, 300};
  options.samples = 300;
  const auto a = monteCarlo(Config{}, options);
  const auto b = monteCarlo(Config{}, options);
  options.seed = 2;
  const auto c = monteCarlo(Config{}, options);
  ASSERT_EQ(a.size(), 4u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].median_rel_error, b[i].median_rel_error);
    EXPECT_EQ(a[i].p95_rel_error, b[i].p95_rel_error);
    // 300 draws: a median is good to ~8 %; 20 % between seeds.
    EXPECT_NEAR(c[i].median_rel_error / a[i].median_rel_error, 1.0, 0.2);
  }
  // Farther is worse; higher is better.
  EXPECT_GT(a[1].median_rel_error, a[0].median_rel_error);
  EXPECT_LT(a[2].median_rel_error, a[0].median_rel_error);
}

TEST(Budget, ContributionsAddUpToTheReportedSigma) {
  const Config config;
  const Geolocator locator(config, loadGeoidGrids(config));
  const Geolocation r = locator.locate(geometry());
  const auto j = locator.positionJacobian(geometry());
  ASSERT_TRUE(r.ok() && j.has_value());
  double total = 0.0;
  for (int k = 0; k < kUncertaintyInputCount; ++k) total += std::pow(j->col(k).norm() * locator.inputSigmas()[k], 2);
  EXPECT_NEAR(total, r.sigma_east_m * r.sigma_east_m + r.sigma_north_m * r.sigma_north_m, 1e-9 * total);
}

// Cells beyond the horizon were reported with percentages.
TEST(MonteCarlo, ImpossibleCellsAreMarkedNotComputed) {
  MonteCarloOptions options;
  options.slant_ranges_m = {20, 2000, 40000};
  options.heights_m = {30};
  options.samples = 20;
  const auto cells = monteCarlo(Config{}, options);
  ASSERT_EQ(cells.size(), 3u);
  EXPECT_STREQ(cells[0].impossible, "slant range not above the height");
  EXPECT_EQ(cells[1].impossible, nullptr);
  EXPECT_GT(cells[1].p95_rel_error, 0.0);
  EXPECT_STREQ(cells[2].impossible, "beyond the horizon");  // 30 m sees 19.6 km
  EXPECT_EQ(cells[2].samples, 0u);
  options.heights_m = {-10};
  EXPECT_THROW(monteCarlo(Config{}, options), std::invalid_argument);
}

TEST(MonteCarlo, InstallationDominatesUntilCalibrated) {
  MonteCarloOptions options;
  options.slant_ranges_m = {3000};
  options.heights_m = {150};
  options.samples = 50;
  const auto cells = monteCarlo(Config{}, options);
  ASSERT_EQ(cells.size(), 1u);
  double total = 0.0;
  for (double b : cells[0].budget_m) total += b * b;
  EXPECT_GT(total, 0.0);
  // The uncalibrated installation (0.1°) dominates at 3 km from 150 m.
  const auto& budget = cells[0].budget_m;
  EXPECT_GT(budget[kInstallPitch], budget[kInsPitch]);
  EXPECT_GT(budget[kInstallPitch], budget[kPixelV]);
  // A calibrated installation (0.001°) takes most of the budget away.
  MonteCarloOptions one = options;
  Config calibrated;
  calibrated.install.sigma_deg = std::array<double, 3>{0.001, 0.001, 0.001};
  const auto after = monteCarlo(calibrated, one);
  double total_after = 0.0;
  for (double b : after[0].budget_m) total_after += b * b;
  EXPECT_LT(total_after, 0.25 * total);
  EXPECT_LT(after[0].median_rel_error, cells[0].median_rel_error);
}

}  // namespace
}  // namespace sea_target_geolocation
