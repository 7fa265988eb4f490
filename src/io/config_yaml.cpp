#include "sea_target_geolocation/io/config_yaml.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>
#include <map>
#include <regex>
#include <utility>
#include <vector>

#include "sea_target_geolocation/io/strict_yaml.h"

namespace sea_target_geolocation {

namespace {

using strict_yaml::Where;

/// One key of the configuration: how it is read into a Config and written from one.
/// The one table of keys below serves the loader and configToYaml alike.
struct Key {
  const char* section;
  const char* name;
  std::function<void(Config&, const YAML::Node&, const Where&)> read;
  /// Emits "name: value" (or nothing, for an optional value that is unset).
  std::function<void(const Config&, YAML::Emitter&)> write;
};

/// A key read by @p parse into the field @p at names (at(c) is a reference into c) and
/// written as it is.
template <typename At, typename Parse>
Key field(const char* section, const char* name, At at, Parse parse) {
  return {section, name, [at, parse](Config& c, const YAML::Node& n, const Where& w) { at(c) = parse(n, w); },
          [at, name](const Config& c, YAML::Emitter& e) { e << YAML::Key << name << YAML::Value << at(c); }};
}

/// A key whose value is one of @p names (written by name).
template <typename T, typename At>
Key named(const char* section, const char* name, At at, std::vector<std::pair<const char*, T>> names) {
  return {section, name,
          [at, names](Config& c, const YAML::Node& n, const Where& w) {
            std::string list;
            const std::string value = strict_yaml::text(n, w);
            for (const auto& [text, v] : names) {
              if (value == text) {
                at(c) = v;
                return;
              }
              list += (list.empty() ? "" : "|") + std::string(text);
            }
            strict_yaml::fail(w, "must be one of " + list + ", got '" + value + "'");
          },
          [at, names, name](const Config& c, YAML::Emitter& e) {
            for (const auto& [text, v] : names) {
              if (at(c) == v) e << YAML::Key << name << YAML::Value << text;
            }
          }};
}

void writeList(YAML::Emitter& e, const char* name, const double* values, std::size_t n) {
  e << YAML::Key << name << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (std::size_t i = 0; i < n; ++i) e << values[i];
  e << YAML::EndSeq;
}

/// A list of N numbers, each checked by @p check (a message, or null).
template <std::size_t N, typename At, typename Check>
Key list(const char* section, const char* name, At at, Check check) {
  return {section, name,
          [at, check](Config& c, const YAML::Node& n, const Where& w) {
            const auto v = strict_yaml::numbers<N>(n, w);
            for (double x : v) {
              if (const char* why = check(x)) strict_yaml::fail(w, why);
            }
            at(c) = v;
          },
          [at, name](const Config& c, YAML::Emitter& e) {
            const auto& v = at(c);
            if constexpr (std::is_same_v<std::decay_t<decltype(v)>, std::array<double, N>>) {
              writeList(e, name, v.data(), N);
            } else if (v) {  // an optional list
              writeList(e, name, v->data(), N);
            }
          }};
}

double anyNumber(const YAML::Node& n, const Where& w) { return strict_yaml::number(n, w); }
double positive(const YAML::Node& n, const Where& w) { return strict_yaml::positive(n, w); }
double nonNegative(const YAML::Node& n, const Where& w) { return strict_yaml::nonNegative(n, w); }
bool boolean(const YAML::Node& n, const Where& w) { return strict_yaml::boolean(n, w); }
std::string modelName(const YAML::Node& n, const Where& w) {
  std::string model = strict_yaml::text(n, w);
  if (model.empty()) strict_yaml::fail(w, "must not be empty");
  // A dataset's file name: a stray carriage return or space (which YAML keeps inside a
  // plain scalar) would name no file, and would not survive being written back.
  for (const char c : model) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) {
      strict_yaml::fail(w, "a geoid dataset name is letters, digits, '-', '_' and '.'");
    }
  }
  return model;
}
auto wholeIn(long long lo, long long hi) {
  return [lo, hi](const YAML::Node& n, const Where& w) { return static_cast<int>(strict_yaml::whole(n, w, lo, hi)); };
}
const char* noCheck(double) { return nullptr; }

#define SEAGEO_AT(member) [](auto& c) -> auto& { return c.member; }

