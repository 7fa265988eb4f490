/**
 * @file surface.h
 * @brief The sea surface as a geodetic height: h_s = N(lat, lon) + offset (docs/frames.md).
 */
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "sea_target_geolocation/core/config.h"

namespace sea_target_geolocation {

/// Geoid undulation N (metres above WGS-84) as a function of position.
class GeoidModel {
 public:
  virtual ~GeoidModel() = default;
  virtual double undulation(double lat_deg, double lon_deg) const = 0;
  /// Human-readable name of the dataset, e.g. "egm96 (/usr/share/proj/egm96_15.gtx)".
  virtual std::string description() const = 0;
};

/// N = 0: the bare WGS-84 ellipsoid (one shared instance: SurfaceModel tells it apart).
std::shared_ptr<const GeoidModel> ellipsoidGeoid();

/// Where a grid's values are: its south-west node and steps (degrees), its size.
struct GridShape {
  double south_deg = 0, west_deg = 0, step_lat_deg = 0, step_lon_deg = 0;
  int rows = 0, cols = 0;
};

/**
 * @brief A geoid given as a grid of undulations (rows × cols, south row first, west to
 * east), interpolated bilinearly as PROJ's vgridshift does; a grid that spans 360° of
 * longitude wraps around. NaN outside the grid and at missing values. Read-only: shared
 * by every model and thread (io's geoid_files reads the grids).
 */
class GridGeoid final : public GeoidModel {
 public:
  GridGeoid(const GridShape& shape, std::vector<float> values, std::string description);
  double undulation(double lat_deg, double lon_deg) const override;
  std::string description() const override { return description_; }

 private:
  double south_, west_;
  double per_dlat_, per_dlon_;  ///< 1 / the steps (exact for EGM96's 0.25°): a multiply per lookup, not a division
  int rows_, cols_;
  bool wraps_;
  std::vector<float> values_;
  std::string description_;
};

/// The grids a configuration's surface.model and ins.geoid name, as the locator takes
/// them (io's loadGeoidGrids reads them): the surface's (null: the ellipsoid) and, for
/// MSL INS heights, ins.geoid's.
struct GeoidGrids {
  std::shared_ptr<const GeoidModel> surface;
  std::shared_ptr<const GeoidModel> ins;
};

/// The sea surface: geoid plus a constant offset (tide, local datum).
class SurfaceModel {
 public:
  /// @p geoid: ellipsoidGeoid() for the bare ellipsoid.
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
 * (ins.height_reference) plus the undulation of `ins.geoid` (docs/frames.md: always a geoid,
 * whatever surface.model), an ellipsoidal one as it is. The one place this is decided.
 */
class InsHeightModel {
 public:
  /// @p ins_geoid: the grid of ins.geoid, required for MSL heights (loadGeoidGrids).
  InsHeightModel(const Config& config, std::shared_ptr<const GeoidModel> ins_geoid);
  /// NaN where the geoid is undefined.
  double ellipsoidal(double lat_deg, double lon_deg, double height_m) const {
    return geoid_ ? height_m + geoid_->undulation(lat_deg, lon_deg) : height_m;
  }

 private:
  std::shared_ptr<const GeoidModel> geoid_;  ///< null for ellipsoidal INS heights
};

}  // namespace sea_target_geolocation
