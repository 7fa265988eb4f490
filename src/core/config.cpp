#include "sea_target_geolocation/core/config.h"

#include <cctype>
#include <cmath>
#include <functional>
#include <map>
#include <sstream>
#include <utility>
#include <vector>


namespace sea_target_geolocation {

bool CameraConfig::hasDistortion() const {
  for (double k : distortion) {
    if (k != 0.0) return true;
  }
  return false;
}

std::array<double, 3> Config::installSigmaDeg() const {
  if (install.sigma_deg) return *install.sigma_deg;
  return {sigmas.install_deg, sigmas.install_deg, sigmas.install_deg};
}

const char* matchModeName(MatchMode mode) { return mode == MatchMode::Nearest ? "nearest" : "interpolate"; }
const char* associationName(Association association) {
  return association == Association::DetectorId ? "detector_id" : "position";
}
const char* filterModelName(FilterModel model) {
  return model == FilterModel::RandomWalk ? "random_walk" : "constant_rate";
}

void checkPhysical(const Config& c) {
  const auto where = [&c](const std::string& key) {
    const auto it = c.key_origins.find(key);
    return (it == c.key_origins.end() ? std::string("(default)") : it->second) + ": key '" + key + "'";
  };
  if (c.tracking.confirm_hits > c.tracking.confirm_window) {
    throw ConfigError(where("tracking.confirm_hits") + ": " + std::to_string(c.tracking.confirm_hits) +
                      " detections cannot fall within " + std::to_string(c.tracking.confirm_window) + " images (" +
                      where("tracking.confirm_window") + ")");
  }
  if (!(c.coverage.detect_range_m[0] < c.coverage.detect_range_m[1])) {
    throw ConfigError(where("coverage.detect_range_m") + ": [" + std::to_string(c.coverage.detect_range_m[0]) + ", " +
                      std::to_string(c.coverage.detect_range_m[1]) + "] m is no band: the nearer range must be below the farther");
  }
  if (c.camera.focal_range_mm && !((*c.camera.focal_range_mm)[0] <= (*c.camera.focal_range_mm)[1])) {
    throw ConfigError(where("camera.focal_range_mm") + ": [" + std::to_string((*c.camera.focal_range_mm)[0]) + ", " +
                      std::to_string((*c.camera.focal_range_mm)[1]) + "] mm: the shortest focal length comes first");
  }
  const double u = c.camera.principalU(), v = c.camera.principalV();
  if (!(u >= 0 && u <= c.camera.width_px && v >= 0 && v <= c.camera.height_px)) {
    std::ostringstream what;
    what << where("camera.principal_point_px") << ": (" << u << ", " << v << ") px is outside the " << c.camera.width_px
         << "x" << c.camera.height_px << " image (" << where("camera.width") << ", " << where("camera.height")
         << "): a calibration made at another resolution, or a binned stream?";
    throw ConfigError(what.str());
  }
}

}  // namespace sea_target_geolocation
