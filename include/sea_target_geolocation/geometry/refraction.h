/**
 * @file refraction.h
 * @brief The line of sight through the atmosphere (docs/frames.md "Refraction"): air
 * thins with height, so a ray bends towards the Earth. Geodesy's coefficient of
 * refraction k says by how much: the ray is a circular arc of curvature k / R, with
 * R = 6 371 km the Earth radius in k's definition, in the vertical plane that holds the
 * ray. In air layered by height a ray's curvature is k / R times the sine of its zenith
 * angle (grazing rays, where refraction matters, bend by k / R; a ray straight down
 * does not bend): the arc takes that curvature from the ray's start.
 */
#pragma once

#include <Eigen/Core>

namespace sea_target_geolocation {

/// The Earth radius in the definition of k (k = R / the ray's radius of curvature).
constexpr double kRefractionEarthRadius_m = 6371000.0;

/**
 * @brief One line of sight: p(s) = start + a(s)·direction + b(s)·down at arc length s,
 * with a = sin(κs)/κ, b = (1 − cos κs)/κ; @c down is the unit vector perpendicular to
 * @c direction in its vertical plane, towards the Earth. κ = 0 is the straight ray.
 */
struct SightArc {
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  ///< unit, at the start
  Eigen::Vector3d down = Eigen::Vector3d::Zero();         ///< unit (zero when κ = 0)
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();           ///< unit vertical at the start
  double k = 0.0;               ///< the coefficient of refraction
  double curvature = 0.0;       ///< κ, 1/m: k·sin(zenith)/R
  double per_k = 0.0;           ///< dκ/dk = sin(zenith)/R
  double sin_zenith = 0.0;      ///< of the direction at the start (|direction × up|)

  /// What moves the point at one arc length: p = start + a·direction + b·down, and
  /// ∂p/∂κ at that arc length.
  struct Motion {
    double a = 0.0, b = 0.0;
    Eigen::Vector3d per_curvature = Eigen::Vector3d::Zero();
    /// turned() as δp = turn_along·δd + turn_up·(up·δd)·direction + (down·δd)·turn_down.
    double turn_along = 0.0, turn_up = 0.0;
    Eigen::Vector3d turn_down = Eigen::Vector3d::Zero();
  };
  Motion motionAt(double s) const;
  /**
   * @brief δp of the point of @p m when the start direction turns by @p dd (⊥
   * direction) at fixed arc length and k: a·δd, plus the vertical plane's down vector
   * n = −v/|v| (v = up − (up·d)·d) turning by (I − n·nᵀ)·((up·δd)·d + (up·d)·δd)/|v|,
   * plus κ ∝ |v| changing by k/R·(up·d)·(n·δd).
   */
  Eigen::Vector3d turned(const Motion& m, const Eigen::Vector3d& dd) const;

  /// The two coefficients a(s), b(s), stable for small κs.
  void coefficients(double s, double& a, double& b) const;
  /// Their derivatives with respect to κ at fixed s.
  void coefficientsPerCurvature(double s, double& da, double& db) const;
  Eigen::Vector3d at(double s) const;
  /// The unit tangent at arc length @p s.
  Eigen::Vector3d tangent(double s) const;
};

/// The arc leaving @p start along the unit @p direction, with @p up the local vertical
/// (unit) at the start and coefficient @p k.
SightArc sightArc(const Eigen::Vector3d& start, const Eigen::Vector3d& direction, const Eigen::Vector3d& up, double k);

/**
 * @brief The unit direction in which a line of sight must leave a point to reach the
 * point @p chord away (any frame; @p up the unit vertical at the start in that frame):
 * the chord turned up in its vertical plane by asin(κ·|chord|/2), the angle between a
 * circle's chord and its tangent. κ depends on the direction found, so it is iterated
 * (three passes reach 1e-15 rad: κ changes by parts in 10⁵ between them). k = 0 gives
 * the chord's direction.
 */
Eigen::Vector3d departureToward(const Eigen::Vector3d& chord, const Eigen::Vector3d& up, double k);

}  // namespace sea_target_geolocation
