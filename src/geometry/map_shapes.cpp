#include "sea_target_geolocation/geometry/map_shapes.h"


#include <algorithm>
#include <cmath>
#include <optional>

#include "sea_target_geolocation/geometry/rotations.h"

namespace sea_target_geolocation {

const double kEllipse95Scale = std::sqrt(-2.0 * std::log(0.05));

std::vector<GeodeticPoint> ringAround(const GeodeticPoint& centre, const std::function<double(double)>& radius_m,
                                      int segments) {
  std::vector<GeodeticPoint> ring;
  ring.reserve(static_cast<std::size_t>(segments) + 1);
  const double step = 360.0 / segments;
  for (int k = 0; k < segments; ++k) {
    const double azimuth = k == 0 ? 0.0 : 360.0 - k * step;  // north, then west: counter-clockwise
    GeodeticPoint p{0.0, 0.0, centre.height_m};
    geodesicDirect(centre.lat_deg, centre.lon_deg, azimuth, radius_m(azimuth), p.lat_deg,
                                            p.lon_deg);
    ring.push_back(p);
  }
  ring.push_back(ring.front());
  return ring;
}

GeodeticPoint pointAlong(const GeodeticPoint& start, double azimuth_deg, double distance_m) {
  GeodeticPoint p{0.0, 0.0, start.height_m};
  geodesicDirect(start.lat_deg, start.lon_deg, azimuth_deg, distance_m, p.lat_deg, p.lon_deg);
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

namespace {

/// The image border, clockwise from the top-left corner, @p n pixels an edge.
std::vector<Pixel> borderPixels(double w, double h, int n) {
  std::vector<Pixel> border;
  for (int k = 0; k < n; ++k) border.push_back({w * k / n, 0.0});
  for (int k = 0; k < n; ++k) border.push_back({w, h * k / n});
  for (int k = 0; k < n; ++k) border.push_back({w - w * k / n, h});
  for (int k = 0; k < n; ++k) border.push_back({0.0, h - h * k / n});
  return border;
}

}  // namespace

Footprint cameraFootprint(const Geolocator& locator, const PoseGeometry& pose, int samples_per_edge) {
  Footprint out;
  if (!pose.ok()) return out;
  const double w = locator.camera().config().width_px, h = locator.camera().config().height_px;
  LocateOptions quick;
  quick.uncertainty = false;
  quick.ground_range = false;
  auto on_sea = [&](const Pixel& p) {
    const Geolocation g = locator.locate(pose, p, std::nullopt, quick);
    return g.ok() ? std::optional<GeodeticPoint>(GeodeticPoint{g.lat_deg, g.lon_deg, g.height_m}) : std::nullopt;
  };
  const std::vector<Pixel> border = borderPixels(w, h, std::max(1, samples_per_edge));
  std::vector<std::optional<GeodeticPoint>> hits;
  std::vector<Pixel> inside;  // border pixels on the sea
  for (const Pixel& p : border) {
    hits.push_back(on_sea(p));
    if (hits.back()) inside.push_back(p);
  }
  if (inside.empty()) return out;
  // A pixel inside the convex region of pixels on the sea: the mean of its border pixels.
  Pixel anchor{0.0, 0.0};
  for (const Pixel& p : inside) anchor = {anchor.u + p.u / inside.size(), anchor.v + p.v / inside.size()};
  if (!on_sea(anchor)) anchor = inside.front();
  // The last pixel on the sea from the anchor toward @p outside (bisection).
  auto horizon_toward = [&](const Pixel& outside) {
    double lo = 0.0, hi = 1.0;
    std::optional<GeodeticPoint> last = on_sea(anchor);
    for (int k = 0; k < 20; ++k) {
      const double mid = 0.5 * (lo + hi);
      const auto g = on_sea({anchor.u + mid * (outside.u - anchor.u), anchor.v + mid * (outside.v - anchor.v)});
      if (g) {
        lo = mid;
        last = g;
      } else {
        hi = mid;
      }
    }
    return *last;
  };
  // The border pixels on the sea are one arc of the border (a convex region), the
  // others the rest: start at the first pixel on the sea after those that are not, so
  // that the horizon is one stretch at the end of the ring.
  const std::size_t n = border.size();
  std::size_t start = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (hits[k] && !hits[(k + n - 1) % n]) start = k;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = (start + i) % n;
    if (hits[k]) {
      out.ring.push_back(*hits[k]);
    } else {
      out.ring.push_back(horizon_toward(border[k]));
      out.horizon.push_back(out.ring.back());
    }
  }
  out.ring.push_back(out.ring.front());
  return out;
}

}  // namespace sea_target_geolocation