/// filter: (attitude_filter.h).
void addFilterKeys(std::vector<Key>& k) {
  k.push_back(field("filter", "enabled", SEAGEO_AT(filter.enabled), boolean));
  k.push_back(named<FilterModel>(
      "filter", "model", SEAGEO_AT(filter.model),
      {{"random_walk", FilterModel::RandomWalk}, {"constant_rate", FilterModel::ConstantRate}}));
  k.push_back(field("filter", "adaptive", SEAGEO_AT(filter.adaptive), boolean));
  k.push_back(field("filter", "adapt_process", SEAGEO_AT(filter.adapt_process), boolean));
  k.push_back(field("filter", "window", SEAGEO_AT(filter.window), wholeIn(2, 1000)));
  k.push_back(field("filter", "initial_sigma_deg", SEAGEO_AT(filter.initial_sigma_deg), positive));
  k.push_back(field("filter", "measurement_sigma_deg", SEAGEO_AT(filter.measurement_sigma_deg), positive));
  k.push_back(field("filter", "process_sigma_deg", SEAGEO_AT(filter.process_sigma_deg), positive));
  k.push_back(field("filter", "min_sigma_deg", SEAGEO_AT(filter.min_sigma_deg), positive));
  k.push_back(field("filter", "max_sigma_deg", SEAGEO_AT(filter.max_sigma_deg), positive));
  k.push_back(field("filter", "reset_gap_s", SEAGEO_AT(filter.reset_gap_s), positive));
}

/// sigmas: the inputs of the first-order uncertainty (uncertainty.h).
void addSigmaKeys(std::vector<Key>& k) {
  k.push_back(field("sigmas", "ins_horizontal_m", SEAGEO_AT(sigmas.ins_horizontal_m), nonNegative));
  k.push_back(field("sigmas", "ins_horizontal_ppm", SEAGEO_AT(sigmas.ins_horizontal_ppm), nonNegative));
  k.push_back(field("sigmas", "ins_height_m", SEAGEO_AT(sigmas.ins_height_m), nonNegative));
  k.push_back(field("sigmas", "ins_height_ppm", SEAGEO_AT(sigmas.ins_height_ppm), nonNegative));
  k.push_back(field("sigmas", "rtk_baseline_m", SEAGEO_AT(sigmas.rtk_baseline_m), nonNegative));
  k.push_back(field("sigmas", "heading_deg", SEAGEO_AT(sigmas.heading_deg), nonNegative));
  k.push_back(field("sigmas", "pitch_deg", SEAGEO_AT(sigmas.pitch_deg), nonNegative));
  k.push_back(field("sigmas", "roll_deg", SEAGEO_AT(sigmas.roll_deg), nonNegative));
  k.push_back(field("sigmas", "pan_deg", SEAGEO_AT(sigmas.pan_deg), nonNegative));
  k.push_back(field("sigmas", "tilt_deg", SEAGEO_AT(sigmas.tilt_deg), nonNegative));
  k.push_back(field("sigmas", "gimbal_roll_deg", SEAGEO_AT(sigmas.gimbal_roll_deg), nonNegative));
  k.push_back(field("sigmas", "pixel_px", SEAGEO_AT(sigmas.pixel_px), nonNegative));
  k.push_back(field("sigmas", "focal_mm", SEAGEO_AT(sigmas.focal_mm), nonNegative));
  k.push_back(field("sigmas", "surface_m", SEAGEO_AT(sigmas.surface_m), nonNegative));
  k.push_back(field("sigmas", "install_deg", SEAGEO_AT(sigmas.install_deg), nonNegative));
  k.push_back(field("sigmas", "refraction_k", SEAGEO_AT(sigmas.refraction_k), [](const YAML::Node& n, const Where& w) {
    const double s = anyNumber(n, w);
    if (!(s >= 0.0 && s <= 2.0)) strict_yaml::fail(w, "must be in [0, 2] (k itself is in [-2, 2])");
    return s;
  }));
  k.push_back(field("sigmas", "range_m", SEAGEO_AT(sigmas.range_m), nonNegative));
}

