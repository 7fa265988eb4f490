#include "sea_target_geolocation/estimation/attitude_filter.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace sea_target_geolocation {

AttitudeFilter::AttitudeFilter(const FilterConfig& config) : config_(config) {}

void AttitudeFilter::start(double stamp, const LosAttitude& z) {
  const double values[] = {z.heading_deg, z.pitch_deg, z.roll_deg};
  const double p0 = config_.initial_sigma_deg * config_.initial_sigma_deg;
  for (int k = 0; k < 3; ++k) {
    Axis& a = axes_[k];
    a = Axis();
    a.angle = values[k];
    a.p00 = p0;
    a.p11 = config_.model == FilterModel::ConstantRate ? 100.0 * p0 : 0.0;  // rate unknown at start
    a.r = config_.measurement_sigma_deg * config_.measurement_sigma_deg;
    a.q = config_.process_sigma_deg * config_.process_sigma_deg;
  }
  last_stamp_ = stamp;
  initialised_ = true;
}

void AttitudeFilter::step(Axis& a, double z, double dt, bool wrap_to_360) {
  const bool constant_rate = config_.model == FilterModel::ConstantRate;
  // Prediction.
  double angle = a.angle + (constant_rate ? a.rate * dt : 0.0);
  double p00 = a.p00, p01 = a.p01, p11 = a.p11;
  if (constant_rate) {
    // F = [1 dt; 0 1], Q = q·[dt³/3 dt²/2; dt²/2 dt] (white rate acceleration).
    p00 = a.p00 + 2 * dt * a.p01 + dt * dt * a.p11 + a.q * dt * dt * dt / 3;
    p01 = a.p01 + dt * a.p11 + a.q * dt * dt / 2;
    p11 = a.p11 + a.q * dt;
  } else {
    p00 += a.q * dt;
  }
  // Update with the wrapped innovation: 359.9° → 0.1° is a step of 0.2°, not −359.8°.
  const double innovation = wrapDeg180(z - angle);
  const double s = p00 + a.r;
  const double k0 = p00 / s, k1 = p01 / s;
  angle += k0 * innovation;
  a.rate += k1 * innovation;
  a.p00 = (1 - k0) * p00;
  a.p01 = (1 - k0) * p01;
  a.p11 = p11 - k1 * p01;
  a.angle = wrap_to_360 ? wrapDeg360(angle) : wrapDeg180(angle);
  // Consistency.
  const double nis = innovation * innovation / s;
  ++nis_.count;
  nis_sum_ += nis;
  nis_inside_ += nis <= 3.841;  // χ²(1) 95 %
  // Sage-Husa over the window, from squared innovations (not deviations from their
  // mean, which the seed's formulas made identically zero):
  //   R̂ = mean(ν²) − mean(H P⁻ Hᵀ),  Q̂ = K² mean(ν²) per unit time,
  // each clamped to [min², max²] so they stay positive and bounded.
  if (config_.adaptive) {
    a.innovations.push_back(innovation * innovation);
    a.predicted_variances.push_back(p00);
    if (static_cast<int>(a.innovations.size()) > config_.window) {
      a.innovations.pop_front();
      a.predicted_variances.pop_front();
    }
    if (static_cast<int>(a.innovations.size()) == config_.window && dt > 0) {
      const double c = std::accumulate(a.innovations.begin(), a.innovations.end(), 0.0) / config_.window;
      const double hph = std::accumulate(a.predicted_variances.begin(), a.predicted_variances.end(), 0.0) / config_.window;
      const double lo = config_.min_sigma_deg * config_.min_sigma_deg, hi = config_.max_sigma_deg * config_.max_sigma_deg;
      a.r = std::clamp(c - hph, lo, hi);
      if (config_.adapt_process) {
        const double gain = constant_rate ? k1 : k0;
        a.q = std::clamp(gain * gain * c / dt, lo, hi);
      }
    }
  }
}

LosAttitude AttitudeFilter::update(double stamp, const LosAttitude& z) {
  const bool finite = std::isfinite(stamp) && std::isfinite(z.heading_deg) && std::isfinite(z.pitch_deg) &&
                      std::isfinite(z.roll_deg);
  if (!finite) return predict(last_stamp_);  // ignored: never lets a NaN into the state
  if (!initialised_ || !(stamp > last_stamp_) || stamp - last_stamp_ > config_.reset_gap_s) {
    start(stamp, z);
  } else {
    const double dt = stamp - last_stamp_;
    step(axes_[0], z.heading_deg, dt, true);
    step(axes_[1], z.pitch_deg, dt, false);
    step(axes_[2], z.roll_deg, dt, false);
    last_stamp_ = stamp;
    nis_.mean = nis_sum_ / nis_.count;
    nis_.inside_95 = static_cast<double>(nis_inside_) / nis_.count;
  }
  return predict(stamp);
}

LosAttitude AttitudeFilter::predict(double stamp) const {
  const double dt = config_.model == FilterModel::ConstantRate ? std::max(0.0, stamp - last_stamp_) : 0.0;
  return {wrapDeg360(axes_[0].angle + axes_[0].rate * dt), axes_[1].angle + axes_[1].rate * dt,
          wrapDeg180(axes_[2].angle + axes_[2].rate * dt)};
}

std::array<double, 3> AttitudeFilter::sigmaDeg() const {
  return {std::sqrt(axes_[0].p00), std::sqrt(axes_[1].p00), std::sqrt(axes_[2].p00)};
}
std::array<double, 3> AttitudeFilter::measurementSigmaDeg() const {
  return {std::sqrt(axes_[0].r), std::sqrt(axes_[1].r), std::sqrt(axes_[2].r)};
}
std::array<double, 3> AttitudeFilter::processSigmaDeg() const {
  return {std::sqrt(axes_[0].q), std::sqrt(axes_[1].q), std::sqrt(axes_[2].q)};
}

}  // namespace sea_target_geolocation
