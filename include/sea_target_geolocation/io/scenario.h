/**
 * @file scenario.h
 * @brief A simulated flight as a scenario file describes it (docs/formats.md,
 * "Scenarios"): the platform's path, the pod, the targets, the sensors' rates and
 * errors, and the configuration to process the flight with; app/simulator.h flies it.
 */
#pragma once

#include <array>
#include <cmath>
#include <optional>
#include <cstdint>
#include <string>
#include <vector>

#include "sea_target_geolocation/core/config.h"

namespace sea_target_geolocation {

/// Error model of one angle: constant bias, white noise per sample, random walk.
struct AngleNoise {
  double white_deg = 0.0;
  double bias_deg = 0.0;
  double random_walk_deg_per_sqrt_s = 0.0;
};

struct SimTarget {
  std::int64_t id = 1;
  double north_m = 0.0;    ///< from the scenario origin at t = 0
  double east_m = 0.0;
  double velocity_north_mps = 0.0;
  double velocity_east_mps = 0.0;
};

struct Scenario {
  std::uint64_t seed = 1;
  double start_stamp = 1682942400.0;  ///< 2023-05-01 12:00:00 UTC
  double duration_s = 60.0;
  double origin_lat_deg = 38.86;
  double origin_lon_deg = 121.64;

  std::string path = "orbit";      ///< hover | orbit | line
  double height_m = 150.0;         ///< ellipsoidal height of the INS
  double speed_mps = 30.0;
  double radius_m = 2000.0;        ///< orbit radius around the origin
  double course_deg = 0.0;         ///< line: direction of travel; hover: heading
  double wobble_heading_deg = 0.5;
  double wobble_pitch_deg = 0.5;
  double wobble_roll_deg = 1.0;
  double wobble_period_s = 8.0;

  std::string pod_mode = "track";  ///< track | scan
  std::int64_t track_target = 1;
  double scan_rate_dps = 10.0;
  double scan_half_width_deg = 20.0;
  double focal_mm = 100.0;
  /// A three-axis gimbal (docs/frames.md): its roll about the optical axis, a sine of this
  /// amplitude and period (0: the two-axis pod of every bundled scenario).
  double gimbal_roll_deg = 0.0;
  double gimbal_roll_period_s = 20.0;

  std::vector<SimTarget> targets{SimTarget{}};

  double ins_hz = 50.0, pod_hz = 50.0, image_hz = 30.0;
  double jitter_s = 0.001;         ///< uniform ± on every sample time

  AngleNoise heading, pitch, roll, pan, tilt;
  double position_sigma_m = 0.02;
  double height_sigma_m = 0.10;
  double pixel_sigma_px = 1.0;
  std::array<double, 3> install_misalignment_deg{0, 0, 0};
  /// Draw once the errors the configuration budgets as common to a pass (installation,
  /// surface height, refraction: simulator.h BudgetedErrors), on top of the above.
  bool draw_budgeted_errors = false;
  /// flight.ts carries a synthetic IR video beside its KLV (simulator.h writeKlvFiles).
  bool video = false;
  double ins_latency_s = 0.0;      ///< INS stamps are late by this much
  double pod_latency_s = 0.0;
  /// Whether config.yaml compensates the latencies (time_matching offsets = −latency);
  /// false: it keeps the configuration's offsets, for flights to calibrate from.
  bool latency_known = true;
  /// What changes mid-flight (docs/cli.md, "Scenarios"): from at_s on, the pod sits
  /// install_deg further off (a remount), and the latencies are these when given.
  struct Change {
    double at_s = INFINITY;
    std::array<double, 3> install_deg{0, 0, 0};
    std::optional<double> ins_latency_s, pod_latency_s;
  } change;
  double ins_dropout = 0.0;        ///< probability a sample is lost
  double pod_dropout = 0.0;
  double detection_dropout = 0.0;

  /// The detector (docs/cli.md, "Scenarios"): which ids it gives, how often it sees a
  /// target in view, how many false alarms per image.
  struct Detector {
    /// persistent: each target's own id; per_image: 0 … n−1 in each image, in no order
    /// (most IR detectors); recycled: an id per stay in view, the smallest free one, so
    /// that an id comes back for another target (an image tracker).
    std::string ids = "persistent";
    double clutter_per_image = 0.0;  ///< false alarms per image (Poisson), uniform over the image
    double p_detect = 1.0;           ///< a target in view is detected (and not dropped) with this probability
  } detector;

  /// The air the simulated rays cross: the truth's coefficient of refraction (docs/cli.md
  /// "Scenarios"), 0.13 like the configuration's default; it may differ from the
  /// configuration's atmosphere.refraction_k, to test that key's uncertainty.
  double refraction_k = 0.13;

  /// A laser rangefinder on the pod (docs/cli.md "Scenarios"): each ranged detection
  /// carries the true distance along the line of sight plus Gaussian noise of sigma_m.
  struct Rangefinder {
    bool enabled = false;
    double sigma_m = 1.0;
    std::string targets = "tracked";  ///< tracked: the target the pod follows; all: every target
  } rangefinder;

  Config config;                   ///< camera, pod signs, nominal install, surface
};

/// Seed Table 2.1 noise on every angle (white), the default for scenario files.
void setTable21Noise(Scenario& scenario);

/// Reads a scenario YAML; unknown keys are errors naming the key (ConfigError).
Scenario loadScenario(const std::string& path);

}  // namespace sea_target_geolocation
