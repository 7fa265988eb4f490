#include "sea_target_geolocation/surface.h"

#include <GeographicLib/Geoid.hpp>
#include <proj.h>

#include <cmath>
#include <limits>

namespace sea_target_geolocation {

namespace {

class EllipsoidGeoid final : public GeoidModel {
 public:
  double undulation(double, double) const override { return 0.0; }
  std::string description() const override { return "ellipsoid (N = 0)"; }
};

/// A vertical-offset grid read by PROJ. `+multiplier=1` makes the forward
/// transformation z_out = z_in + N, so transforming z = 0 returns N.
class ProjGridGeoid final : public GeoidModel {
 public:
  explicit ProjGridGeoid(const std::string& grid) : grid_(grid) {
    context_ = proj_context_create();
    proj_log_level(context_, PJ_LOG_NONE);
    const std::string definition = "+proj=vgridshift +grids=" + grid + " +multiplier=1";
    transform_ = proj_create(context_, definition.c_str());
    if (transform_ == nullptr) {
      const std::string reason = proj_context_errno_string(context_, proj_context_errno(context_));
      proj_context_destroy(context_);
      throw ConfigError("surface.model: cannot open geoid grid '" + grid + "' through PROJ (" + reason +
                        "); on Debian it ships in the proj-data package");
    }
  }
  ~ProjGridGeoid() override {
    proj_destroy(transform_);
    proj_context_destroy(context_);
  }
  ProjGridGeoid(const ProjGridGeoid&) = delete;
  ProjGridGeoid& operator=(const ProjGridGeoid&) = delete;

  double undulation(double lat_deg, double lon_deg) const override {
    PJ_COORD in = proj_coord(proj_torad(lon_deg), proj_torad(lat_deg), 0.0, 0.0);
    PJ_COORD out = proj_trans(transform_, PJ_FWD, in);
    if (!std::isfinite(out.xyz.z) || out.xyz.z == HUGE_VAL) {
      proj_errno_reset(transform_);
      return std::numeric_limits<double>::quiet_NaN();
    }
    return out.xyz.z;
  }
  std::string description() const override { return grid_ + " via PROJ"; }

 private:
  std::string grid_;
  PJ_CONTEXT* context_ = nullptr;
  PJ* transform_ = nullptr;
};

class GeographicLibGeoid final : public GeoidModel {
 public:
  explicit GeographicLibGeoid(const std::string& name) : name_(name) {
    try {
      geoid_ = std::make_unique<GeographicLib::Geoid>(name, "", true, true);
    } catch (const GeographicLib::GeographicErr& e) {
      throw ConfigError("surface.model: '" + name + "' is neither ellipsoid nor egm96 and no GeographicLib geoid "
                        "dataset of that name is installed in " + GeographicLib::Geoid::DefaultGeoidPath() +
                        " (" + e.what() + ")");
    }
  }
  double undulation(double lat_deg, double lon_deg) const override { return (*geoid_)(lat_deg, lon_deg); }
  std::string description() const override { return name_ + " via GeographicLib"; }

 private:
  std::string name_;
  std::unique_ptr<GeographicLib::Geoid> geoid_;
};

}  // namespace

std::shared_ptr<const GeoidModel> makeGeoidModel(const std::string& model) {
  if (model == "ellipsoid") return std::make_shared<EllipsoidGeoid>();
  if (model == "egm96") return std::make_shared<ProjGridGeoid>("egm96_15.gtx");
  return std::make_shared<GeographicLibGeoid>(model);
}

SurfaceModel::SurfaceModel(const SurfaceConfig& config)
    : SurfaceModel(makeGeoidModel(config.model), config.offset_m) {}

SurfaceModel::SurfaceModel(std::shared_ptr<const GeoidModel> geoid, double offset_m)
    : geoid_(std::move(geoid)),
      offset_m_(offset_m),
      ellipsoid_(dynamic_cast<const EllipsoidGeoid*>(geoid_.get()) != nullptr) {}

InsHeightModel::InsHeightModel(const Config& config, const std::shared_ptr<const GeoidModel>& surface_geoid,
                               const std::string& surface_model) {
  if (config.ins_height_reference != HeightReference::Msl) return;
  geoid_ = surface_geoid && surface_model == config.ins_geoid ? surface_geoid : makeGeoidModel(config.ins_geoid);
}

InsHeightModel::InsHeightModel(const Config& config) : InsHeightModel(config, nullptr, "") {}

}  // namespace sea_target_geolocation
