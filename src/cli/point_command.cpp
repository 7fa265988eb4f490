// seageo point: the pan and tilt that put a position at the image centre (docs/ros.md),
// for an operator given a position (a MAYDAY, a radar contact) rather than a pixel.
#include <iostream>
#include <memory>

#include "commands.h"
#include "sea_target_geolocation/core/numbers.h"
#include "sea_target_geolocation/geometry/pointing.h"
#include "sea_target_geolocation/io/geoid_files.h"

namespace sea_target_geolocation::cli {

namespace {

struct PointOptions {
  std::vector<std::string> configs;
  InsPose ins;
  double focal_mm = 0.0;
  double lat_deg = 0.0, lon_deg = 0.0;
  std::optional<double> height_m;
  bool json = false;
};

const char* const kHeader =
    "status,pan_deg,tilt_deg,focal_mm,target_lat_deg,target_lon_deg,target_height_m,slant_range_m,depression_deg,"
    "centre_lat_deg,centre_lon_deg,centre_error_m,detail";

int runPoint(const PointOptions& o) {
  const std::optional<Config> config = loadCommandConfig(o.configs, "point");
  if (!config) return kExitUsage;
  const Geolocator locator(*config, loadGeoidGrids(*config));
  const Pointing p = pointAt(locator, o.ins, o.focal_mm, o.lat_deg, o.lon_deg, o.height_m);
  // Angles only when they do what was asked; the centre as located, when it was.
  auto angle = [&](double v) { return p.ok() ? fixed(v, 6) : std::string(); };
  auto centre = [&](double v, int decimals) { return p.centre.ok() ? fixed(v, decimals) : std::string(); };
  if (o.json) {
    std::cout << "{\"status\":\"" << statusName(p.status) << "\"";
    if (p.ok()) std::cout << ",\"pan_deg\":" << angle(p.pod.pan_deg) << ",\"tilt_deg\":" << angle(p.pod.tilt_deg);
    std::cout << ",\"focal_mm\":" << fixed(o.focal_mm, 3) << ",\"target_lat_deg\":" << fixed(o.lat_deg, 9)
              << ",\"target_lon_deg\":" << fixed(o.lon_deg, 9) << ",\"target_height_m\":" << fixed(p.target_height_m, 3)
              << ",\"slant_range_m\":" << fixed(p.slant_range_m, 3) << ",\"depression_deg\":" << fixed(p.depression_deg, 6);
    if (p.centre.ok()) {
      std::cout << ",\"centre_lat_deg\":" << centre(p.centre.lat_deg, 9) << ",\"centre_lon_deg\":"
                << centre(p.centre.lon_deg, 9) << ",\"centre_error_m\":" << fixed(p.centre_error_m, 4);
    }
    std::cout << ",\"detail\":\"" << p.detail << "\"}\n";
  } else {
    std::cout << kHeader << "\n"
              << statusName(p.status) << "," << angle(p.pod.pan_deg) << "," << angle(p.pod.tilt_deg) << ","
              << fixed(o.focal_mm, 3) << "," << fixed(o.lat_deg, 9) << "," << fixed(o.lon_deg, 9) << ","
              << fixed(p.target_height_m, 3) << "," << fixed(p.slant_range_m, 3) << "," << fixed(p.depression_deg, 6)
              << "," << centre(p.centre.lat_deg, 9) << "," << centre(p.centre.lon_deg, 9) << ","
              << (p.centre.ok() ? fixed(p.centre_error_m, 4) : "") << "," << p.detail << "\n";
  }
  if (!p.ok()) std::cerr << "seageo point: " << statusName(p.status) << ": " << p.detail << "\n";
  return p.ok() ? kExitOk : kExitFailure;
}

}  // namespace

Runner addPointCommand(CLI::App& app) {
  auto o = std::make_shared<PointOptions>();
  CLI::App* cmd = app.add_subcommand(
      "point", "Pan and tilt that put a position (lat, lon[, height]) at the image centre, for an INS pose");
  addConfigOption(cmd, o->configs);
  cmd->add_option("--ins-lat-deg", o->ins.lat_deg, "Platform latitude (deg)")->required();
  cmd->add_option("--ins-lon-deg", o->ins.lon_deg, "Platform longitude (deg)")->required();
  cmd->add_option("--ins-height-m", o->ins.height_m, "Platform height (m, per ins.height_reference)")->required();
  cmd->add_option("--heading-deg", o->ins.heading_deg, "INS heading (deg, clockwise from north)")->required();
  cmd->add_option("--pitch-deg", o->ins.pitch_deg, "INS pitch (deg, nose up)")->required();
  cmd->add_option("--roll-deg", o->ins.roll_deg, "INS roll (deg, right wing down)")->required();
  cmd->add_option("--focal-mm", o->focal_mm, "Lens focal length (mm)")->required();
  cmd->add_option("--lat-deg", o->lat_deg, "Position to look at: latitude (deg)")->required();
  cmd->add_option("--lon-deg", o->lon_deg, "Position to look at: longitude (deg)")->required();
  cmd->add_option_function<double>(
      "--height-m", [o](double v) { o->height_m = v; },
      "Its ellipsoidal height (m); default: the configured sea surface there");
  cmd->add_flag("--json", o->json, "One JSON object instead of CSV");
  return [o] { return runPoint(*o); };
}

}  // namespace sea_target_geolocation::cli
