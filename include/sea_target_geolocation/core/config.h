/**
 * @file config.h
 * @brief The configuration: its schema, its defaults, and the values no camera can
 * have (the YAML files are io/config_yaml.h).
 */
#pragma once

#include <array>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>


namespace sea_target_geolocation {

/// A configuration that cannot be used: the message names the file and the key.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Sign of the pan, tilt and roll angles as reported by a pod (`pod.pan_positive`,
/// `pod.tilt_positive`, `pod.roll_positive`). +1 is the reference pod: pan
/// counter-clockwise seen from above, tilt up, roll clockwise about the optical axis
/// seen from behind the camera (MISB ST 0601's sensor relative roll).
struct GimbalSigns {
  double pan = +1.0;
  double tilt = +1.0;
  double roll = +1.0;
};

struct CameraConfig {
  int width_px = 640;
  int height_px = 512;
  std::array<double, 2> pixel_pitch_mm{0.015, 0.015};
  /// Unset means (width/2, height/2) exactly (docs/frames.md).
  std::optional<std::array<double, 2>> principal_point_px;
  /// OpenCV plumb-bob coefficients k1, k2, p1, p2, k3 (normalised image coordinates).
  std::array<double, 5> distortion{0, 0, 0, 0, 0};
  /// The lens's shortest and longest focal length, mm (its datasheet's zoom range): a pod
  /// focal length outside it is no focal length of this lens. Unset: any the image's
  /// field of view allows.
  std::optional<std::array<double, 2>> focal_range_mm;

