// First-order uncertainty: the 95 % circle holds 95 % of Monte Carlo draws of the
// configured input errors, and the per-axis sigmas match the sample spread.
#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/LocalCartesian.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "sea_target_geolocation/geometry/geolocator.h"
#include "sea_target_geolocation/io/geoid_files.h"
#include "support.h"

namespace sea_target_geolocation {
namespace {

TEST(Cep95, ClosedFormLimits) {
  // Circular: r = σ·√(−2 ln 0.05). Degenerate (one axis): the 97.5 % normal quantile.
  EXPECT_NEAR(cep95FromCovariance(1.0, 1.0, 0.0), std::sqrt(-2.0 * std::log(0.05)), 1e-6);
  EXPECT_NEAR(cep95FromCovariance(4.0, 4.0, 0.0), 2.0 * std::sqrt(-2.0 * std::log(0.05)), 1e-6);
  EXPECT_NEAR(cep95FromCovariance(9.0, 0.0, 0.0), 3.0 * 1.959963985, 1e-6);
  EXPECT_EQ(cep95FromCovariance(0.0, 0.0, 0.0), 0.0);
  // Rotation invariance: the same ellipse at 45°.
  EXPECT_NEAR(cep95FromCovariance(2.5, 2.5, 1.5), cep95FromCovariance(4.0, 1.0, 0.0), 1e-9);
}

TEST(Cep95, MatchesSampledGaussians) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  for (double ratio : {0.05, 0.3, 0.7}) {
    const double cep = cep95FromCovariance(1.0, ratio * ratio, 0.0);
    int inside = 0;
    const int n = 400000;
    for (int i = 0; i < n; ++i) {
      const double x = normal(rng), y = ratio * normal(rng);
      inside += x * x + y * y <= cep * cep;
    }
    // 400 000 draws: the fraction's sd is 0.034 %, so 0.2 % is six sigma.
    EXPECT_NEAR(inside / static_cast<double>(n), 0.95, 0.002) << "ratio " << ratio;
  }
}

struct Geometry {
  const char* name;
  double height_m;
  double ground_range_m;
  double heading_deg, pitch_deg, roll_deg;
  double azimuth_deg;   ///< of the target from the platform
  double focal_mm;
  double sigma_focal_mm;
  double gimbal_roll_deg = 0.0, sigma_gimbal_roll_deg = 0.0;  ///< a three-axis gimbal's
  double pixel_u = 400.0, pixel_v = 200.0;
  double sigma_range_m = 0.0;  ///< > 0: the detection has a laser range of this σ
  double sigma_install_deg = 0.1;
};

class MonteCarlo : public ::testing::TestWithParam<Geometry> {};

/// @p o with every input drawn from its sigma (the installation is drawn apart).
Observation perturbedObservation(const Observation& o, const SigmaConfig& s, double sigma_gimbal_roll_deg,
                                 const GeographicLib::LocalCartesian& at_platform, std::mt19937_64& rng,
                                 std::normal_distribution<double>& normal) {
  Observation p = o;
  at_platform.Reverse(s.insHorizontal() * normal(rng), s.insHorizontal() * normal(rng),
                      s.insHeight() * normal(rng), p.ins.lat_deg, p.ins.lon_deg, p.ins.height_m);
  p.ins.heading_deg = wrapDeg360(p.ins.heading_deg + s.heading_deg * normal(rng));
  p.ins.pitch_deg += s.pitch_deg * normal(rng);
  p.ins.roll_deg += s.roll_deg * normal(rng);
  p.pod.pan_deg += s.pan_deg * normal(rng);
  p.pod.tilt_deg += s.tilt_deg * normal(rng);
  p.pod.focal_mm += s.focal_mm * normal(rng);
  if (sigma_gimbal_roll_deg > 0.0) p.pod.roll_deg += sigma_gimbal_roll_deg * normal(rng);
  p.pixel.u += s.pixel_px * normal(rng);
  p.pixel.v += s.pixel_px * normal(rng);
  p.surface_height_m = s.surface_m * normal(rng);
  if (p.range_m) *p.range_m += s.range_m * normal(rng);
  return p;
}

Config configOf(const Geometry& g) {
  Config config;
  config.sigmas.focal_mm = g.sigma_focal_mm;
  config.sigmas.gimbal_roll_deg = g.sigma_gimbal_roll_deg;
  if (g.sigma_range_m > 0.0) config.sigmas.range_m = g.sigma_range_m;
  config.sigmas.install_deg = g.sigma_install_deg;
  return config;
}

/// The geometry's observation: the pod pointed near the target, the pixel off-centre,
/// and with a laser range, the true one.
Observation observationOf(const Geometry& g, const Config& config, const Geolocator& locator) {
  Observation o;
  o.ins = {38.86, 121.64, g.height_m, g.heading_deg, g.pitch_deg, g.roll_deg};
  // The sea drops below the platform's horizontal by g²·(1 − k)/(2R) at ground range g.
  const double drop = g.ground_range_m * g.ground_range_m * (1.0 - config.atmosphere.refraction_k) / (2.0 * 6.371e6);
  const double depression = std::atan2(g.height_m + drop, g.ground_range_m);
  const Eigen::Vector3d aim(std::sin(deg2rad(g.azimuth_deg)) * std::cos(depression),
                            std::cos(deg2rad(g.azimuth_deg)) * std::cos(depression), -std::sin(depression));
  o.pod = test::pointAt(config, o.ins, aim, g.focal_mm);
  o.pod.roll_deg = g.gimbal_roll_deg;
  o.pixel = {g.pixel_u, g.pixel_v};
  o.surface_height_m = 0.0;
  // The true range: that of the surface's point (the arc is longer than the chord by
  // s³κ²/24, 0.1 mm at 20 km).
  if (g.sigma_range_m > 0.0) o.range_m = locator.locate(o).slant_range_m;
  return o;
}

TEST_P(MonteCarlo, NinetyFivePercentCircleHoldsNinetyFivePercent) {
  const Geometry g = GetParam();
  const Config config = configOf(g);
  const Geolocator nominal_locator{config, loadGeoidGrids(config)};
  const SigmaConfig& s = config.sigmas;
  const Observation o = observationOf(g, config, nominal_locator);
  const Geolocation nominal = nominal_locator.locate(o);
  ASSERT_TRUE(nominal.ok()) << nominal.detail;
  EXPECT_FALSE(nominal.range_disagrees);

  double lat, lon, h;
  GeographicLib::Geocentric::WGS84().Reverse(nominal.ecef.x(), nominal.ecef.y(), nominal.ecef.z(), lat, lon, h);
  const GeographicLib::LocalCartesian at_target(lat, lon, h);
  const GeographicLib::LocalCartesian at_platform(o.ins.lat_deg, o.ins.lon_deg, o.ins.height_m);

  std::mt19937_64 rng(42);
  std::normal_distribution<double> normal;
  const int n = 4000;
  int inside = 0;
  double sum_ee = 0, sum_nn = 0;
  LocateOptions positionOnly;
  positionOnly.uncertainty = false;
  for (int i = 0; i < n; ++i) {
    Config perturbed = config;
    perturbed.install.heading_deg += s.install_deg * normal(rng);
    perturbed.install.pitch_deg += s.install_deg * normal(rng);
    perturbed.install.roll_deg += s.install_deg * normal(rng);
    perturbed.atmosphere.refraction_k += s.refraction_k * normal(rng);
    const Geolocator locator{perturbed, loadGeoidGrids(perturbed)};
    const Observation p = perturbedObservation(o, s, g.sigma_gimbal_roll_deg, at_platform, rng, normal);
    const Geolocation r = locator.locate(p, positionOnly);
    ASSERT_TRUE(r.ok()) << r.detail;
    double e, nn, u, lat2, lon2, h2;
    GeographicLib::Geocentric::WGS84().Reverse(r.ecef.x(), r.ecef.y(), r.ecef.z(), lat2, lon2, h2);
    at_target.Forward(lat2, lon2, h2, e, nn, u);
    inside += std::hypot(e, nn) <= nominal.cep95_m;
    sum_ee += e * e;
    sum_nn += nn * nn;
  }
  const double fraction = inside / static_cast<double>(n);
  // 4000 draws: sd of the fraction is 0.34 %; the band 93–97 % is ±6 sd.
  EXPECT_GE(fraction, 0.93) << g.name << ": CEP95 " << nominal.cep95_m << " m";
  EXPECT_LE(fraction, 0.97) << g.name << ": CEP95 " << nominal.cep95_m << " m";
  // Per-axis sigma within 10 % of the sample (sd of a 4000-sample sd is 1.1 %).
  EXPECT_NEAR(std::sqrt(sum_ee / n) / nominal.sigma_east_m, 1.0, 0.10) << g.name;
  EXPECT_NEAR(std::sqrt(sum_nn / n) / nominal.sigma_north_m, 1.0, 0.10) << g.name;
}

INSTANTIATE_TEST_SUITE_P(
    SeveralGeometries, MonteCarlo,
    ::testing::Values(Geometry{"helicopter_150m_1km", 150, 1000, 30, 1, -2, 75, 50, 0.0},
                      Geometry{"helicopter_300m_3km", 300, 3000, 200, -3, 4, 170, 100, 0.0},
                      Geometry{"uav_1000m_5km_rolled", 1000, 5000, 359.99, 5, 15, 300, 150, 0.2},
                      Geometry{"ship_40m_500m", 40, 500, 0.01, 2, -6, 10, 25, 0.0},
                      // A three-axis gimbal rolled 35° whose roll is known to 0.3°: the
                      // off-centre pixel swings about the image centre (the 16th input).
                      Geometry{"uav_800m_4km_gimbal_roll", 800, 4000, 120, 2, -5, 200, 35, 0.0, 35.0, 0.3},
                      // From a ship's mast at grazing angles, refraction drawn from its σ:
                      // the surface alone at 3 km (a calibrated installation: with 0.1° the
                      // error is a fifth of the 0.57° depression and no longer linear: 92 %),
                      // and with a 1 m laser range out to 18 km.
                      Geometry{"ship_30m_3km", 30, 3000, 45, 1, -2, 80, 300, 0.0, 0.0, 0.0, 330, 270, 0.0, 0.01},
                      Geometry{"ship_30m_10km_range", 30, 10000, 45, 1, -2, 80, 300, 0.0, 0.0, 0.0, 330, 270, 1.0},
                      Geometry{"ship_30m_18km_range", 30, 18000, 45, 1, -2, 80, 300, 0.0, 0.0, 0.0, 330, 262, 1.0}),
    [](const auto& info) { return std::string(info.param.name); });

// The gimbal roll turns the image about its centre: with every other sigma zero, its
// sigma alone gives the centre pixel no circle at all and a pixel 0.1 rad off the
// axis one of metres (0.1 rad × 0.5° is 0.9 mrad, ~2.6 m across the 2.9 km line of
// sight and more along the ground at 10° depression: 7.2 m computed).
TEST(Propagation, GimbalRollSigmaMattersOffCentreOnly) {
  Observation o;
  o.ins = {38.86, 121.64, 500.0, 30.0, 1.0, -2.0};
  o.pod = {180.0, -10.0, 50.0, 20.0};  // looking forward 10° down, the camera rolled 20°
  Config rolling;
  rolling.sigmas = SigmaConfig{};
  for (double* sigma : {&rolling.sigmas.ins_horizontal_m, &rolling.sigmas.ins_horizontal_ppm, &rolling.sigmas.ins_height_m,
                        &rolling.sigmas.ins_height_ppm, &rolling.sigmas.heading_deg, &rolling.sigmas.pitch_deg,
                        &rolling.sigmas.roll_deg, &rolling.sigmas.pan_deg, &rolling.sigmas.tilt_deg,
                        &rolling.sigmas.pixel_px, &rolling.sigmas.focal_mm, &rolling.sigmas.surface_m,
                        &rolling.sigmas.install_deg, &rolling.sigmas.refraction_k}) {
    *sigma = 0.0;
  }
  rolling.sigmas.gimbal_roll_deg = 0.5;
  const Geolocator locator{rolling, loadGeoidGrids(rolling)};
  o.pixel = {320, 256};
  const Geolocation centre = locator.locate(o);
  o.pixel = {560, 500};
  const Geolocation corner = locator.locate(o);
  ASSERT_TRUE(centre.ok() && corner.ok());
  EXPECT_LT(centre.cep95_m, 1e-6);
  EXPECT_GT(corner.cep95_m, 3.0) << corner.cep95_m;
  EXPECT_LT(corner.cep95_m, 30.0);
}

TEST(Propagation, SigmaGrowsWithRangeAndShrinksWithBetterSensors) {
  Observation o = test::workedExample();
  o.pixel = {320, 500};
  const Geolocation coarse = Geolocator{Config{}, loadGeoidGrids(Config{})}.locate(o);
  Config better;
  better.sigmas.install_deg = 0.01;
  better.sigmas.heading_deg = 0.004;
  const Geolocation fine = Geolocator{better, loadGeoidGrids(better)}.locate(o);
  ASSERT_TRUE(coarse.ok() && fine.ok());
  EXPECT_LT(fine.cep95_m, 0.5 * coarse.cep95_m);
  o.pixel = {320, 400};  // farther
  const Geolocation farther = Geolocator{Config{}, loadGeoidGrids(Config{})}.locate(o);
  ASSERT_TRUE(farther.ok());
  EXPECT_GT(farther.slant_range_m, coarse.slant_range_m);
  EXPECT_GT(farther.cep95_m, coarse.cep95_m);
}

}  // namespace
}  // namespace sea_target_geolocation
