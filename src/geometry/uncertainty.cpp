// Radius of the 95 % circle of a 2-D Gaussian (docs/frames.md).
#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "sea_target_geolocation/geometry/geolocator.h"

namespace sea_target_geolocation {

const char* uncertaintyInputName(int input) {
  static const char* names[kUncertaintyInputCount] = {
      "INS east", "INS north", "INS height", "INS heading", "INS pitch", "INS roll", "install heading",
      "install pitch", "install roll", "pod pan", "pod tilt", "pod roll", "pixel u", "pixel v", "focal length", "surface height",
      "refraction k", "laser range"};
  return input >= 0 && input < kUncertaintyInputCount ? names[input] : "?";
}


namespace {

constexpr double kProbability = 0.95;
constexpr int kTableSize = 257;

/// P(|X| ≤ r) for X with independent components of sd 1 and k (0 < k ≤ 1):
/// ∫ φ(x)·erf(√(r²−x²)/(k√2)) dx over [−r, r], with x = r·sin θ so the integrand has
/// no square-root singularity; composite Simpson over θ ∈ [0, π/2], doubled.
double probabilityInside(double r, double k) {
  constexpr int intervals = 512;
  const double h = (kPi / 2) / intervals;
  double sum = 0.0;
  for (int i = 0; i <= intervals; ++i) {
    const double theta = i * h;
    const double x = r * std::sin(theta);
    const double half_chord = r * std::cos(theta);
    const double value = std::exp(-0.5 * x * x) / std::sqrt(2 * kPi) *
                         std::erf(half_chord / (k * std::sqrt(2.0))) * half_chord;
    const double weight = (i == 0 || i == intervals) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    sum += weight * value;
  }
  return 2.0 * sum * h / 3.0;
}

/// The radius holding @p probability for sd ratio k (0 < k ≤ 1) and major sd 1, by
/// secant iteration from @p guess; P(r) is smooth and monotone, so a few steps reach 1e-12.
double unitRadiusFrom(double k, double probability, double guess) {
  double r0 = guess, r1 = r0 + 0.01;
  double p0 = probabilityInside(r0, k) - probability;
  for (int it = 0; it < 20; ++it) {
    const double p1 = probabilityInside(r1, k) - probability;
    if (std::abs(p1) < 1e-13 || p1 == p0) break;
    const double next = r1 - p1 * (r1 - r0) / (p1 - p0);
    r0 = r1;
    p0 = p1;
    r1 = next;
  }
  return r1;
}

/// The larger eigenvalue of the 2×2 covariance and the ratio of the sds, √(minor/major)
/// (0 when major is 0).
std::pair<double, double> majorAndRatio(double var_east, double var_north, double cov_en) {
  const double mean = 0.5 * (var_east + var_north);
  const double half_diff = 0.5 * (var_east - var_north);
  const double spread = std::sqrt(half_diff * half_diff + cov_en * cov_en);
  const double major = mean + spread;
  const double minor = std::max(0.0, mean - spread);
  return {major, major > 0.0 ? std::sqrt(minor / major) : 0.0};
}

/// r with P(|X| ≤ r) = @p probability for a 1-D standard normal X: Newton on erf(r/√2).
double normalHalfWidth(double probability) {
  double r = 1.0;
  for (int it = 0; it < 50; ++it) {
    const double step = (std::erf(r / std::sqrt(2.0)) - probability) / (std::sqrt(2.0 / kPi) * std::exp(-0.5 * r * r));
    r = std::max(0.5 * r, r - step);
    if (std::abs(step) < 1e-14) break;
  }
  return r;
}

/// The 95 % radius for sd ratio k = i/(kTableSize−1) and major sd 1.
double unitRadius(int i) {
  if (i == 0) return 1.959963984540054;  // one-dimensional: the 97.5 % normal quantile
  const double k = static_cast<double>(i) / (kTableSize - 1);
  // The guess lies between the 1-D (k → 0) and circular (k = 1) radii.
  return unitRadiusFrom(k, kProbability, 1.96 + 0.4877 * k * k);
}

/// unitRadius(i), each entry computed on first use (~0.1 ms each; a flight touches a
/// few of the 257, building them all took 25 ms of every run). Entries are pure
/// functions of i, so two threads racing on one both store the same value.
class RadiusTable {
 public:
  RadiusTable() {
    for (auto& r : radius_) r.store(NAN, std::memory_order_relaxed);
  }
  double operator[](int i) {
    double r = radius_[i].load(std::memory_order_relaxed);
    if (std::isnan(r)) {
      r = unitRadius(i);
      radius_[i].store(r, std::memory_order_relaxed);
    }
    return r;
  }

 private:
  std::array<std::atomic<double>, kTableSize> radius_;
};

}  // namespace

bool correlatedAcrossFrames(int input, bool correlated_ins, bool correlated_pod) {
  switch (input) {
    case kInsEast: case kInsNorth: case kInsUp: case kInsHeading: case kInsPitch: case kInsRoll:
      return correlated_ins;
    case kPodPan: case kPodTilt: case kPodRoll:
      return correlated_pod;
    case kPixelU: case kPixelV: case kLaserRange:
      return false;
    default:
      return true;  // installation, focal length, surface height, refraction
  }
}

double cep95FromCovariance(double var_east, double var_north, double cov_en) {
  const auto [major, k] = majorAndRatio(var_east, var_north, cov_en);
  if (!(major > 0.0)) return 0.0;
  static RadiusTable table;
  const double position = k * (kTableSize - 1);
  const int index = std::min(static_cast<int>(position), kTableSize - 2);
  const double fraction = position - index;
  const double below = table[index], above = table[index + 1];
  const double unit_radius = below + fraction * (above - below);
  return std::sqrt(major) * unit_radius;
}

double circularErrorRadius(double var_east, double var_north, double cov_en, double probability) {
  if (!(probability > 0.0 && probability < 1.0)) throw std::invalid_argument("circularErrorRadius: probability in (0, 1)");
  const auto [major, k] = majorAndRatio(var_east, var_north, cov_en);
  if (!(major > 0.0)) return 0.0;
  // The one-dimensional quantile (k → 0) and the Rayleigh radius (k = 1) bound it.
  const double one_d = normalHalfWidth(probability);
  const double circular = std::sqrt(-2.0 * std::log(1.0 - probability));
  if (k < 1e-6) return std::sqrt(major) * one_d;
  return std::sqrt(major) * unitRadiusFrom(k, probability, one_d + (circular - one_d) * k * k);
}

}  // namespace sea_target_geolocation
