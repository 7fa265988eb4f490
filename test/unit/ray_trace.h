// The independent reference for the refracted line of sight (docs/frames.md
// "Refraction"), shared by test_refraction and bench/bench_refraction: nothing of
// refraction.h is used.
#pragma once

#include <GeographicLib/Geocentric.hpp>
#include <Eigen/Core>

#include <cmath>
#include <vector>

namespace sea_target_geolocation::test {

/**
 * The reference: Fermat's ray equation d/ds (n·dr/ds) = ∇n integrated by RK4 in ECEF
 * through air whose index depends on the geodetic height only, n(h) = n₀·exp(−k·h/R),
 * so that −(R/n)·dn/dh = k exactly. Nothing of refraction.h is used: the ray's
 * direction changes where the air says, along the local normal at each point.
 */
class RayTrace {
 public:
  /// The Earth radius in k's definition (refraction.h's kRefractionEarthRadius_m).
  static constexpr double kEarthRadius_m = 6371000.0;
  RayTrace(const Eigen::Vector3d& start, const Eigen::Vector3d& direction, double k) : k_(k), p_(start) {
    t_ = index(start) * direction;
  }
  double heightOf(const Eigen::Vector3d& p) const {
    double lat, lon, h;
    GeographicLib::Geocentric::WGS84().Reverse(p.x(), p.y(), p.z(), lat, lon, h);
    return h;
  }
  /// Advances by @p ds of arc.
  void step(double ds) {
    auto derivative = [this](const Eigen::Vector3d& p, const Eigen::Vector3d& t, Eigen::Vector3d& dp, Eigen::Vector3d& dt) {
      const double n = index(p);
      dp = t / n;
      dt = -k_ / kEarthRadius_m * n * up(p);
    };
    Eigen::Vector3d p1, t1, p2, t2, p3, t3, p4, t4;
    derivative(p_, t_, p1, t1);
    derivative(p_ + 0.5 * ds * p1, t_ + 0.5 * ds * t1, p2, t2);
    derivative(p_ + 0.5 * ds * p2, t_ + 0.5 * ds * t2, p3, t3);
    derivative(p_ + ds * p3, t_ + ds * t3, p4, t4);
    p_ += ds / 6.0 * (p1 + 2 * p2 + 2 * p3 + p4);
    t_ += ds / 6.0 * (t1 + 2 * t2 + 2 * t3 + t4);
    s_ += ds;
  }
  /// Runs to the height @p surface_m (or @p max_s), the last step cut to land on it.
  bool landOn(double surface_m, double max_s, double ds = 5.0) {
    while (s_ < max_s) {
      const Eigen::Vector3d p = p_, t = t_;
      const double s = s_;
      step(ds);
      if (heightOf(p_) > surface_m) continue;
      // Bisect the step that crossed.
      double lo = 0.0, hi = ds;
      for (int i = 0; i < 60; ++i) {
        p_ = p, t_ = t, s_ = s;
        step(0.5 * (lo + hi));
        (heightOf(p_) > surface_m ? lo : hi) = 0.5 * (lo + hi);
      }
      return true;
    }
    return false;
  }
  const Eigen::Vector3d& position() const { return p_; }
  double arc() const { return s_; }

 private:
  double index(const Eigen::Vector3d& p) const { return 1.000300 * std::exp(-k_ * heightOf(p) / kEarthRadius_m); }
  static Eigen::Vector3d up(const Eigen::Vector3d& p) {
    double lat, lon, h;
    std::vector<double> m(9);
    GeographicLib::Geocentric::WGS84().Reverse(p.x(), p.y(), p.z(), lat, lon, h, m);
    return {m[2], m[5], m[8]};  // row-major ECEF ← ENU: the third column
  }
  double k_;
  Eigen::Vector3d p_, t_;
  double s_ = 0.0;
};

}  // namespace sea_target_geolocation::test