/// tracking: (target_tracker.h).
void addTrackingKeys(std::vector<Key>& k) {
  k.push_back(field("tracking", "enabled", SEAGEO_AT(tracking.enabled), boolean));
  k.push_back(named<Association>("tracking", "association", SEAGEO_AT(tracking.association),
                                 {{"position", Association::Position}, {"detector_id", Association::DetectorId}}));
  k.push_back(field("tracking", "velocity_walk_mps_per_sqrt_s", SEAGEO_AT(tracking.velocity_walk_mps_per_sqrt_s), nonNegative));
  k.push_back(field("tracking", "initial_speed_sigma_mps", SEAGEO_AT(tracking.initial_speed_sigma_mps), positive));
  k.push_back(field("tracking", "gate_probability", SEAGEO_AT(tracking.gate_probability),
                    [](const YAML::Node& n, const Where& w) {
                      const double p = anyNumber(n, w);
                      if (!(p > 0.5 && p < 1.0)) strict_yaml::fail(w, "must be in (0.5, 1)");
                      return p;
                    }));
  k.push_back(field("tracking", "restart_after_outliers", SEAGEO_AT(tracking.restart_after_outliers), wholeIn(1, 100000)));
  k.push_back(field("tracking", "delete_after_s", SEAGEO_AT(tracking.delete_after_s), positive));
  k.push_back(field("tracking", "confirm_hits", SEAGEO_AT(tracking.confirm_hits), wholeIn(1, 1000)));
  k.push_back(field("tracking", "confirm_window", SEAGEO_AT(tracking.confirm_window), wholeIn(1, 100000)));
  k.push_back(field("tracking", "clutter_per_image", SEAGEO_AT(tracking.clutter_per_image), nonNegative));
  k.push_back(field("tracking", "max_detections_per_image", SEAGEO_AT(tracking.max_detections_per_image),
                    wholeIn(1, 100000)));
  k.push_back(field("tracking", "max_sigma_m", SEAGEO_AT(tracking.max_sigma_m), positive));
  k.push_back(field("tracking", "output_interval_s", SEAGEO_AT(tracking.output_interval_s), nonNegative));
  k.push_back(field("tracking", "reorder_s", SEAGEO_AT(tracking.reorder_s), nonNegative));
  k.push_back(field("tracking", "health_window_s", SEAGEO_AT(tracking.health_window_s), positive));
  k.push_back(field("tracking", "health_nis_limit", SEAGEO_AT(tracking.health_nis_limit),
                    [](const YAML::Node& n, const Where& w) {
                      const double limit = anyNumber(n, w);
                      if (!(limit > 2.0 && limit < 1e6)) strict_yaml::fail(w, "must be above 2 (the mean NIS expected)");
                      return limit;
                    }));
  k.push_back(field("tracking", "correlated_ins", SEAGEO_AT(tracking.correlated_ins), boolean));
  k.push_back(field("tracking", "correlated_pod", SEAGEO_AT(tracking.correlated_pod), boolean));
}

/// What --klv applies on top of ST 0601's conventions (a producer's boresight, latencies).
void addKlvKeys(std::vector<Key>& k) {
  k.push_back(field("klv", "heading_deg", SEAGEO_AT(klv.heading_deg), anyNumber));
  k.push_back(field("klv", "pitch_deg", SEAGEO_AT(klv.pitch_deg), anyNumber));
  k.push_back(field("klv", "roll_deg", SEAGEO_AT(klv.roll_deg), anyNumber));
  k.push_back(field("klv", "ins_offset_s", SEAGEO_AT(klv.ins_offset_s), anyNumber));
  k.push_back(field("klv", "pod_offset_s", SEAGEO_AT(klv.pod_offset_s), anyNumber));
}

/// cot: who we are on a TAK map. Ids and types go into XML attributes and CoT's own
/// patterns, so they are checked here, not escaped later.
void addCotKeys(std::vector<Key>& k) {
  auto identifier = [](const YAML::Node& n, const Where& w) {
    std::string id = strict_yaml::text(n, w);
    const bool ok = !id.empty() && id.size() <= 64 && std::all_of(id.begin(), id.end(), [](unsigned char c) {
      return std::isalnum(c) || c == '-' || c == '_' || c == '.';
    });
    if (!ok) strict_yaml::fail(w, "must be 1-64 letters, digits, '-', '_' or '.'");
    return id;
  };
  auto cotType = [](const YAML::Node& n, const Where& w) {
    std::string type = strict_yaml::text(n, w);
    static const std::regex pattern("[A-Za-z0-9_]+(-[A-Za-z0-9_]+)*");
    if (type.size() > 64 || !std::regex_match(type, pattern)) strict_yaml::fail(w, "must be a CoT type such as a-u-S");
    return type;
  };
  k.push_back(field("cot", "platform_uid", SEAGEO_AT(cot.platform_uid), identifier));
  k.push_back(field("cot", "callsign", SEAGEO_AT(cot.callsign), identifier));
  k.push_back(field("cot", "target_type", SEAGEO_AT(cot.target_type), cotType));
  k.push_back(field("cot", "platform_type", SEAGEO_AT(cot.platform_type), cotType));
  k.push_back(field("cot", "min_interval_s", SEAGEO_AT(cot.min_interval_s), positive));
}