  double principalU() const { return principal_point_px ? (*principal_point_px)[0] : width_px / 2.0; }
  double principalV() const { return principal_point_px ? (*principal_point_px)[1] : height_px / 2.0; }
  bool hasDistortion() const;
};

struct InstallConfig {
  double heading_deg = 180.0;
  double pitch_deg = 0.0;
  double roll_deg = 0.0;
  /// 1σ of heading, pitch, roll from a calibration; unset → sigmas.install_deg.
  std::optional<std::array<double, 3>> sigma_deg;
};

struct SurfaceConfig {
  /// `egm96` (the default: the sea is the geoid, docs/frames.md), `ellipsoid`, or a
  /// GeographicLib geoid dataset name such as `egm2008-1`.
  std::string model = "egm96";
  double offset_m = 0.0;
};

/// The air the line of sight crosses (docs/frames.md "Refraction").
struct AtmosphereConfig {
  /// Coefficient of refraction k: the line of sight is an arc of curvature k / 6 371 km
  /// (k times the Earth's), bending towards the Earth. 0.13 is the standard atmosphere;
  /// 0 is the straight ray. k >= 1 is a duct (the ray curves as fast as the sea or more).
  double refraction_k = 0.13;
};

/// What `--klv` applies on top of MISB ST 0601's conventions (installation identity, no
/// stream offsets): a producer's boresight error and latencies, as `seageo calibrate
/// --from-flight --klv` finds them.
struct KlvConfig {
  double heading_deg = 0.0, pitch_deg = 0.0, roll_deg = 0.0;  ///< the installation under --klv
  double ins_offset_s = 0.0, pod_offset_s = 0.0;              ///< the stream offsets under --klv
};

enum class HeightReference { Ellipsoid, Msl };

/// `interpolate` (docs/cli.md) or `nearest` (the seed's rule).
enum class MatchMode { Interpolate, Nearest };
const char* matchModeName(MatchMode mode);

struct TimeMatchingConfig {
  MatchMode mode = MatchMode::Interpolate;
  double max_gap_s = 0.1;          ///< longest bracket / extrapolation interpolated across
  double nearest_window_s = 0.017;  ///< `nearest`: farthest sample accepted (seed: 17 ms)
  double ins_offset_s = 0.0;
  double pod_offset_s = 0.0;
};

/// `random_walk` (the seed's) or `constant_rate` (angle and rate: no lag on a slew).
enum class FilterModel { RandomWalk, ConstantRate };
const char* filterModelName(FilterModel model);

/// The adaptive line-of-sight filter (docs/cli.md).
struct FilterConfig {
  bool enabled = false;
  FilterModel model = FilterModel::ConstantRate;
  bool adaptive = true;                  ///< Sage-Husa estimate of R (and of Q, below)
  /// Also adapt Q. R and Q from the same innovations are not both identifiable: with
  /// both adapted R̂ runs low (−36 % on a constant attitude) while the filter stays
  /// consistent (NIS ≈ 1); with Q fixed at a right value R̂ is unbiased.
  bool adapt_process = true;
  /// Innovations in the adaptive estimate. The seed used 5; with the adaptive Q of the
  /// constant-rate model that is too few (the estimate is noisy enough to diverge):
  /// 50 (1 s at 50 Hz) is the default.
  int window = 50;
  double initial_sigma_deg = 1.0;        ///< 1σ of the first state
  double measurement_sigma_deg = 0.05;   ///< initial R (√), and the value when not adaptive
  double process_sigma_deg = 0.5;        ///< initial Q: random walk °/√s, constant rate °/s/√s
  double min_sigma_deg = 0.001;          ///< bounds of the adaptive √R and √Q
  double max_sigma_deg = 5.0;
  double reset_gap_s = 1.0;              ///< restart after a gap this long
};

/// Per-target tracks on the sea (target_tracker.h): a constant-velocity filter on the
/// local tangent plane of each target, fed with every located detection.
/// How detections find their tracks (docs/tracking.md): by where they are on the sea
/// (the detector's ids play no part), or by the detector's ids (reliable ids only).
enum class Association { Position, DetectorId };
const char* associationName(Association association);

struct TrackingConfig {
  bool enabled = true;
  Association association = Association::Position;
  /// Process noise: the drift velocity's random walk, m/s per √s (leeway and current
  /// change; 0.01 lets the drift change by 0.1 m/s in 100 s).
  double velocity_walk_mps_per_sqrt_s = 0.01;
  double initial_speed_sigma_mps = 1.0;  ///< 1σ per axis of the drift before any is seen
  /// A detection whose innovation is outside this probability of its χ²₂ gate is an
  /// outlier: counted, not used.
  double gate_probability = 0.999;
  /// This many outliers in a row mean the target moved in a way the track does not
  /// follow (it turned, or the id was reassigned): the track starts again from there.
  int restart_after_outliers = 10;
  double delete_after_s = 120.0;         ///< a track silent this long is dropped
  /// Track life: a track is tentative until confirm_hits of its detections fall within
  /// confirm_window images (of the whole stream); one not confirmed within
  /// confirm_window images of its first detection is dropped. Only confirmed tracks
  /// are written or published (a detector that gives every detection a new id, clutter).
  int confirm_hits = 3;
  int confirm_window = 5;
  /// `position`: the false alarms the detector is expected to make per image (whitecaps,
  /// glint), uniform over the image: what a detection left without a track costs.
  double clutter_per_image = 0.5;
  /// `position`: at most this many detections of one image are associated (the first in
  /// input order); the rest are located but not tracked, and counted.
  int max_detections_per_image = 100;
  /// `position`: a track whose position 1σ (its larger axis, the averaged part) grows past
  /// this while it coasts without detections is dropped, and counted.
  double max_sigma_m = 500.0;
  double output_interval_s = 1.0;        ///< tracks.csv rows; 0 = one per detection
  /// Detections are tracked in time order: each waits until one this much newer (image
  /// time) has come (TimeOrderWindow). Older than what was tracked already: late, unused.
  double reorder_s = 0.5;
  /// The calibration's health check (calibration_health.h): the confirmed tracks' mean
  /// NIS over this window (image time) warns beyond health_nis_limit (2 expected).
  double health_window_s = 60.0;
  double health_nis_limit = 2.3;
  /// Error sources whose errors stay the same from frame to frame and across the
  /// targets of a frame, so averaging detections does not shrink them: INS position
  /// and attitude, pod pan/tilt. Installation, focal length and surface height always
  /// are; the pixel never is.
  bool correlated_ins = true;
  bool correlated_pod = false;
};

/// Cursor-on-Target out (docs/formats.md "tracks.cot.xml"): who we are on a TAK map.
struct CotConfig {
  /// This platform's id, unique among the platforms a TAK Server federates: the
  /// platform's event uid, and the prefix of its tracks' uids (`<platform_uid>.T<id>`).
  std::string platform_uid = "seageo";
  std::string callsign = "SEAGEO";       ///< shown beside the platform (its tracks: callsign T<id>)
  std::string target_type = "a-u-S";     ///< CoT type of a target: unknown, sea surface
  std::string platform_type = "a-f-A";   ///< of the platform: friendly air (a ship: a-f-S)
  /// At most one event per track (and for the platform) this often, s.
  double min_interval_s = 1.0;
};

/// The area searched (docs/formats.md "coverage.geojson"): the camera's footprint over
/// the flight, limited to the ground ranges at which a target can be detected.
struct CoverageConfig {
  bool enabled = true;
  /// Ground range from the platform's nadir within which the sea counts as searched, m:
  /// nearer is hidden below the platform, farther a target is too small to be seen
  /// (a person in the water in the reference IR camera: ~3 km).
  std::array<double, 2> detect_range_m{0.0, 3000.0};
  double sample_s = 0.5;     ///< a footprint this often (s of image time)
  double interval_s = 60.0;  ///< the area newly seen is given per interval (s)
};

/// Input standard deviations for the first-order propagation (docs/frames.md); the
/// defaults are the seed's Table 2.1.
struct SigmaConfig {
  double ins_horizontal_m = 0.02;    ///< per axis, plus ppm × rtk_baseline_m
  double ins_horizontal_ppm = 1.0;
  double ins_height_m = 0.10;
  double ins_height_ppm = 1.0;
  double rtk_baseline_m = 10000.0;   ///< RTK base-to-rover distance the ppm terms apply to
  double heading_deg = 0.04;
  double pitch_deg = 0.02;
  double roll_deg = 0.02;
  double pan_deg = 0.02;
  double tilt_deg = 0.02;
  /// Gimbal roll about the optical axis: 0 by default (a two-axis gimbal has none).
  double gimbal_roll_deg = 0.0;
  double pixel_px = 1.0;
  double focal_mm = 0.0;
  double surface_m = 0.5;            ///< geoid model + tide
  /// Of atmosphere.refraction_k: over the sea k moves with the air-sea temperature
  /// difference (common to a pass, like the installation).
  double refraction_k = 0.05;
  /// Of a detection's laser range (an eye-safe pod rangefinder's 1 m class).
  double range_m = 1.0;
  double install_deg = 0.1;          ///< used when install.sigma_deg is not given

