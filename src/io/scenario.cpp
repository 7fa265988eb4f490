#include "sea_target_geolocation/io/scenario.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <string>

#include "sea_target_geolocation/core/numbers.h"
#include "sea_target_geolocation/io/config_yaml.h"
#include "sea_target_geolocation/io/strict_yaml.h"

namespace sea_target_geolocation {

void setTable21Noise(Scenario& s) {
  s.heading.white_deg = 0.04;
  s.pitch.white_deg = 0.02;
  s.roll.white_deg = 0.02;
  s.pan.white_deg = 0.02;
  s.tilt.white_deg = 0.02;
}

namespace {

using namespace strict_yaml;

/// Largest streams a scenario may ask for (memory: ~60 bytes a sample).
constexpr double kMaxSamples = 20e6;

/// What a scenario asks that the simulator cannot do in bounded memory.
void checkLimits(const Scenario& s, const std::string& path) {
  const double images = s.duration_s * s.image_hz;
  const struct {
    const char* what;
    double count;
  } streams[] = {{"INS samples", s.duration_s * s.ins_hz},
                 {"pod samples", s.duration_s * s.pod_hz},
                 {"detections (images × targets)", images * static_cast<double>(s.targets.size())}};
  for (const auto& stream : streams) {
    if (stream.count > kMaxSamples) {
      throw ConfigError(path + ": the scenario asks for " + std::to_string(static_cast<long long>(stream.count)) + " " +
                        stream.what + " (duration_s × rates): at most 20000000; simulate a shorter run or lower rates");
    }
  }
}

}  // namespace

namespace {

// Handlers of one scenario value: checked, then stored in @p field.
Handler num(double& field) {
  return [&field](const YAML::Node& n, const Where& w) { field = number(n, w); };
}
Handler aboveZero(double& field) {
  return [&field](const YAML::Node& n, const Where& w) { field = positive(n, w); };
}
Handler rate(double& field) {
  return [&field](const YAML::Node& n, const Where& w) {
    field = positive(n, w);
    if (field > 10000) fail(w, "must be at most 10000 Hz");
  };
}
Handler probability(double& field) {
  return [&field](const YAML::Node& n, const Where& w) {
    field = number(n, w);
    if (field < 0 || field > 1) fail(w, "must be in [0, 1]");
  };
}
Handler oneOf(std::string& field, std::initializer_list<const char*> options) {
  const std::vector<const char*> list(options);
  return [&field, list](const YAML::Node& n, const Where& w) {
    const std::string value = text(n, w);
    for (const char* option : list) {
      if (value == option) {
        field = value;
        return;
      }
    }
    fail(w, "unknown value '" + value + "'");
  };
}
Handler identifier(std::int64_t& field) {
  return [&field](const YAML::Node& n, const Where& w) { field = whole(n, w, -(1LL << 53), 1LL << 53); };
}
Handler section(Handlers handlers) {
  return [handlers](const YAML::Node& n, const Where& w) { walk(n, w, handlers); };
}
Handler angleNoise(AngleNoise& a) {
  return section({{"white_deg", num(a.white_deg)},
                  {"bias_deg", num(a.bias_deg)},
                  {"random_walk_deg_per_sqrt_s", num(a.random_walk_deg_per_sqrt_s)}});
}

Handler platformSection(Scenario& s) {
  return section({{"path", oneOf(s.path, {"hover", "orbit", "line"})},
                  {"height_m", aboveZero(s.height_m)},
                  {"speed_mps", num(s.speed_mps)},
                  {"radius_m", aboveZero(s.radius_m)},
                  {"course_deg", num(s.course_deg)},
                  {"wobble", section({{"heading_deg", num(s.wobble_heading_deg)},
                                      {"pitch_deg", num(s.wobble_pitch_deg)},
                                      {"roll_deg", num(s.wobble_roll_deg)},
                                      {"period_s", aboveZero(s.wobble_period_s)}})}});
}

Handler podSection(Scenario& s) {
  return section({{"mode", oneOf(s.pod_mode, {"track", "scan"})},
                  {"track_target", identifier(s.track_target)},
                  {"scan_rate_dps", aboveZero(s.scan_rate_dps)},
                  {"scan_half_width_deg", aboveZero(s.scan_half_width_deg)},
                  {"focal_mm", aboveZero(s.focal_mm)},
                  {"gimbal_roll_deg", num(s.gimbal_roll_deg)},
                  {"gimbal_roll_period_s", aboveZero(s.gimbal_roll_period_s)}});
}

Handler targetsList(Scenario& s) {
  return [&s](const YAML::Node& n, const Where& w) {
    if (!n.IsSequence() || n.size() == 0) fail(w, "expected a non-empty list");
    if (n.size() > 10000) fail(w, "at most 10000 targets");
    s.targets.clear();
    for (std::size_t i = 0; i < n.size(); ++i) {
      SimTarget t;
      t.id = static_cast<std::int64_t>(i + 1);
      walk(n[i], w.item(i, n[i]),
           {{"id", identifier(t.id)},
            {"north_m", num(t.north_m)},
            {"east_m", num(t.east_m)},
            {"velocity_north_mps", num(t.velocity_north_mps)},
            {"velocity_east_mps", num(t.velocity_east_mps)}});
      s.targets.push_back(t);
    }
  };
}

Handler noiseSection(Scenario& s) {
  return section({{"heading", angleNoise(s.heading)},
                  {"pitch", angleNoise(s.pitch)},
                  {"roll", angleNoise(s.roll)},
                  {"pan", angleNoise(s.pan)},
                  {"tilt", angleNoise(s.tilt)},
                  {"position_m", num(s.position_sigma_m)},
                  {"height_m", num(s.height_sigma_m)},
                  {"pixel_px", num(s.pixel_sigma_px)},
                  {"none", [&s](const YAML::Node& v, const Where& w) {
                     if (boolean(v, w)) {
                       s.heading = s.pitch = s.roll = s.pan = s.tilt = AngleNoise{};
                       s.position_sigma_m = s.height_sigma_m = s.pixel_sigma_px = 0.0;
                     }
                   }}});
}

/// Every key a scenario file may have, each storing into @p s.
Handlers scenarioKeys(Scenario& s, const std::string& path) {
  return {
      {"seed", [&s](const YAML::Node& n, const Where& w) { s.seed = static_cast<std::uint64_t>(whole(n, w, 0, 1LL << 53)); }},
      {"start_stamp", [&s](const YAML::Node& n, const Where& w) {
         const auto stamp = parseStamp(text(n, w));
         if (!stamp) fail(w, "not a time stamp");
         s.start_stamp = *stamp;
       }},
      {"duration_s", aboveZero(s.duration_s)},
      {"origin", section({{"lat_deg", num(s.origin_lat_deg)}, {"lon_deg", num(s.origin_lon_deg)}})},
      {"platform", platformSection(s)},
      {"pod", podSection(s)},
      {"targets", targetsList(s)},
      {"rates", section({{"ins_hz", rate(s.ins_hz)}, {"pod_hz", rate(s.pod_hz)}, {"image_hz", rate(s.image_hz)},
                         {"jitter_s", num(s.jitter_s)}})},
      {"noise", noiseSection(s)},
      {"install_misalignment_deg", [&s](const YAML::Node& n, const Where& w) { s.install_misalignment_deg = numbers<3>(n, w); }},
      {"draw_budgeted_errors", [&s](const YAML::Node& n, const Where& w) { s.draw_budgeted_errors = boolean(n, w); }},
      {"video", [&s](const YAML::Node& n, const Where& w) { s.video = boolean(n, w); }},
      {"latency_s", section({{"ins", num(s.ins_latency_s)},
                             {"pod", num(s.pod_latency_s)},
                             {"known", [&s](const YAML::Node& v, const Where& w) { s.latency_known = boolean(v, w); }}})},
      {"change", section({{"at_s", aboveZero(s.change.at_s)},
                          {"install_deg", [&s](const YAML::Node& n, const Where& w) { s.change.install_deg = numbers<3>(n, w); }},
                          {"latency_s", section({{"ins", [&s](const YAML::Node& n, const Where& w) { s.change.ins_latency_s = number(n, w); }},
                                                 {"pod", [&s](const YAML::Node& n, const Where& w) { s.change.pod_latency_s = number(n, w); }}})}})},
      {"dropouts", section({{"ins", probability(s.ins_dropout)}, {"pod", probability(s.pod_dropout)},
                            {"detection", probability(s.detection_dropout)}})},
      {"detector", section({{"ids", oneOf(s.detector.ids, {"persistent", "per_image", "recycled"})},
                            {"clutter_per_image", [&s](const YAML::Node& n, const Where& w) {
                               s.detector.clutter_per_image = number(n, w);
                               if (!(s.detector.clutter_per_image >= 0 && s.detector.clutter_per_image <= 1000)) {
                                 fail(w, "must be in [0, 1000] false alarms per image");
                               }
                             }},
                            {"p_detect", probability(s.detector.p_detect)}})},
      {"rangefinder", [&s](const YAML::Node& n, const Where& w) {
         s.rangefinder.enabled = true;
         walk(n, w, {{"sigma_m", [&s](const YAML::Node& v, const Where& wv) {
                        s.rangefinder.sigma_m = number(v, wv);
                        if (!(s.rangefinder.sigma_m >= 0 && s.rangefinder.sigma_m <= 1000)) fail(wv, "must be in [0, 1000] m");
                      }},
                      {"targets", oneOf(s.rangefinder.targets, {"tracked", "all"})}});
       }},
      {"atmosphere", section({{"refraction_k", [&s](const YAML::Node& n, const Where& w) {
                                s.refraction_k = number(n, w);
                                if (!(s.refraction_k >= -2.0 && s.refraction_k <= 2.0)) fail(w, "must be in [-2, 2] (standard air: 0.13)");
                              }}})},
      {"config", [&s, path](const YAML::Node& n, const Where& w) {
         if (!n.IsMap()) fail(w, "expected a mapping");
         applyConfigNode(s.config, n, path);
       }},
  };
}

}  // namespace

Scenario loadScenario(const std::string& path) {
  const YAML::Node root = strict_yaml::loadFile(path);
  Scenario s;
  setTable21Noise(s);
  if (root.IsNull()) throw ConfigError(path + ": the scenario is empty (no key is set in it)");
  if (!root.IsMap()) throw ConfigError(path + ": expected a mapping at the top level");
  walk(root, Where{path, "", root.Mark().line}, scenarioKeys(s, path));
  checkLimits(s, path);
  checkPhysical(s.config);
  return s;
}

}  // namespace sea_target_geolocation