/// coverage: the area searched.
void addCoverageKeys(std::vector<Key>& k) {
  k.push_back(field("coverage", "enabled", SEAGEO_AT(coverage.enabled), boolean));
  // A band of ground range: 0 <= near < far, and no farther than a horizon could be (1000 km).
  k.push_back(list<2>("coverage", "detect_range_m", SEAGEO_AT(coverage.detect_range_m),
                      [](double x) { return x >= 0 && x <= 1e6 ? nullptr : "ranges must be in [0, 1e6] m"; }));
  // A footprint more often than 100 a second is no finer (images come at 30 Hz) and an
  // hour would sweep without end; an interval under a second or over a day says nothing.
  auto within = [](double lo, double hi, const char* why) {
    return [lo, hi, why](const YAML::Node& n, const Where& w) {
      const double x = anyNumber(n, w);
      if (!(x >= lo && x <= hi)) strict_yaml::fail(w, why);
      return x;
    };
  };
  k.push_back(field("coverage", "sample_s", SEAGEO_AT(coverage.sample_s), within(0.01, 3600.0, "must be in [0.01, 3600] s")));
  k.push_back(field("coverage", "interval_s", SEAGEO_AT(coverage.interval_s),
                    within(1.0, 86400.0, "must be in [1, 86400] s")));
}

/// The camera: image size, pixels, principal point, distortion, the lens's zoom range.
void addCameraKeys(std::vector<Key>& k) {
  k.push_back(field("camera", "width", SEAGEO_AT(camera.width_px), wholeIn(1, 100000)));
  k.push_back(field("camera", "height", SEAGEO_AT(camera.height_px), wholeIn(1, 100000)));
  // Imaging sensors have pixels of 1–30 µm: a pitch over 0.1 mm is micrometres written as mm.
  k.push_back(list<2>("camera", "pixel_pitch_mm", SEAGEO_AT(camera.pixel_pitch_mm), [](double x) {
    return x > 0 && x <= 0.1 ? nullptr : "pixel pitch must be in (0, 0.1] mm (a sensor's pixels are 1-30 um: micrometres given?)";
  }));
  // Written as the principal point in use: (W/2, H/2) unless configured.
  k.push_back({"camera", "principal_point_px",
               [](Config& c, const YAML::Node& n, const Where& w) { c.camera.principal_point_px = strict_yaml::numbers<2>(n, w); },
               [](const Config& c, YAML::Emitter& e) {
                 const double v[] = {c.camera.principalU(), c.camera.principalV()};
                 writeList(e, "principal_point_px", v, 2);
               }});
  k.push_back(list<5>("camera", "distortion", SEAGEO_AT(camera.distortion), noCheck));
  k.push_back(list<2>("camera", "focal_range_mm", SEAGEO_AT(camera.focal_range_mm),
                      [](double x) { return x > 0 ? nullptr : "focal lengths must be > 0 mm"; }));
}

