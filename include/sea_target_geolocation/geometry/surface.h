/**
 * @file surface.h
 * @brief The sea surface as a geodetic height: h_s = N(lat, lon) + offset (SPEC §2).
 */
#pragma once

#include <memory>
#include <string>

#include "sea_target_geolocation/config.h"

namespace sea_target_geolocation {

/// Geoid undulation N (metres above WGS-84) as a function of position.
class GeoidModel {
 public:
  virtual ~GeoidModel() = default;
  virtual double undulation(double lat_deg, double lon_deg) const = 0;
  /// Human-readable name of the dataset, e.g. "egm96 (/usr/share/proj/egm96_15.gtx)".
  virtual std::string description() const = 0;
};

/**
 * @brief Builds the geoid of `surface.model`:
 *  - `ellipsoid`: N = 0;
 *  - `egm96`: Debian proj-data's 15′ grid `egm96_15.gtx`, found in PROJ's search
 *    path, read once per process and interpolated bilinearly as PROJ's
 *    `+proj=vgridshift` does (tested equal to it);
 *  - anything else: a GeographicLib geoid dataset of that name (e.g. `egm2008-1`),
 *    cubic interpolation, from GeographicLib's geoid directory.
 * Throws ConfigError when the dataset is not installed.
 *
 * Every model is safe to share between threads (the grids are read-only once loaded;
 * GeographicLib's dataset is loaded whole, in its thread-safe mode).
 */
std::shared_ptr<const GeoidModel> makeGeoidModel(const std::string& model);

/// The sea surface: geoid plus a constant offset (tide, local datum).
class SurfaceModel {
 public:
  explicit SurfaceModel(const SurfaceConfig& config);
  SurfaceModel(std::shared_ptr<const GeoidModel> geoid, double offset_m);

  bool isEllipsoid() const { return ellipsoid_; }
  double undulation(double lat_deg, double lon_deg) const {
    return ellipsoid_ ? 0.0 : geoid_->undulation(lat_deg, lon_deg);
  }
  /// Geodetic height of the sea surface at (lat, lon).
  double height(double lat_deg, double lon_deg) const { return undulation(lat_deg, lon_deg) + offset_m_; }
  double offset() const { return offset_m_; }
  const GeoidModel& geoid() const { return *geoid_; }
  const std::shared_ptr<const GeoidModel>& geoidPointer() const { return geoid_; }

 private:
  std::shared_ptr<const GeoidModel> geoid_;
  double offset_m_;
  bool ellipsoid_;
};

/**
 * @brief INS heights as the locator needs them, ellipsoidal: an `msl` height
 * (ins.height_reference) plus the undulation of `ins.geoid` (SPEC §10: always a geoid,
 * whatever surface.model), an ellipsoidal one as it is. The one place this is decided.
 */
class InsHeightModel {
 public:
  /// @p surface_geoid is shared when it is the geoid ins.geoid names.
  InsHeightModel(const Config& config, const std::shared_ptr<const GeoidModel>& surface_geoid,
                 const std::string& surface_model);
  explicit InsHeightModel(const Config& config);
  /// NaN where the geoid is undefined.
  double ellipsoidal(double lat_deg, double lon_deg, double height_m) const {
    return geoid_ ? height_m + geoid_->undulation(lat_deg, lon_deg) : height_m;
  }

 private:
  std::shared_ptr<const GeoidModel> geoid_;  ///< null for ellipsoidal INS heights
};

}  // namespace sea_target_geolocation
