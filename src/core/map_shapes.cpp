#include "sea_target_geolocation/map_shapes.h"

#include <GeographicLib/Geodesic.hpp>

#include <algorithm>
#include <cmath>

#include "sea_target_geolocation/rotations.h"

namespace sea_target_geolocation {

const double kEllipse95Scale = std::sqrt(-2.0 * std::log(0.05));

std::vector<GeodeticPoint> ringAround(const GeodeticPoint& centre, const std::function<double(double)>& radius_m,
                                      int segments) {
  std::vector<GeodeticPoint> ring;
  ring.reserve(static_cast<std::size_t>(segments) + 1);
  const double step = 360.0 / segments;
  for (int k = 0; k <= segments; ++k) {
    const double azimuth = k * step;
    GeodeticPoint p{0.0, 0.0, centre.height_m};
    GeographicLib::Geodesic::WGS84().Direct(centre.lat_deg, centre.lon_deg, azimuth, radius_m(azimuth), p.lat_deg,
                                            p.lon_deg);
    ring.push_back(p);
  }
  return ring;
}

GeodeticPoint pointAlong(const GeodeticPoint& start, double azimuth_deg, double distance_m) {
  GeodeticPoint p{0.0, 0.0, start.height_m};
  GeographicLib::Geodesic::WGS84().Direct(start.lat_deg, start.lon_deg, azimuth_deg, distance_m, p.lat_deg, p.lon_deg);
  return p;
}

std::vector<GeodeticPoint> driftArrow(const GeodeticPoint& start, double vel_east_mps, double vel_north_mps,
                                      double horizon_s) {
  const double length = std::hypot(vel_east_mps, vel_north_mps) * horizon_s;
  if (!(length > 0.0)) return {start};
  const double course = rad2deg(std::atan2(vel_east_mps, vel_north_mps));
  const GeodeticPoint tip = pointAlong(start, course, length);
  // Barbs point back from the tip: the reverse course ± 25°.
  const double back = course + 180.0;
  return {start, tip, pointAlong(tip, back - 25.0, 0.2 * length), tip, pointAlong(tip, back + 25.0, 0.2 * length)};
}

std::vector<GeodeticPoint> circleAround(const GeodeticPoint& centre, double radius_m) {
  return ringAround(centre, [radius_m](double) { return radius_m; });
}

std::vector<GeodeticPoint> errorEllipse95(const GeodeticPoint& centre, double sigma_east_m, double sigma_north_m,
                                          double correlation) {
  constexpr double kFloor_m2 = 1e-6;
  const double ee = sigma_east_m * sigma_east_m + kFloor_m2;
  const double nn = sigma_north_m * sigma_north_m + kFloor_m2;
  const double en = std::clamp(correlation, -1.0, 1.0) * sigma_east_m * sigma_north_m;
  const double det = ee * nn - en * en;
  // Along the unit direction u = (sin a, cos a): r = k / √(uᵀ Σ⁻¹ u), Σ⁻¹ = adj Σ / det.
  return ringAround(centre, [&](double azimuth_deg) {
    const double e = std::sin(deg2rad(azimuth_deg)), n = std::cos(deg2rad(azimuth_deg));
    const double quadratic = nn * e * e - 2.0 * en * e * n + ee * n * n;  // uᵀ adj Σ u
    return kEllipse95Scale * std::sqrt(det / quadratic);
  });
}

std::vector<GeodeticPoint> cameraFootprint(const Geolocator& locator, const PoseGeometry& pose) {
  std::vector<GeodeticPoint> corners;
  if (!pose.ok()) return corners;
  const double w = locator.camera().config().width_px, h = locator.camera().config().height_px;
  LocateOptions quick;
  quick.uncertainty = false;
  quick.ground_range = false;
  for (const Pixel& corner : {Pixel{0, 0}, Pixel{w, 0}, Pixel{w, h}, Pixel{0, h}, Pixel{0, 0}}) {
    const Geolocation g = locator.locate(pose, corner, std::nullopt, quick);
    if (g.ok()) corners.push_back({g.lat_deg, g.lon_deg, g.height_m});
  }
  return corners;
}

}  // namespace sea_target_geolocation