const std::vector<Key>& keys() {
  static const std::vector<Key> table = [] {
    std::vector<Key> k;
    addCameraKeys(k);
    k.push_back(named<double>("pod", "pan_positive", SEAGEO_AT(pod.pan), {{"ccw", 1.0}, {"cw", -1.0}}));
    k.push_back(named<double>("pod", "tilt_positive", SEAGEO_AT(pod.tilt), {{"up", 1.0}, {"down", -1.0}}));
    k.push_back(named<double>("pod", "roll_positive", SEAGEO_AT(pod.roll), {{"cw", 1.0}, {"ccw", -1.0}}));
    k.push_back(field("install", "heading_deg", SEAGEO_AT(install.heading_deg), anyNumber));
    k.push_back(field("install", "pitch_deg", SEAGEO_AT(install.pitch_deg), anyNumber));
    k.push_back(field("install", "roll_deg", SEAGEO_AT(install.roll_deg), anyNumber));
    k.push_back(list<3>("install", "sigma_deg", SEAGEO_AT(install.sigma_deg),
                        [](double x) { return x >= 0 ? nullptr : "sigmas must be >= 0"; }));
    k.push_back(field("surface", "model", SEAGEO_AT(surface.model), modelName));
    k.push_back(field("surface", "offset_m", SEAGEO_AT(surface.offset_m), anyNumber));
    // Measured k over the sea spans about -1 (strong sub-refraction) to beyond 1 (ducts):
    // a value outside [-2, 2] is a typing error, not an atmosphere.
    k.push_back(field("atmosphere", "refraction_k", SEAGEO_AT(atmosphere.refraction_k),
                      [](const YAML::Node& n, const Where& w) {
                        const double k = anyNumber(n, w);
                        if (!(k >= -2.0 && k <= 2.0)) strict_yaml::fail(w, "must be in [-2, 2] (standard air: 0.13)");
                        return k;
                      }));
    k.push_back(named<HeightReference>(
        "ins", "height_reference", SEAGEO_AT(ins_height_reference),
        {{"ellipsoid", HeightReference::Ellipsoid}, {"msl", HeightReference::Msl}}));
    k.push_back(field("ins", "geoid", SEAGEO_AT(ins_geoid), [](const YAML::Node& n, const Where& w) {
      std::string geoid = modelName(n, w);
      if (geoid == "ellipsoid") strict_yaml::fail(w, "an MSL height needs a geoid (egm96 or a GeographicLib geoid name)");
      return geoid;
    }));
    k.push_back(named<MatchMode>(
        "time_matching", "mode", SEAGEO_AT(time_matching.mode),
        {{"interpolate", MatchMode::Interpolate}, {"nearest", MatchMode::Nearest}}));
    k.push_back(field("time_matching", "max_gap_s", SEAGEO_AT(time_matching.max_gap_s), positive));
    k.push_back(field("time_matching", "nearest_window_s", SEAGEO_AT(time_matching.nearest_window_s), positive));
    k.push_back(field("time_matching", "ins_offset_s", SEAGEO_AT(time_matching.ins_offset_s), anyNumber));
    k.push_back(field("time_matching", "pod_offset_s", SEAGEO_AT(time_matching.pod_offset_s), anyNumber));
    addKlvKeys(k);
    addFilterKeys(k);
    addSigmaKeys(k);
    addTrackingKeys(k);
    addCotKeys(k);
    addCoverageKeys(k);
    return k;
  }();
  return table;
}

#undef SEAGEO_AT

}  // namespace

namespace strict_yaml {

void applyConfigNode(Config& c, const YAML::Node& root, const std::string& origin) {
  std::map<std::string, Handlers> sections;
  for (const Key& key : keys()) {
    sections[key.section][key.name] = [&c, &key](const YAML::Node& n, const Where& w) {
      key.read(c, n, w);
      c.key_origins[w.key] = w.origin + ":" + std::to_string(w.line + 1);
    };
  }
  Handlers top;
  for (const auto& [name, handlers] : sections) {
    top[name] = [handlers = handlers](const YAML::Node& n, const Where& w) { walk(n, w, handlers); };
  }
  // Written by `seageo calibrate` (and `--from-flight`): information for people (σ,
  // correlations, residuals), not read by the locator; a mapping when given.
  auto information = [](const YAML::Node& n, const Where& w) {
    if (!n.IsMap()) strict_yaml::fail(w, "must be a mapping (written by seageo calibrate)");
  };
  top["calibration"] = information;
  top["flight_calibration"] = information;
  if (!root.IsMap()) throw ConfigError(origin + ": expected a mapping at the top level");
  walk(root, Where{origin, "", root.Mark().line}, top);
}

}  // namespace strict_yaml

