/**
 * @file map_shapes.h
 * @brief What the maps draw on the sea, computed once for the CLI's GeoJSON/KML and
 * for rviz: rings around a point (a circle, the 95 % ellipse of a horizontal error)
 * and the camera's footprint.
 */
#pragma once

#include <functional>
#include <vector>

#include "sea_target_geolocation/geodesy.h"
#include "sea_target_geolocation/geolocator.h"

namespace sea_target_geolocation {

/**
 * @brief A closed ring around @p centre: the points at geodesic distance
 * radius_m(azimuth) from it, at azimuths k·360°/@p segments from north (clockwise
 * seen from above), the first repeated at the end; every point at the centre's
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

/**
 * @brief Where the image's corners meet the sea for @p pose: (0,0), (w,0), (w,h),
 * (0,h) and (0,0) again, leaving out the corners that look above the horizon. Empty
 * when @p pose is not usable.
 */
std::vector<GeodeticPoint> cameraFootprint(const Geolocator& locator, const PoseGeometry& pose);

}  // namespace sea_target_geolocation
