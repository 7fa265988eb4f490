/**
 * @file map_shapes.h
 * @brief What the maps draw on the sea, computed once for the CLI's GeoJSON/KML and
 * for rviz: rings around a point (a circle, the 95 % ellipse of a horizontal error)
 * and the camera's footprint.
 */
#pragma once

#include <functional>
#include <vector>

#include "sea_target_geolocation/geometry/geodesy.h"
#include "sea_target_geolocation/geometry/geolocator.h"

namespace sea_target_geolocation {

/**
 * @brief A closed ring around @p centre: the points at geodesic distance
 * radius_m(azimuth) from it, at azimuths −k·360°/@p segments from north:
 * counter-clockwise seen from above, as RFC 7946 (GeoJSON) and KML want a polygon's
 * outer ring; the first point repeated at the end; every point at the centre's
 * height. GeographicLib's direct geodesic problem, exact at any radius.
 */
std::vector<GeodeticPoint> ringAround(const GeodeticPoint& centre, const std::function<double(double azimuth_deg)>& radius_m,
                                      int segments = 36);

/// The circle of @p radius_m around @p centre (the CEP95 circle of the maps).
std::vector<GeodeticPoint> circleAround(const GeodeticPoint& centre, double radius_m);

/// χ²₂ radius of the 95 % ellipse, in standard deviations: √(−2 ln 0.05) ≈ 2.4477.
extern const double kEllipse95Scale;

/**
 * @brief The 95 % ellipse of a horizontal error around @p centre: the points x with
 * xᵀ Σ⁻¹ x = kEllipse95Scale², Σ the east/north covariance of standard deviations
 * @p sigma_east_m, @p sigma_north_m and correlation @p correlation. Σ is floored at
 * (1 mm)² on its diagonal so that a degenerate covariance still draws (a thin ellipse).
 */
std::vector<GeodeticPoint> errorEllipse95(const GeodeticPoint& centre, double sigma_east_m, double sigma_north_m,
                                          double correlation);

/// The point @p distance_m from @p start along the geodesic of @p azimuth_deg
/// (GeographicLib's direct problem), at the start's height.
GeodeticPoint pointAlong(const GeodeticPoint& start, double azimuth_deg, double distance_m);

/**
 * @brief A drift arrow from @p start: where a target drifting at (@p vel_east_mps,
 * @p vel_north_mps) will be after @p horizon_s, with a head of two barbs (a fifth of
 * the length, 25° off the shaft): tail, tip, barb, tip, barb. Just the tail for no drift.
 */
std::vector<GeodeticPoint> driftArrow(const GeodeticPoint& start, double vel_east_mps, double vel_north_mps,
                                      double horizon_s);

/// The part of the sea an image shows (see cameraFootprint).
struct Footprint {
  /// Closed (the first point repeated at the end), in the image's clockwise order from
  /// its top-left: the image border where it meets the sea, and the horizon where the
  /// border looks above it. Empty when no part of the image meets the sea.
  std::vector<GeodeticPoint> ring;
  /// The stretch of the ring that is the horizon (the rays that graze the surface), in
  /// the ring's order; empty when the whole image is on the sea.
  std::vector<GeodeticPoint> horizon;
};

/**
 * @brief The footprint of an image for @p pose: the border sampled at
 * @p samples_per_edge pixels an edge, each located on the surface; where the border
 * looks above the horizon, the horizon instead — found by bisection, on the line from a
 * pixel that meets the sea to the border pixel that does not (the pixels that meet the
 * surface are a convex region of the image: the rays that meet a convex surface form a
 * convex cone), to 1e-6 of that line. Empty when @p pose is not usable.
 */
Footprint cameraFootprint(const Geolocator& locator, const PoseGeometry& pose, int samples_per_edge = 8);

}  // namespace sea_target_geolocation