void applyConfigText(Config& config, const std::string& yaml_text, const std::string& origin) {
  const YAML::Node root = strict_yaml::loadDocument(yaml_text, origin);
  if (root.IsNull()) {
    throw ConfigError(origin + ": the configuration is empty (no key is set in it): give the keys to set, or leave "
                               "the file out for the defaults");
  }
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
  out << YAML::BeginMap;
  const char* open = nullptr;  // the section being written
  for (const Key& key : keys()) {
    if (!open || std::string(open) != key.section) {
      if (open) out << YAML::EndMap;
      out << YAML::Key << key.section << YAML::Value << YAML::BeginMap;
      open = key.section;
    }
    key.write(c, out);
  }
  out << YAML::EndMap << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

Config loadConfig(const std::vector<std::string>& paths) {
  Config config;
  for (const auto& path : paths) applyConfigFile(config, path);
  checkPhysical(config);
  return config;
}

std::string calibrationYaml(const CalibrationResult& r, std::size_t points_given) {
  YAML::Emitter y;
  y.SetDoublePrecision(15);
  y << YAML::Comment("Written by seageo calibrate. Apply with --config base.yaml --config this.yaml.");
  y << YAML::BeginMap;
  y << YAML::Key << "install" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "heading_deg" << YAML::Value << r.heading_deg;
  y << YAML::Key << "pitch_deg" << YAML::Value << r.pitch_deg;
  y << YAML::Key << "roll_deg" << YAML::Value << r.roll_deg;
  y << YAML::Key << "sigma_deg" << YAML::Value << YAML::Flow << YAML::BeginSeq << r.sigma_deg[0] << r.sigma_deg[1]
    << r.sigma_deg[2] << YAML::EndSeq;
  y << YAML::EndMap;
  y << YAML::Key << "calibration" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "points" << YAML::Value << points_given;
  y << YAML::Key << "used" << YAML::Value << r.used;
  y << YAML::Key << "quaternion_body_from_pod_wxyz" << YAML::Value << YAML::Flow << YAML::BeginSeq
    << r.body_from_pod.w() << r.body_from_pod.x() << r.body_from_pod.y() << r.body_from_pod.z() << YAML::EndSeq;
  y << YAML::Key << "closed_form_start_deg" << YAML::Value << YAML::Flow << YAML::BeginSeq << r.wahba_heading_deg
    << r.wahba_pitch_deg << r.wahba_roll_deg << YAML::EndSeq;
  y << YAML::Key << "rms_deg" << YAML::Value << r.rms_deg;
  y << YAML::Key << "rms_m" << YAML::Value << r.rms_m;
  y << YAML::Key << "leave_one_out_rms_deg" << YAML::Value << r.leave_one_out_rms_deg;
  y << YAML::Key << "leave_one_out_rms_m" << YAML::Value << r.leave_one_out_rms_m;
  y << YAML::Key << "residual_sigma_deg" << YAML::Value << YAML::Flow << YAML::BeginSeq << r.sigma_horizontal_deg
    << r.sigma_vertical_deg << YAML::EndSeq;
  y << YAML::Key << "rejected" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const auto& p : r.points) {
    if (p.outlier) y << p.id;
  }
  y << YAML::EndSeq;
  y << YAML::Key << "warnings" << YAML::Value << YAML::BeginSeq;
  for (const auto& w : r.warnings) y << w;
  y << YAML::EndSeq;
  // Every point's residual for a survey-sized set; for long logs only the outliers.
  const bool all = r.points.size() <= 1000;
  y << YAML::Key << (all ? "residuals" : "outlier_residuals") << YAML::Value << YAML::BeginSeq;
  for (const auto& p : r.points) {
    if (!all && !p.outlier) continue;
    y << YAML::Flow << YAML::BeginMap << YAML::Key << "id" << YAML::Value << p.id << YAML::Key << "deg" << YAML::Value
      << p.residual_deg << YAML::Key << "m" << YAML::Value << p.residual_m << YAML::Key << "range_m" << YAML::Value
      << p.range_m << YAML::Key << "leave_one_out_deg" << YAML::Value << p.leave_one_out_deg << YAML::Key << "outlier"
      << YAML::Value << p.outlier << YAML::EndMap;
  }
  y << YAML::EndSeq;
  y << YAML::EndMap;
  y << YAML::EndMap;
  return std::string(y.c_str()) + "\n";
}

