#include "sea_target_geolocation/config.h"

#include <yaml-cpp/yaml.h>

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

namespace {

/// Where a value comes from, for messages: "file:line: key 'a.b'".
struct Where {
  const std::string& origin;
  std::string key;
  int line;
  std::string str() const {
    std::ostringstream out;
    out << origin;
    if (line >= 0) out << ":" << line + 1;
    out << ": key '" << key << "'";
    return out.str();
  }
};

[[noreturn]] void fail(const Where& where, const std::string& what) {
  throw ConfigError(where.str() + ": " + what);
}

double readDouble(const YAML::Node& node, const Where& where) {
  if (!node.IsScalar()) fail(where, "expected a number");
  double value = 0.0;
  try {
    value = node.as<double>();
  } catch (const YAML::Exception&) {
    fail(where, "expected a number, got '" + node.Scalar() + "'");
  }
  if (!std::isfinite(value)) fail(where, "must be finite");
  return value;
}

double readNonNegative(const YAML::Node& node, const Where& where) {
  const double value = readDouble(node, where);
  if (value < 0.0) fail(where, "must be >= 0");
  return value;
}

double readPositive(const YAML::Node& node, const Where& where) {
  const double value = readDouble(node, where);
  if (value <= 0.0) fail(where, "must be > 0");
  return value;
}

/// A whole number in [lo, hi] (checked before any conversion to int).
int readWhole(const YAML::Node& node, const Where& where, int lo, int hi) {
  const double value = readDouble(node, where);
  if (value != std::floor(value) || value < lo || value > hi) {
    fail(where, "must be a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return static_cast<int>(value);
}

std::string readString(const YAML::Node& node, const Where& where) {
  if (!node.IsScalar()) fail(where, "expected a string");
  return node.Scalar();
}

std::string readChoice(const YAML::Node& node, const Where& where,
                       std::initializer_list<const char*> choices) {
  const std::string value = readString(node, where);
  std::string list;
  for (const char* choice : choices) {
    if (value == choice) return value;
    list += list.empty() ? "" : "|";
    list += choice;
  }
  fail(where, "must be one of " + list + ", got '" + value + "'");
}

bool readBool(const YAML::Node& node, const Where& where) {
  if (!node.IsScalar()) fail(where, "expected true or false");
  try {
    return node.as<bool>();
  } catch (const YAML::Exception&) {
    fail(where, "expected true or false, got '" + node.Scalar() + "'");
  }
}

template <std::size_t N>
std::array<double, N> readArray(const YAML::Node& node, const Where& where) {
  if (!node.IsSequence() || node.size() != N) {
    fail(where, "expected a list of " + std::to_string(N) + " numbers");
  }
  std::array<double, N> out{};
  for (std::size_t i = 0; i < N; ++i) {
    out[i] = readDouble(node[i], Where{where.origin, where.key + "[" + std::to_string(i) + "]",
                                       node[i].Mark().line});
  }
  return out;
}

using KeyHandler = std::function<void(const YAML::Node&, const Where&)>;

/// Walks a mapping and dispatches each key; an unknown key is an error naming it.
void walkSection(const YAML::Node& section, const std::string& prefix, const std::string& origin,
                 const std::map<std::string, KeyHandler>& handlers) {
  const Where here{origin, prefix, section.Mark().line};
  if (section.IsNull()) return;
  if (!section.IsMap()) fail(here, "expected a mapping");
  for (const auto& item : section) {
    const std::string key = item.first.as<std::string>();
    const std::string full = prefix.empty() ? key : prefix + "." + key;
    const Where where{origin, full, item.first.Mark().line};
    const auto handler = handlers.find(key);
    if (handler == handlers.end()) {
      std::string known;
      for (const auto& entry : handlers) known += (known.empty() ? "" : ", ") + entry.first;
      fail(where, "unknown key (known here: " + known + ")");
    }
    handler->second(item.second, where);
  }
}

void applyRoot(Config& c, const YAML::Node& root, const std::string& origin) {
  auto section = [&origin](const std::string& name, std::map<std::string, KeyHandler> handlers) {
    return [name, handlers, &origin](const YAML::Node& node, const Where&) {
      walkSection(node, name, origin, handlers);
    };
  };

  std::map<std::string, KeyHandler> top;
  top["camera"] = section("camera", {
      {"width", [&](auto& n, auto& w) { c.camera.width_px = readWhole(n, w, 1, 100000); }},
      {"height", [&](auto& n, auto& w) { c.camera.height_px = readWhole(n, w, 1, 100000); }},
      {"pixel_pitch_mm", [&](auto& n, auto& w) {
         auto v = readArray<2>(n, w);
         if (v[0] <= 0 || v[1] <= 0) fail(w, "pixel pitch must be > 0");
         c.camera.pixel_pitch_mm = v;
       }},
      {"principal_point_px", [&](auto& n, auto& w) { c.camera.principal_point_px = readArray<2>(n, w); }},
      {"distortion", [&](auto& n, auto& w) { c.camera.distortion = readArray<5>(n, w); }},
  });
  top["pod"] = section("pod", {
      {"pan_positive", [&](auto& n, auto& w) { c.pod.pan = readChoice(n, w, {"ccw", "cw"}) == "ccw" ? 1.0 : -1.0; }},
      {"tilt_positive", [&](auto& n, auto& w) { c.pod.tilt = readChoice(n, w, {"up", "down"}) == "up" ? 1.0 : -1.0; }},
  });
  top["install"] = section("install", {
      {"heading_deg", [&](auto& n, auto& w) { c.install.heading_deg = readDouble(n, w); }},
      {"pitch_deg", [&](auto& n, auto& w) { c.install.pitch_deg = readDouble(n, w); }},
      {"roll_deg", [&](auto& n, auto& w) { c.install.roll_deg = readDouble(n, w); }},
      {"sigma_deg", [&](auto& n, auto& w) {
         auto v = readArray<3>(n, w);
         for (double s : v) if (s < 0) fail(w, "sigmas must be >= 0");
         c.install.sigma_deg = v;
       }},
  });
  top["surface"] = section("surface", {
      {"model", [&](auto& n, auto& w) {
         c.surface.model = readString(n, w);
         if (c.surface.model.empty()) fail(w, "must not be empty");
       }},
      {"offset_m", [&](auto& n, auto& w) { c.surface.offset_m = readDouble(n, w); }},
  });
  top["ins"] = section("ins", {
      {"height_reference", [&](auto& n, auto& w) {
         c.ins_height_reference = readChoice(n, w, {"ellipsoid", "msl"}) == "msl"
                                      ? HeightReference::Msl : HeightReference::Ellipsoid;
       }},
  });
  top["time_matching"] = section("time_matching", {
      {"mode", [&](auto& n, auto& w) { c.time_matching.mode = readChoice(n, w, {"interpolate", "nearest"}); }},
      {"max_gap_s", [&](auto& n, auto& w) { c.time_matching.max_gap_s = readPositive(n, w); }},
      {"nearest_window_s", [&](auto& n, auto& w) { c.time_matching.nearest_window_s = readPositive(n, w); }},
      {"ins_offset_s", [&](auto& n, auto& w) { c.time_matching.ins_offset_s = readDouble(n, w); }},
      {"pod_offset_s", [&](auto& n, auto& w) { c.time_matching.pod_offset_s = readDouble(n, w); }},
  });
  top["filter"] = section("filter", {
      {"enabled", [&](auto& n, auto& w) { c.filter.enabled = readBool(n, w); }},
      {"model", [&](auto& n, auto& w) { c.filter.model = readChoice(n, w, {"random_walk", "constant_rate"}); }},
      {"adaptive", [&](auto& n, auto& w) { c.filter.adaptive = readBool(n, w); }},
      {"adapt_process", [&](auto& n, auto& w) { c.filter.adapt_process = readBool(n, w); }},
      {"window", [&](auto& n, auto& w) { c.filter.window = readWhole(n, w, 2, 1000); }},
      {"initial_sigma_deg", [&](auto& n, auto& w) { c.filter.initial_sigma_deg = readPositive(n, w); }},
      {"measurement_sigma_deg", [&](auto& n, auto& w) { c.filter.measurement_sigma_deg = readPositive(n, w); }},
      {"process_sigma_deg", [&](auto& n, auto& w) { c.filter.process_sigma_deg = readPositive(n, w); }},
      {"min_sigma_deg", [&](auto& n, auto& w) { c.filter.min_sigma_deg = readPositive(n, w); }},
      {"max_sigma_deg", [&](auto& n, auto& w) { c.filter.max_sigma_deg = readPositive(n, w); }},
      {"reset_gap_s", [&](auto& n, auto& w) { c.filter.reset_gap_s = readPositive(n, w); }},
  });
  auto sigma = [&](double& field) {
    return [&field](const YAML::Node& n, const Where& w) { field = readNonNegative(n, w); };
  };
  SigmaConfig& s = c.sigmas;
  top["sigmas"] = section("sigmas", {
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

  walkSection(root, "", origin, top);
}

}  // namespace

void applyConfigText(Config& config, const std::string& yaml_text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin + ":" + std::to_string(e.mark.line + 1) + ": invalid YAML: " + e.msg);
  }
  if (root.IsNull()) return;  // an empty file changes nothing
  if (!root.IsMap()) throw ConfigError(origin + ": expected a mapping at the top level");
  Config updated = config;  // all or nothing: a failing file leaves config untouched
  try {
    applyRoot(updated, root, origin);
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  config = updated;
}

void applyConfigFile(Config& config, const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open configuration file");
  std::ostringstream text;
  text << in.rdbuf();
  applyConfigText(config, text.str(), path);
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