  double insHorizontal() const { return ins_horizontal_m + 1e-6 * ins_horizontal_ppm * rtk_baseline_m; }
  double insHeight() const { return ins_height_m + 1e-6 * ins_height_ppm * rtk_baseline_m; }
};

/// The whole configuration (docs/formats.md). Default-constructed, it is the reference
/// hardware with every default of docs/formats.md.
struct Config {
  CameraConfig camera;
  GimbalSigns pod;
  InstallConfig install;
  SurfaceConfig surface;
  AtmosphereConfig atmosphere;
  HeightReference ins_height_reference = HeightReference::Ellipsoid;
  /// The geoid that converts `msl` INS heights, whatever the surface model (docs/frames.md).
  std::string ins_geoid = "egm96";
  TimeMatchingConfig time_matching;
  KlvConfig klv;
  FilterConfig filter;
  SigmaConfig sigmas;
  TrackingConfig tracking;
  CotConfig cot;
  CoverageConfig coverage;

  /// Where each key given in a file was set last ("camera.width" → "pod.yaml:3"), for
  /// messages about values that only fail together (checkPhysical).
  std::map<std::string, std::string> key_origins;

  /// Installation 1σ (heading, pitch, roll) in degrees as it will be used.
  std::array<double, 3> installSigmaDeg() const;
};

/**
 * @brief Refuses a configuration whose values cannot describe a real camera, whatever
 * the files that set them (a principal point and the image size may come from two
 * files): a principal point outside the image. Throws ConfigError naming the key and
 * where it was set. loadConfig() and the scenario loader call it on the final result.
 */
void checkPhysical(const Config& config);

}  // namespace sea_target_geolocation
