#include "sea_target_geolocation/geometry/surface.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace sea_target_geolocation {

namespace {

class EllipsoidGeoid final : public GeoidModel {
 public:
  double undulation(double, double) const override { return 0.0; }
  std::string description() const override { return "ellipsoid (N = 0)"; }
};

}  // namespace

std::shared_ptr<const GeoidModel> ellipsoidGeoid() {
  static const std::shared_ptr<const GeoidModel> ellipsoid = std::make_shared<EllipsoidGeoid>();
  return ellipsoid;
}

GridGeoid::GridGeoid(const GridShape& shape, std::vector<float> values, std::string description)
    : south_(shape.south_deg),
      west_(shape.west_deg),
      per_dlat_(1.0 / shape.step_lat_deg),
      per_dlon_(1.0 / shape.step_lon_deg),
      rows_(shape.rows),
      cols_(shape.cols),
      wraps_(std::abs(shape.cols * shape.step_lon_deg - 360.0) < 1e-9),
      values_(std::move(values)),
      description_(std::move(description)) {
  if (values_.size() != static_cast<std::size_t>(rows_) * static_cast<std::size_t>(cols_)) {
    throw std::invalid_argument("GridGeoid: " + std::to_string(values_.size()) + " values for a " +
                                std::to_string(rows_) + " x " + std::to_string(cols_) + " grid");
  }
}

double GridGeoid::undulation(double lat_deg, double lon_deg) const {
  const double y = (lat_deg - south_) * per_dlat_;
  if (!(y >= 0.0 && y <= rows_ - 1)) return std::numeric_limits<double>::quiet_NaN();
  double x = (lon_deg - west_) * per_dlon_;
  if (wraps_) {
   // fmod only for longitudes off the grid.s own range.
    if (!(x >= 0.0 && x < cols_)) x = std::fmod(x, cols_);
    if (x < 0.0) x += cols_;
  } else if (!(x >= 0.0 && x <= cols_ - 1)) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  if (!std::isfinite(x)) return std::numeric_limits<double>::quiet_NaN();
  const int row = std::min(static_cast<int>(y), rows_ - 2);
  const int col = std::min(static_cast<int>(x), cols_ - 1);
  const int next_col = col + 1 < cols_ ? col + 1 : (wraps_ ? 0 : col);
  const double fy = y - row, fx = x - col;
  const float* south = &values_[static_cast<std::size_t>(row) * cols_];
  const float* north = south + cols_;
  return (1.0 - fy) * ((1.0 - fx) * south[col] + fx * south[next_col]) +
         fy * ((1.0 - fx) * north[col] + fx * north[next_col]);
}

SurfaceModel::SurfaceModel(std::shared_ptr<const GeoidModel> geoid, double offset_m)
    : geoid_(std::move(geoid)),
      offset_m_(offset_m),
      ellipsoid_(geoid_ == ellipsoidGeoid()) {
  if (!geoid_) throw std::invalid_argument("SurfaceModel: no geoid given (ellipsoidGeoid() for none)");
}

InsHeightModel::InsHeightModel(const Config& config, std::shared_ptr<const GeoidModel> ins_geoid) {
  if (config.ins_height_reference != HeightReference::Msl) return;
  if (!ins_geoid) throw std::invalid_argument("InsHeightModel: MSL INS heights need the grid of ins.geoid");
  geoid_ = std::move(ins_geoid);
}

}  // namespace sea_target_geolocation