namespace {

/// `key: value` of the terms in [from, to) that @p c determined.
void determinedTerms(YAML::Emitter& y, const FlightCalibration& c, int from, int to, const char* const* keys) {
  for (int k = from; k < to; ++k) {
    if (c.determined[k]) y << YAML::Key << keys[k - from] << YAML::Value << c.value[k];
  }
}

bool anyOf(const FlightCalibration& c, int from, int to) {
  for (int k = from; k < to; ++k) {
    if (c.determined[k]) return true;
  }
  return false;
}

/// The block for people: each term's estimate, σ, whether written, why not; the
/// correlations; the counts.
void flightInformation(YAML::Emitter& y, const FlightCalibration& c) {
  y << YAML::Key << "flight_calibration" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "terms" << YAML::Value << YAML::BeginMap;
  for (int k = 0; k < kFlightTerms; ++k) {
    y << YAML::Key << flightTermName(k) << YAML::Value << YAML::BeginMap;
    y << YAML::Key << "value" << YAML::Value << c.value[k] << YAML::Key << "configured" << YAML::Value << c.start[k];
    y << YAML::Key << "sigma" << YAML::Value << c.sigma[k] << YAML::Key << "determined" << YAML::Value << c.determined[k];
    if (!c.determined[k]) y << YAML::Key << "why_not" << YAML::Value << c.why_not[k];
    y << YAML::EndMap;
  }
  y << YAML::EndMap;
  y << YAML::Key << "correlation" << YAML::Value << YAML::BeginSeq;
  for (int k = 0; k < kFlightTerms; ++k) {
    y << YAML::Flow << YAML::BeginSeq;
    for (int l = 0; l < kFlightTerms; ++l) y << c.correlation(k, l);
    y << YAML::EndSeq;
  }
  y << YAML::EndSeq;
  y << YAML::Key << "information_condition" << YAML::Value << c.information_max / std::max(c.information_min, 1e-300);
  y << YAML::Key << "detections" << YAML::Value << c.detections << YAML::Key << "used" << YAML::Value << c.detections_used;
  y << YAML::Key << "outliers" << YAML::Value << c.outliers << YAML::Key << "during_abrupt_motion" << YAML::Value
    << c.during_abrupt_motion;
  y << YAML::Key << "targets" << YAML::Value << c.targets.size() << YAML::Key << "normalised_rms" << YAML::Value
    << c.normalised_rms;
  y << YAML::EndMap;
}

}  // namespace

std::string flightCalibrationYaml(const FlightCalibration& c, bool klv) {
  static const char* const kInstall[] = {"heading_deg", "pitch_deg", "roll_deg"};
  static const char* const kOffsets[] = {"ins_offset_s", "pod_offset_s"};
  YAML::Emitter y;
  y.SetDoublePrecision(15);
  y << YAML::Comment("Written by seageo calibrate --from-flight. Apply with --config base.yaml --config this.yaml.");
  y << YAML::BeginMap;
  const bool all_angles = c.determined[kTermInstallHeading] && c.determined[kTermInstallPitch] && c.determined[kTermInstallRoll];
  if (klv && (anyOf(c, 0, kFlightTerms))) {
    y << YAML::Key << "klv" << YAML::Value << YAML::BeginMap;
    determinedTerms(y, c, kTermInstallHeading, kFlightTerms, kInstall);
    determinedTerms(y, c, kTermInsOffset, kTermInstallHeading, kOffsets);
    y << YAML::EndMap;
  }
  if ((!klv && anyOf(c, kTermInstallHeading, kFlightTerms)) || all_angles) {
    y << YAML::Key << "install" << YAML::Value << YAML::BeginMap;
    if (!klv) determinedTerms(y, c, kTermInstallHeading, kFlightTerms, kInstall);
    if (all_angles) {
      y << YAML::Key << "sigma_deg" << YAML::Value << YAML::Flow << YAML::BeginSeq << c.sigma[kTermInstallHeading]
        << c.sigma[kTermInstallPitch] << c.sigma[kTermInstallRoll] << YAML::EndSeq;
    }
    y << YAML::EndMap;
  }
  if (!klv && anyOf(c, kTermInsOffset, kTermInstallHeading)) {
    y << YAML::Key << "time_matching" << YAML::Value << YAML::BeginMap;
    determinedTerms(y, c, kTermInsOffset, kTermInstallHeading, kOffsets);
    y << YAML::EndMap;
  }
  flightInformation(y, c);
  y << YAML::EndMap;
  return std::string(y.c_str()) + "\n";
}

}  // namespace sea_target_geolocation
