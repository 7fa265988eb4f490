#include "sea_target_geolocation/io/geoid_files.h"

#include <GeographicLib/Geoid.hpp>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <vector>

namespace sea_target_geolocation {

namespace {

/**
 * A geoid grid in NOAA's GTX format (the format of proj-data's `egm96_15.gtx`) into a
 * GridGeoid, which interpolates it bilinearly as PROJ's vgridshift does (test_surface
 * checks the two agree everywhere). Header, big-endian: south latitude, west longitude,
 * latitude and longitude steps (degrees, float64), rows and columns (int32); then
 * rows × columns float32 undulations, south row first, west to east.
 */
std::shared_ptr<const GeoidModel> readGtx(const std::string& path, std::ifstream& in) {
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
  GridShape shape;
  shape.south_deg = float64(0);
  shape.west_deg = float64(8);
  shape.step_lat_deg = float64(16);
  shape.step_lon_deg = float64(24);
  shape.rows = static_cast<std::int32_t>(big_endian(32, 4));
  shape.cols = static_cast<std::int32_t>(big_endian(36, 4));
  const GridShape& g = shape;
  if (!(g.step_lat_deg > 0.0 && g.step_lon_deg > 0.0 && g.rows >= 2 && g.cols >= 2 && g.rows <= 100000 &&
        g.cols <= 100000 && std::isfinite(g.south_deg) && std::isfinite(g.west_deg) &&
        std::isfinite(1.0 / g.step_lat_deg) && std::isfinite(1.0 / g.step_lon_deg))) {
    throw bad("header is not a GTX grid's");
  }
  const std::size_t count = static_cast<std::size_t>(g.rows) * static_cast<std::size_t>(g.cols);
  std::vector<std::uint32_t> raw(count);
  if (!in.read(reinterpret_cast<char*>(raw.data()), static_cast<std::streamsize>(4 * count))) {
    throw bad("shorter than its " + std::to_string(g.rows) + " × " + std::to_string(g.cols) + " values");
  }
  std::vector<float> values(count);
  for (std::size_t i = 0; i < count; ++i) {
    const std::uint32_t v = raw[i];
    const std::uint32_t host = (v >> 24) | ((v >> 8) & 0xff00u) | ((v << 8) & 0xff0000u) | (v << 24);
    float value;
    std::memcpy(&value, &host, sizeof value);
    // GTX marks a missing value −88.8888 (EGM96 has none): no undulation there.
    values[i] = std::abs(value + 88.8888f) < 1e-3f ? std::numeric_limits<float>::quiet_NaN() : value;
  }
  return std::make_shared<const GridGeoid>(shape, std::move(values), path);
}

std::shared_ptr<const GeoidModel> loadGtx(const std::string& name) {
  std::string tried;
  for (const std::string& dir : projSearchPaths()) {
    const std::string path = dir + "/" + name;
    std::ifstream in(path, std::ios::binary);
    if (!in) {
      tried += (tried.empty() ? "" : ", ") + dir;
      continue;
    }
    return readGtx(path, in);
  }
  throw ConfigError("surface.model: geoid grid '" + name + "' not found in PROJ's directories (" + tried +
                    "); on Debian it ships in the proj-data package");
}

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

std::vector<std::string> projSearchPaths() {
  // PROJ 9's order (proj_info().searchpath): the user's writable directory (under a
  // home that cannot be written, /tmp), then PROJ_DATA (or the older PROJ_LIB) if set,
  // else the directory Debian installs to.
  std::vector<std::string> paths;
  const auto env = [](const char* name) -> std::string {
    const char* value = std::getenv(name);
    return value && *value ? value : "";
  };
  if (const std::string xdg = env("XDG_DATA_HOME"); !xdg.empty()) {
    paths.push_back(xdg + "/proj");
  } else if (const std::string home = env("HOME"); !home.empty() && ::access(home.c_str(), W_OK) == 0) {
    paths.push_back(home + "/.local/share/proj");
  } else {
    paths.emplace_back("/tmp/proj");
  }
  std::string data = env("PROJ_DATA");
  if (data.empty()) data = env("PROJ_LIB");
  if (data.empty()) data = "/usr/share/proj";
  for (std::size_t begin = 0; begin <= data.size();) {
    const std::size_t end = std::min(data.find(':', begin), data.size());
    if (end > begin) paths.push_back(data.substr(begin, end - begin));
    begin = end + 1;
  }
  return paths;
}

std::shared_ptr<const GeoidModel> makeGeoidModel(const std::string& model) {
  // Loaded once per process and kept: a grid is megabytes read from disk (EGM2008's
  // hundreds), and callers ask per use (simulate's KLV writer once per packet took
  // 2.5 minutes for an hour's flight when the last user's release freed the grid).
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const GeoidModel>> loaded;
  const std::lock_guard<std::mutex> lock(mutex);
  std::shared_ptr<const GeoidModel>& kept = loaded[model];
  if (!kept) {
    if (model == "ellipsoid") kept = ellipsoidGeoid();
    else if (model == "egm96") kept = loadGtx("egm96_15.gtx");
    else kept = std::make_shared<GeographicLibGeoid>(model);
  }
  return kept;
}

GeoidGrids loadGeoidGrids(const Config& config) {
  GeoidGrids grids;
  grids.surface = makeGeoidModel(config.surface.model);
  if (config.ins_height_reference == HeightReference::Msl) grids.ins = makeGeoidModel(config.ins_geoid);
  return grids;
}

}  // namespace sea_target_geolocation
