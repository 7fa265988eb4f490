#include "sea_target_geolocation/surface.h"

#include <GeographicLib/Geoid.hpp>
#include <proj.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <vector>

namespace sea_target_geolocation {

namespace {

class EllipsoidGeoid final : public GeoidModel {
 public:
  double undulation(double, double) const override { return 0.0; }
  std::string description() const override { return "ellipsoid (N = 0)"; }
};

/// The directories PROJ searches for its grids (PROJ_DATA, PROJ_LIB, /usr/share/proj…).
std::vector<std::string> projSearchPaths() {
  std::vector<std::string> paths;
  const PJ_INFO info = proj_info();
  for (std::size_t i = 0; i < info.path_count; ++i) paths.emplace_back(info.paths[i]);
  if (paths.empty()) paths.emplace_back("/usr/share/proj");
  return paths;
}

/**
 * A geoid grid in NOAA's GTX format (the format of proj-data's `egm96_15.gtx`), read
 * into memory once per process and interpolated bilinearly as PROJ's vgridshift does
 * (test_surface checks the two agree everywhere). Header, big-endian: south latitude,
 * west longitude, latitude and longitude steps (degrees, float64), rows and columns
 * (int32); then rows × columns float32 undulations, south row first, west to east.
 * A grid that spans 360° of longitude wraps around. Read-only after loading: shared
 * by every model and thread of the process, and much cheaper per call than a PROJ
 * transformation (bench/: the EGM96 surface's figures).
 */
class GtxGeoid final : public GeoidModel {
 public:
  static std::shared_ptr<const GtxGeoid> load(const std::string& name) {
    std::string tried;
    for (const std::string& dir : projSearchPaths()) {
      const std::string path = dir + "/" + name;
      std::ifstream in(path, std::ios::binary);
      if (!in) {
        tried += (tried.empty() ? "" : ", ") + dir;
        continue;
      }
      return std::shared_ptr<const GtxGeoid>(new GtxGeoid(path, in));
    }
    throw ConfigError("surface.model: geoid grid '" + name + "' not found in PROJ's directories (" + tried +
                      "); on Debian it ships in the proj-data package");
  }

  double undulation(double lat_deg, double lon_deg) const override {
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
  std::string description() const override { return path_; }

 private:
  GtxGeoid(const std::string& path, std::ifstream& in) : path_(path) {
    unsigned char header[40];
    auto bad = [&](const std::string& why) { return ConfigError("surface.model: geoid grid " + path + ": " + why); };
    if (!in.read(reinterpret_cast<char*>(header), sizeof header)) throw bad("shorter than its 40-byte header");
    auto big_endian = [&](int offset, int bytes) {
      std::uint64_t v = 0;
      for (int k = 0; k < bytes; ++k) v = v << 8 | header[offset + k];
      return v;
    };
    auto float64 = [&](int offset) {
      const std::uint64_t bits = big_endian(offset, 8);
      double v;
      std::memcpy(&v, &bits, sizeof v);
      return v;
    };
    south_ = float64(0);
    west_ = float64(8);
    dlat_ = float64(16);
    dlon_ = float64(24);
    rows_ = static_cast<std::int32_t>(big_endian(32, 4));
    cols_ = static_cast<std::int32_t>(big_endian(36, 4));
    if (!(dlat_ > 0.0 && dlon_ > 0.0 && rows_ >= 2 && cols_ >= 2 && rows_ <= 100000 && cols_ <= 100000 &&
          std::isfinite(south_) && std::isfinite(west_) && std::isfinite(1.0 / dlat_) && std::isfinite(1.0 / dlon_))) {
      throw bad("header is not a GTX grid's");
    }
    per_dlat_ = 1.0 / dlat_;
    per_dlon_ = 1.0 / dlon_;
    wraps_ = std::abs(cols_ * dlon_ - 360.0) < 1e-9;
    const std::size_t count = static_cast<std::size_t>(rows_) * static_cast<std::size_t>(cols_);
    std::vector<std::uint32_t> raw(count);
    if (!in.read(reinterpret_cast<char*>(raw.data()), static_cast<std::streamsize>(4 * count))) {
      throw bad("shorter than its " + std::to_string(rows_) + " × " + std::to_string(cols_) + " values");
    }
    values_.resize(count);
    for (std::size_t i = 0; i < count; ++i) {
      const std::uint32_t v = raw[i];
      const std::uint32_t host = (v >> 24) | ((v >> 8) & 0xff00u) | ((v << 8) & 0xff0000u) | (v << 24);
      float value;
      std::memcpy(&value, &host, sizeof value);
      // GTX marks a missing value −88.8888 (EGM96 has none): no undulation there.
      values_[i] = std::abs(value + 88.8888f) < 1e-3f ? std::numeric_limits<float>::quiet_NaN() : value;
    }
  }

  std::string path_;
  double south_ = 0, west_ = 0, dlat_ = 0, dlon_ = 0;
  double per_dlat_ = 0, per_dlon_ = 0;  ///< 1 / the steps (exact for EGM96's 0.25°): a multiply per lookup, not a division
  int rows_ = 0, cols_ = 0;
  bool wraps_ = false;
  std::vector<float> values_;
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
  // Loaded once per process and kept: a grid is megabytes read from disk (EGM2008's
  // hundreds), and callers ask per use (simulate's KLV writer once per packet took
  // 2.5 minutes for an hour's flight when the last user's release freed the grid).
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const GeoidModel>> loaded;
  const std::lock_guard<std::mutex> lock(mutex);
  std::shared_ptr<const GeoidModel>& kept = loaded[model];
  if (!kept) {
    if (model == "ellipsoid") kept = std::make_shared<EllipsoidGeoid>();
    else if (model == "egm96") kept = GtxGeoid::load("egm96_15.gtx");
    else kept = std::make_shared<GeographicLibGeoid>(model);
  }
  return kept;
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
