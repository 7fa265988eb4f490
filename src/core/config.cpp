#include "sea_target_geolocation/config.h"

#include <yaml-cpp/yaml.h>

#include "strict_yaml.h"

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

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

namespace strict_yaml {

void applyConfigNode(Config& c, const YAML::Node& root, const std::string& origin) {
  auto section = [](std::map<std::string, Handler> handlers) {
    return [handlers](const YAML::Node& node, const Where& where) { walk(node, where, handlers); };
  };
  Handlers top;
  top["camera"] = section({
      {"width", [&](auto& n, auto& w) { c.camera.width_px = static_cast<int>(whole(n, w, 1, 100000)); }},
      {"height", [&](auto& n, auto& w) { c.camera.height_px = static_cast<int>(whole(n, w, 1, 100000)); }},
      {"pixel_pitch_mm", [&](auto& n, auto& w) {
         auto v = numbers<2>(n, w);
         if (v[0] <= 0 || v[1] <= 0) fail(w, "pixel pitch must be > 0");
         c.camera.pixel_pitch_mm = v;
       }},
      {"principal_point_px", [&](auto& n, auto& w) { c.camera.principal_point_px = numbers<2>(n, w); }},
      {"distortion", [&](auto& n, auto& w) { c.camera.distortion = numbers<5>(n, w); }},
  });
  top["pod"] = section({
      {"pan_positive", [&](auto& n, auto& w) { c.pod.pan = choice(n, w, {"ccw", "cw"}) == "ccw" ? 1.0 : -1.0; }},
      {"tilt_positive", [&](auto& n, auto& w) { c.pod.tilt = choice(n, w, {"up", "down"}) == "up" ? 1.0 : -1.0; }},
  });
  top["install"] = section({
      {"heading_deg", [&](auto& n, auto& w) { c.install.heading_deg = number(n, w); }},
      {"pitch_deg", [&](auto& n, auto& w) { c.install.pitch_deg = number(n, w); }},
      {"roll_deg", [&](auto& n, auto& w) { c.install.roll_deg = number(n, w); }},
      {"sigma_deg", [&](auto& n, auto& w) {
         auto v = numbers<3>(n, w);
         for (double s : v) if (s < 0) fail(w, "sigmas must be >= 0");
         c.install.sigma_deg = v;
       }},
  });
  auto model_name = [](const YAML::Node& n, const Where& w) {
    std::string model = text(n, w);
    if (model.empty()) fail(w, "must not be empty");
    return model;
  };
  top["surface"] = section({
      {"model", [&](auto& n, auto& w) { c.surface.model = model_name(n, w); }},
      {"offset_m", [&](auto& n, auto& w) { c.surface.offset_m = number(n, w); }},
  });
  top["ins"] = section({
      {"height_reference", [&](auto& n, auto& w) {
         c.ins_height_reference = choice(n, w, {"ellipsoid", "msl"}) == "msl" ? HeightReference::Msl
                                                                              : HeightReference::Ellipsoid;
       }},
      {"geoid", [&](auto& n, auto& w) {
         c.ins_geoid = model_name(n, w);
         if (c.ins_geoid == "ellipsoid") fail(w, "an MSL height needs a geoid (egm96 or a GeographicLib geoid name)");
       }},
  });
  top["time_matching"] = section({
      {"mode", [&](auto& n, auto& w) { c.time_matching.mode = choice(n, w, {"interpolate", "nearest"}); }},
      {"max_gap_s", [&](auto& n, auto& w) { c.time_matching.max_gap_s = positive(n, w); }},
      {"nearest_window_s", [&](auto& n, auto& w) { c.time_matching.nearest_window_s = positive(n, w); }},
      {"ins_offset_s", [&](auto& n, auto& w) { c.time_matching.ins_offset_s = number(n, w); }},
      {"pod_offset_s", [&](auto& n, auto& w) { c.time_matching.pod_offset_s = number(n, w); }},
  });
  top["filter"] = section({
      {"enabled", [&](auto& n, auto& w) { c.filter.enabled = boolean(n, w); }},
      {"model", [&](auto& n, auto& w) { c.filter.model = choice(n, w, {"random_walk", "constant_rate"}); }},
      {"adaptive", [&](auto& n, auto& w) { c.filter.adaptive = boolean(n, w); }},
      {"adapt_process", [&](auto& n, auto& w) { c.filter.adapt_process = boolean(n, w); }},
      {"window", [&](auto& n, auto& w) { c.filter.window = static_cast<int>(whole(n, w, 2, 1000)); }},
      {"initial_sigma_deg", [&](auto& n, auto& w) { c.filter.initial_sigma_deg = positive(n, w); }},
      {"measurement_sigma_deg", [&](auto& n, auto& w) { c.filter.measurement_sigma_deg = positive(n, w); }},
      {"process_sigma_deg", [&](auto& n, auto& w) { c.filter.process_sigma_deg = positive(n, w); }},
      {"min_sigma_deg", [&](auto& n, auto& w) { c.filter.min_sigma_deg = positive(n, w); }},
      {"max_sigma_deg", [&](auto& n, auto& w) { c.filter.max_sigma_deg = positive(n, w); }},
      {"reset_gap_s", [&](auto& n, auto& w) { c.filter.reset_gap_s = positive(n, w); }},
  });
  auto sigma = [](double& field) {
    return [&field](const YAML::Node& n, const Where& w) { field = nonNegative(n, w); };
  };
  SigmaConfig& s = c.sigmas;
  top["sigmas"] = section({
      {"ins_horizontal_m", sigma(s.ins_horizontal_m)}, {"ins_horizontal_ppm", sigma(s.ins_horizontal_ppm)},
      {"ins_height_m", sigma(s.ins_height_m)},         {"ins_height_ppm", sigma(s.ins_height_ppm)},
      {"rtk_baseline_m", sigma(s.rtk_baseline_m)},     {"heading_deg", sigma(s.heading_deg)},
      {"pitch_deg", sigma(s.pitch_deg)},               {"roll_deg", sigma(s.roll_deg)},
      {"pan_deg", sigma(s.pan_deg)},                   {"tilt_deg", sigma(s.tilt_deg)},
      {"pixel_px", sigma(s.pixel_px)},                 {"focal_mm", sigma(s.focal_mm)},
      {"surface_m", sigma(s.surface_m)},               {"install_deg", sigma(s.install_deg)},
  });
  // Written by `seageo calibrate`; information for people, not read by the locator.
  top["calibration"] = [](const YAML::Node&, const Where&) {};

  if (!root.IsMap()) throw ConfigError(origin + ": expected a mapping at the top level");
  walk(root, Where{origin, "", root.Mark().line}, top);
}

}  // namespace strict_yaml

