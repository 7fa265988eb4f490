// The line-of-sight filter (docs/accuracy.md): variance reduction, no spike at north,
// adaptive R converging to the true noise, consistency, no divergence, lag on a slew.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <iostream>
#include <random>

#include "sea_target_geolocation/estimation/attitude_filter.h"

namespace sea_target_geolocation {
namespace {

FilterConfig fixedRandomWalk(double measurement_sigma, double process_sigma) {
  FilterConfig c;
  c.enabled = true;
  c.model = FilterModel::RandomWalk;
  c.adaptive = false;
  c.measurement_sigma_deg = measurement_sigma;
  c.process_sigma_deg = process_sigma;
  return c;
}

TEST(AttitudeFilter, ConstantAttitudeVarianceFallsByTheExpectedFactor) {
  // Random walk with q (°/√s) and r (°) at dt: the steady-state prior variance solves
  // P⁻² − qd·P⁻ − qd·r² = 0 (qd = q²·dt), the gain is K = P⁻/(P⁻ + r²), and the
  // filter believes its error variance is P = K·r². The attitude here is really
  // constant, so the error is white noise through the low-pass x += K(z − x):
  // variance K·r²/(2 − K), about half of what the filter believes.
  const double r = 0.1, q = 0.001, dt = 0.02;
  const double qd = q * q * dt;
  const double prior = (qd + std::sqrt(qd * qd + 4 * qd * r * r)) / 2;
  const double gain = prior / (prior + r * r);
  const double expected = gain * r * r / (2 - gain);
  AttitudeFilter filter(fixedRandomWalk(r, q));
  std::mt19937_64 rng(1);
  std::normal_distribution<double> noise(0.0, r);
  double sum = 0.0;
  int n = 0;
  for (int k = 0; k < 60000; ++k) {
    const LosAttitude out = filter.update(k * dt, {45.0 + noise(rng), -5.0 + noise(rng), 1.0 + noise(rng)});
    if (k > 10000) {
      sum += std::pow(out.pitch_deg + 5.0, 2);
      ++n;
    }
  }
  const double measured = sum / n;
  // The filtered error variance is the predicted one (±20 % for the correlation of the
  // samples) and far below the measurement variance.
  EXPECT_NEAR(measured / expected, 1.0, 0.2);
  EXPECT_LT(measured, 0.05 * r * r);
  EXPECT_NEAR(filter.sigmaDeg()[1], r * std::sqrt(gain), 0.01 * r * std::sqrt(gain));
}

TEST(AttitudeFilter, HeadingCrossingNorthHasNoSpike) {
  for (const FilterModel model : {FilterModel::RandomWalk, FilterModel::ConstantRate}) {
    FilterConfig c;
    c.model = model;
    AttitudeFilter filter(c);
    std::mt19937_64 rng(2);
    std::normal_distribution<double> noise(0.0, 0.02);
    double worst = 0.0;
    // 359.8° → 0.2° at 0.4°/s over 1 s, sampled at 50 Hz, after a settled start.
    for (int k = 0; k < 500; ++k) {
      const double t = k * 0.02;
      const double truth = wrapDeg360(359.8 - 4.0 * 0.4 + 0.4 * t);
      const LosAttitude out = filter.update(t, {wrapDeg360(truth + noise(rng)), 0.0, 0.0});
      EXPECT_GE(out.heading_deg, 0.0);
      EXPECT_LT(out.heading_deg, 360.0);
      if (k > 100) worst = std::max(worst, std::abs(wrapDeg180(out.heading_deg - truth)));
    }
    EXPECT_LT(worst, 0.1) << filterModelName(model);  // a naive filter jumps by ~360°
  }
}

TEST(AttitudeFilter, AdaptiveMeasurementNoiseConvergesToTheTrueNoise) {
  for (double sigma : {0.05, 0.2}) {
    FilterConfig c;
    c.model = FilterModel::RandomWalk;
    c.measurement_sigma_deg = 1.0;  // a bad first guess
    c.adapt_process = false;        // Q right (small): R alone is identifiable
    c.process_sigma_deg = 0.001;
    AttitudeFilter filter(c);
    std::mt19937_64 rng(3);
    std::normal_distribution<double> noise(0.0, sigma);
    double sum = 0.0;
    int n = 0;
    for (int k = 0; k < 30000; ++k) {
      filter.update(k * 0.02, {100.0 + noise(rng), 2.0 + noise(rng), -1.0 + noise(rng)});
      if (k > 5000) {
        sum += filter.measurementSigmaDeg()[1];
        ++n;
      }
    }
    EXPECT_NEAR(sum / n / sigma, 1.0, 0.2) << sigma;
  }
}

TEST(AttitudeFilter, ConsistentWhenItsNoiseModelIsTrue) {
  // Truth a random walk of known q, measurements with known r: NIS ~ χ²(1).
  const double r = 0.05, q = 0.3, dt = 0.02;
  AttitudeFilter filter(fixedRandomWalk(r, q));
  std::mt19937_64 rng(4);
  std::normal_distribution<double> unit;
  double truth = 10.0;
  for (int k = 0; k < 50000; ++k) {
    truth += q * std::sqrt(dt) * unit(rng);
    filter.update(k * dt, {truth + r * unit(rng), truth + r * unit(rng), truth + r * unit(rng)});
  }
  EXPECT_NEAR(filter.nis().mean, 1.0, 0.05);
  EXPECT_NEAR(filter.nis().inside_95, 0.95, 0.01);
}

TEST(AttitudeFilter, NoDivergenceOverALongRun) {
  FilterConfig c;  // adaptive constant rate, the default
  AttitudeFilter filter(c);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.1);
  double worst = 0.0;
  std::array<double, 2> sum_sq{};
  std::array<int, 2> n{};
  for (int k = 0; k < 360000; ++k) {  // two hours at 50 Hz of a slowly turning line of sight
    const double t = k * 0.02;
    const double heading = wrapDeg360(30.0 * std::sin(t / 60.0) + 0.5 * t);
    const LosAttitude out = filter.update(t, {wrapDeg360(heading + noise(rng)), -4.0 + noise(rng), noise(rng)});
    const double error = wrapDeg180(out.heading_deg - heading);
    if (k > 1000) {
      const int hour = k < 180000 ? 0 : 1;
      worst = std::max(worst, std::abs(error));
      sum_sq[hour] += error * error;
      ++n[hour];
    }
    ASSERT_TRUE(std::isfinite(out.heading_deg) && std::isfinite(out.pitch_deg));
  }
  const double first = std::sqrt(sum_sq[0] / n[0]), second = std::sqrt(sum_sq[1] / n[1]);
  EXPECT_LT(second, 1.2 * first);  // the second hour as good as the first: nothing drifts
  EXPECT_LT(second, 0.08);         // and below the 0.1° measurement noise
  EXPECT_LT(worst, 0.5);
  for (double s : filter.sigmaDeg()) EXPECT_LT(s, 0.1);
  for (double s : filter.measurementSigmaDeg()) {
    EXPECT_GE(s, c.min_sigma_deg);
    EXPECT_LE(s, c.max_sigma_deg);
  }
}

TEST(AttitudeFilter, ConstantRateLagsLessThanOneImageFrameOnATenDegreePerSecondSlew) {
  const double rate = 10.0, frame = 1.0 / 30;
  for (const FilterModel model : {FilterModel::ConstantRate, FilterModel::RandomWalk}) {
    FilterConfig c;
    c.model = model;
    AttitudeFilter filter(c);
    std::mt19937_64 rng(6);
    std::normal_distribution<double> noise(0.0, 0.1);
    double sum = 0.0;
    int n = 0;
    for (int k = 0; k < 1500; ++k) {
      const double t = k * 0.02;
      const double truth = wrapDeg360(rate * t);
      const LosAttitude out = filter.update(t, {wrapDeg360(truth + noise(rng)), 0.0, 0.0});
      if (t > 10.0) {
        sum += wrapDeg180(truth - out.heading_deg);
        ++n;
      }
    }
    const double lag_s = sum / n / rate;
    std::cout << filterModelName(model) << ": lag on a 10°/s slew " << lag_s * 1000 << " ms\n";
    if (model == FilterModel::ConstantRate) {
      EXPECT_LT(std::abs(lag_s), frame) << "lag " << lag_s << " s";
    } else {
      // The seed's random walk trails a slew: shown, not required.
      EXPECT_GT(lag_s, 0.0);
    }
  }
}

TEST(AttitudeFilter, BadMeasurementsNeverEnterTheState) {
  AttitudeFilter filter{FilterConfig{}};
  filter.update(0.0, {10.0, 1.0, 0.0});
  filter.update(0.02, {10.0, 1.0, 0.0});
  const LosAttitude out = filter.update(0.04, {NAN, 1.0, 0.0});
  EXPECT_TRUE(std::isfinite(out.heading_deg));
  // A stamp going backwards restarts from that measurement.
  const LosAttitude restarted = filter.update(0.01, {50.0, 2.0, 0.0});
  EXPECT_DOUBLE_EQ(restarted.heading_deg, 50.0);
}

}  // namespace
}  // namespace sea_target_geolocation
