#include "sea_target_geolocation/geometry/pointing.h"

#include <cmath>

#include "sea_target_geolocation/geometry/geodesy.h"
#include "sea_target_geolocation/geometry/rotations.h"

namespace sea_target_geolocation {

Pointing pointAt(const Geolocator& locator, const InsPose& ins, double focal_mm, double lat_deg, double lon_deg,
                 std::optional<double> height_m) {
  Pointing out;
  if (!(std::abs(lat_deg) <= 90.0) || !(std::abs(lon_deg) <= 360.0) || (height_m && !std::isfinite(*height_m))) {
    out.detail = "target position out of range";
    return out;
  }
  // The platform's geometry (ECEF position, ENU basis) from a pose with the gimbal at
  // rest: prepare() validates the pose and converts an MSL height.
  const PoseGeometry platform = locator.prepare(ins, PodAngles{0.0, 0.0, focal_mm});
  if (!platform.ok()) {
    out.status = platform.status;
    out.detail = platform.detail;
    return out;
  }
  out.target_height_m = height_m ? *height_m : locator.surface().height(lat_deg, lon_deg);
  Eigen::Vector3d target_ecef;
  ecefFromEnu(lat_deg, lon_deg, out.target_height_m, target_ecef);
  const Eigen::Vector3d line_enu = platform.ecef_from_enu.transpose() * (target_ecef - platform.ecef);
  out.slant_range_m = line_enu.norm();
  if (!(out.slant_range_m > 0.0)) {
    out.detail = "the target is at the platform";
    return out;
  }
  // The line of sight leaves along the arc that refraction bends onto the target.
  const Eigen::Vector3d departure = locator.departureEnu(line_enu);
  out.depression_deg = rad2deg(std::asin(-departure.z()));
  InsPose pod_ins = ins;  // podAnglesToward wants the attitude only
  out.pod = podAnglesToward(locator.config(), pod_ins, departure, focal_mm);
  // The check: the image centre with these angles.
  const Pixel centre{locator.config().camera.principalU(), locator.config().camera.principalV()};
  out.centre = locator.locate(locator.prepare(ins, out.pod), centre, height_m);
  if (!out.centre.ok()) {
    out.status = out.centre.status;
    out.detail = out.centre.status == Status::NoIntersection ? "the target is above the horizon of the surface"
                                                             : out.centre.detail;
    return out;
  }
  out.centre_error_m = geodesicDistance(out.centre.lat_deg, out.centre.lon_deg, lat_deg, lon_deg);
  // The intersection is exact to micrometres: metres mean the line of sight met the
  // surface somewhere else first (a target beyond the platform's horizon).
  if (out.centre_error_m > 1.0) {
    out.status = Status::NoIntersection;
    out.detail = "the line of sight meets the surface before the target (beyond the horizon)";
    return out;
  }
  out.status = Status::Ok;
  return out;
}

}  // namespace sea_target_geolocation