void applyConfigText(Config& config, const std::string& yaml_text, const std::string& origin) {
  const YAML::Node root = strict_yaml::loadDocument(yaml_text, origin);
  if (root.IsNull()) return;  // an empty file changes nothing
  Config updated = config;  // all or nothing: a failing file leaves config untouched
  try {
    strict_yaml::applyConfigNode(updated, root, origin);
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  config = updated;
}

void applyConfigFile(Config& config, const std::string& path) {
  std::string text;
  strict_yaml::loadFile(path, &text);  // (cannot open: ConfigError)
  applyConfigText(config, text, path);
}

std::string configToYaml(const Config& c) {
  YAML::Emitter out;
  out.SetDoublePrecision(12);
  auto pair = [&out](const char* key, const auto& value) { out << YAML::Key << key << YAML::Value << value; };
  auto list = [&out](const char* key, const auto& values) {
    out << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (double v : values) out << v;
    out << YAML::EndSeq;
  };
  out << YAML::BeginMap;
  out << YAML::Key << "camera" << YAML::Value << YAML::BeginMap;
  pair("width", c.camera.width_px);
  pair("height", c.camera.height_px);
  list("pixel_pitch_mm", c.camera.pixel_pitch_mm);
  list("principal_point_px", std::array<double, 2>{c.camera.principalU(), c.camera.principalV()});
  list("distortion", c.camera.distortion);
  out << YAML::EndMap;
  out << YAML::Key << "pod" << YAML::Value << YAML::BeginMap;
  pair("pan_positive", c.pod.pan > 0 ? "ccw" : "cw");
  pair("tilt_positive", c.pod.tilt > 0 ? "up" : "down");
  out << YAML::EndMap;
  out << YAML::Key << "install" << YAML::Value << YAML::BeginMap;
  pair("heading_deg", c.install.heading_deg);
  pair("pitch_deg", c.install.pitch_deg);
  pair("roll_deg", c.install.roll_deg);
  if (c.install.sigma_deg) list("sigma_deg", *c.install.sigma_deg);
  out << YAML::EndMap;
  out << YAML::Key << "surface" << YAML::Value << YAML::BeginMap;
  pair("model", c.surface.model);
  pair("offset_m", c.surface.offset_m);
  out << YAML::EndMap;
  out << YAML::Key << "ins" << YAML::Value << YAML::BeginMap;
  pair("height_reference", c.ins_height_reference == HeightReference::Msl ? "msl" : "ellipsoid");
  pair("geoid", c.ins_geoid);
  out << YAML::EndMap;
  out << YAML::Key << "time_matching" << YAML::Value << YAML::BeginMap;
  pair("mode", c.time_matching.mode);
  pair("max_gap_s", c.time_matching.max_gap_s);
  pair("nearest_window_s", c.time_matching.nearest_window_s);
  pair("ins_offset_s", c.time_matching.ins_offset_s);
  pair("pod_offset_s", c.time_matching.pod_offset_s);
  out << YAML::EndMap;
  out << YAML::Key << "filter" << YAML::Value << YAML::BeginMap;
  pair("enabled", c.filter.enabled);
  pair("model", c.filter.model);
  pair("adaptive", c.filter.adaptive);
  pair("adapt_process", c.filter.adapt_process);
  pair("window", c.filter.window);
  pair("initial_sigma_deg", c.filter.initial_sigma_deg);
  pair("measurement_sigma_deg", c.filter.measurement_sigma_deg);
  pair("process_sigma_deg", c.filter.process_sigma_deg);
  pair("min_sigma_deg", c.filter.min_sigma_deg);
  pair("max_sigma_deg", c.filter.max_sigma_deg);
  pair("reset_gap_s", c.filter.reset_gap_s);
  out << YAML::EndMap;
  const SigmaConfig& s = c.sigmas;
  out << YAML::Key << "sigmas" << YAML::Value << YAML::BeginMap;
  pair("ins_horizontal_m", s.ins_horizontal_m);
  pair("ins_horizontal_ppm", s.ins_horizontal_ppm);
  pair("ins_height_m", s.ins_height_m);
  pair("ins_height_ppm", s.ins_height_ppm);
  pair("rtk_baseline_m", s.rtk_baseline_m);
  pair("heading_deg", s.heading_deg);
  pair("pitch_deg", s.pitch_deg);
  pair("roll_deg", s.roll_deg);
  pair("pan_deg", s.pan_deg);
  pair("tilt_deg", s.tilt_deg);
  pair("pixel_px", s.pixel_px);
  pair("focal_mm", s.focal_mm);
  pair("surface_m", s.surface_m);
  pair("install_deg", s.install_deg);
  out << YAML::EndMap;
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

Config loadConfig(const std::vector<std::string>& paths) {
  Config config;
  for (const auto& path : paths) applyConfigFile(config, path);
  return config;
}

}  // namespace sea_target_geolocation
