/**
 * @file pointing.h
 * @brief The reverse question of locate (docs/ros.md "Pixels and pointing"): given a
 * position on the sea (a MAYDAY, a radar contact, a point clicked on a chart), the pan
 * and tilt that put it at the image centre for the platform's INS pose — the gimbal
 * inverted (gimbal.h) on the direction from the platform to the point, and checked by
 * locating the image centre with those angles.
 */
#pragma once

#include <optional>

#include "sea_target_geolocation/geometry/geolocator.h"
#include "sea_target_geolocation/geometry/gimbal.h"

namespace sea_target_geolocation {

struct Pointing {
  Status status = Status::InvalidInput;
  const char* detail = "";
  PodAngles pod;                 ///< in the configured sign convention, pan in (−180, 180]
  double target_height_m = 0.0;  ///< ellipsoidal: the one given, or the surface there
  double slant_range_m = 0.0;
  double depression_deg = 0.0;   ///< of the line of sight below the platform's horizontal
  /// The image centre located with these angles (the check: equal to the target
  /// within millimetres when the line of sight meets the surface there first).
  Geolocation centre;
  double centre_error_m = 0.0;   ///< geodesic distance centre → target
  bool ok() const { return status == Status::Ok; }
};

/**
 * @brief The pod angles that put (@p lat_deg, @p lon_deg, @p height_m — ellipsoidal;
 * unset: the surface model's height there) at the image centre for @p ins (heights per
 * ins.height_reference) and @p focal_mm. INVALID_INPUT for a pose or target out of
 * range, NO_INTERSECTION for a target above the platform's horizon of the surface.
 */
Pointing pointAt(const Geolocator& locator, const InsPose& ins, double focal_mm, double lat_deg, double lon_deg,
                 std::optional<double> height_m = std::nullopt);

}  // namespace sea_target_geolocation
