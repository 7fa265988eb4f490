/**
 * @file geolocator.h
 * @brief The locator: pixel → latitude, longitude, height with its uncertainty, by the
 * exact intersection of the line of sight with the sea surface (docs/frames.md).
 */
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <memory>
#include <optional>
#include <string>

#include "sea_target_geolocation/geometry/camera.h"
#include "sea_target_geolocation/core/config.h"
#include "sea_target_geolocation/geometry/rotations.h"
#include "sea_target_geolocation/geometry/geodesy.h"
#include "sea_target_geolocation/core/pose.h"
#include "sea_target_geolocation/core/status.h"
#include "sea_target_geolocation/geometry/surface.h"
#include "sea_target_geolocation/geometry/uncertainty.h"

namespace sea_target_geolocation {

/// `iesi`: exact intersection with the curved surface. `aop`: the seed's flat-earth
/// comparison method (intersection with a horizontal plane of the platform's ENU).
enum class Model { Iesi, Aop };

/// The longest laser range taken as one (pod rangefinders reach 20-40 km): a longer
/// one is a unit mistake (millimetres, decimetres), INVALID_INPUT.
constexpr double kMaxLaserRange_m = 100e3;

/// What locate() computes besides the position.
struct LocateOptions {
  LocateOptions(Model m = Model::Iesi) : model(m) {}  // NOLINT: a Model is a full set of options
  Model model;
  bool uncertainty = true;   ///< sigmas, correlation, CEP95
  bool ground_range = true;  ///< geodesic platform → target (the costliest part)
};

/// One detection with everything needed to locate it.
struct Observation {
  InsPose ins;
  PodAngles pod;
  Pixel pixel;
  /// Overrides the surface model (targets on land, surveyed points).
  std::optional<double> surface_height_m;
  /// A laser rangefinder's distance to the target along the line of sight, m.
  std::optional<double> range_m = std::nullopt;
};

struct Geolocation {
  Status status = Status::InvalidInput;
  /// Why a result is not OK (static text, never null).
  const char* detail = "";
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double height_m = 0.0;          ///< geodetic (ellipsoidal) height of the target
  double slant_range_m = 0.0;     ///< straight-line distance platform → target (the chord of a refracted ray)
  double ground_range_m = 0.0;    ///< geodesic distance platform → target
  double sigma_east_m = 0.0;
  double sigma_north_m = 0.0;
  double corr_east_north = 0.0;
  double cep95_m = 0.0;           ///< radius of the circle holding 95 % of the error
  /// The part of the east/north covariance that is the same from frame to frame
  /// (correlatedAcrossFrames: tracking.correlated_*): what averaging cannot shrink.
  Eigen::Matrix2d correlated_covariance = Eigen::Matrix2d::Zero();
  /// The sea the whole image would cover at this detection's scale: the ground area of
  /// its pixel (|det| of d(east, north)/d(u, v)) times the image's pixels, m². With the
  /// clutter expected per image it is the clutter's density here (docs/tracking.md).
  double image_area_m2 = 0.0;
  /// With a laser range: the geodetic height of the range's point above the surface
  /// there (the sea height the range implies against the configured surface: 0 when
  /// they agree), its 1σ, and whether they disagree beyond 3σ (said in detail).
  std::optional<double> range_sea_height_m;
  double range_sea_height_sigma_m = 0.0;
  bool range_disagrees = false;
  bool range_alone = false;  ///< located by the range alone (disagreeing, or no sea on the line of sight)
  /// The whole east/north covariance, m².
  Eigen::Matrix2d covariance() const;
  /// Unit pixel ray in the platform's ENU frame (set whenever the pose and pixel are valid).
  Eigen::Vector3d ray_enu = Eigen::Vector3d::Zero();
  Eigen::Vector3d ecef = Eigen::Vector3d::Zero();
  /// The ellipsoid normal at the target (ECEF, unit; the target's ENU up), when OK.
  Eigen::Vector3d up = Eigen::Vector3d::Zero();
  bool ok() const { return status == Status::Ok; }
  /// Direction of the pixel ray, clockwise from north, [0, 360).
  double rayHeadingDeg() const;
  /// Angle of the pixel ray above the platform's horizontal.
  double rayElevationDeg() const;
};

/**
 * @brief Everything about one INS pose + pod state that all the detections of an
 * image share: platform position, the rotation chain and its derivatives.
 */
struct PoseGeometry {
  Status status = Status::InvalidInput;
  const char* detail = "";
  double lat_deg = 0.0, lon_deg = 0.0, height_m = 0.0;  ///< ellipsoidal height
  double focal_mm = 0.0;
  Eigen::Vector3d ecef = Eigen::Vector3d::Zero();
  Eigen::Matrix3d ecef_from_enu = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d enu_from_camera = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d ecef_from_camera = Eigen::Matrix3d::Identity();
  /// For the nine angles of the chain (heading, pitch, roll, install heading, pitch,
  /// roll, pan, tilt, gimbal roll), the signed rotation axis of that angle in ECEF: a
  /// change δa turns every ray d of the image by δd = δa · (axis × d).
  std::array<Eigen::Vector3d, kChainAngles> rotation_axis_ecef;
  /// Surface height under the platform, the first guess of the intersection.
  double surface_height_nadir_m = 0.0;
  bool ok() const { return status == Status::Ok; }
};

/// Ray/surface intersection, exposed for tests and the calibration.
struct Intersection {
  bool hit = false;
  double range_m = 0.0;           ///< along the unit direction (arc length of a refracted ray)
  /// Unit direction of the ray where it meets the surface (ECEF): the direction it
  /// left along, unless refraction bent it.
  Eigen::Vector3d tangent = Eigen::Vector3d::Zero();
  Eigen::Vector3d ecef = Eigen::Vector3d::Zero();
  Eigen::Matrix3d ecef_from_enu = Eigen::Matrix3d::Identity();  ///< ENU basis at the point
  double lat_deg = 0.0, lon_deg = 0.0, height_m = 0.0;
  const char* detail = "";
};

class Geolocator {
 public:
  /// @p grids: those config.surface.model and ins.geoid name, loaded (io's
  /// loadGeoidGrids); a model other than the ellipsoid without its grid is a
  /// programming error (std::invalid_argument).
  Geolocator(const Config& config, const GeoidGrids& grids);

  /// Validates the pose and builds the per-image geometry.
  PoseGeometry prepare(const InsPose& ins, const PodAngles& pod) const;
  /// The same with the camera attitude given (the filtered line of sight) instead of
  /// the one the INS, installation and gimbal angles compose; the uncertainty keeps
  /// the raw chain's sensitivities.
  PoseGeometry prepare(const InsPose& ins, const PodAngles& pod, const Eigen::Matrix3d& enu_from_camera) const;

  /// Locates one pixel of a prepared pose; with @p range_m (a laser rangefinder's, m) the
  /// point of the line of sight at that range, fused with the surface's (docs/frames.md
  /// "Laser range"; the flat-earth model ignores it).
  Geolocation locate(const PoseGeometry& pose, const Pixel& pixel,
                     std::optional<double> surface_height_m = std::nullopt,
                     const LocateOptions& options = LocateOptions(),
                     std::optional<double> range_m = std::nullopt) const;

  /// prepare() + locate() for one observation.
  Geolocation locate(const Observation& observation, const LocateOptions& options = LocateOptions()) const;

  /**
   * @brief First point in front of the platform at @p ecef on the line of sight leaving
   * along the unit direction @p direction_ecef (straight, or the arc of
   * atmosphere.refraction_k: refraction.h) whose geodetic height equals the surface
   * height (the surface model at that point, or @p fixed_height_m). Exact to 10 µm in
   * height.
   */
  Intersection intersect(const Eigen::Vector3d& ecef, const Eigen::Vector3d& direction_ecef,
                         std::optional<double> fixed_height_m) const;
  /// The same from a prepared pose, reusing its geodetic position (one Reverse less).
  Intersection intersect(const PoseGeometry& pose, const Eigen::Vector3d& direction_ecef,
                         std::optional<double> fixed_height_m) const;
  /// The flat-earth baseline (`--model aop`): the plane z = h_s − h_platform of the
  /// platform's ENU frame, nothing past the real horizon.
  Intersection intersectFlat(const PoseGeometry& pose, const Eigen::Vector3d& ray_enu,
                             const Eigen::Vector3d& direction_ecef, std::optional<double> surface_height_m) const;

  /**
   * @brief The inverse of locate(): the pixel at which a point (ECEF) appears for this
   * pose (along the refracted line of sight that reaches it), or nothing when it is
   * behind the camera. Used by the simulator, the calibration and the round-trip tests.
   */
  std::optional<Pixel> project(const PoseGeometry& pose, const Eigen::Vector3d& point_ecef) const;
  /// The unit direction (platform ENU) in which the line of sight leaves the platform to
  /// reach @p enu (the point in the platform's ENU): the chord when there is no refraction.
  Eigen::Vector3d departureEnu(const Eigen::Vector3d& enu) const;

  /// Unit line of sight of a pixel in the platform's ENU frame.
  Eigen::Vector3d lineOfSightEnu(const PoseGeometry& pose, const Pixel& pixel) const;

  /// The first-order sensitivity of the located position to every input (docs/frames.md),
  /// or nothing when the observation is not located.
  std::optional<PositionJacobian> positionJacobian(const Observation& observation) const;

  /// Standard deviations of the uncertainty inputs, in metres and radians.
  const std::array<double, kUncertaintyInputCount>& inputSigmas() const { return sigmas_; }

  const Config& config() const { return config_; }
  const CameraModel& camera() const { return camera_; }
  const SurfaceModel& surface() const { return surface_; }
  const InsHeightModel& insHeights() const { return ins_heights_; }
  const GeoidGrids& grids() const { return grids_; }

 private:
  /// Height above the surface and its rate along the ray at the start of the ray.
  struct RayStart {
    double height_above_surface_m;
    double slope;
    double surface_height_m;
    GeodeticFrame frame;  ///< at the ray's start (the platform): the first sample's near frame
  };
  Intersection intersectFrom(const Eigen::Vector3d& ecef, const Eigen::Vector3d& direction_ecef,
                             std::optional<double> fixed_height_m, const RayStart& start) const;
  /// The surface is the bare ellipsoid (h_s = 0 everywhere): crossings in closed form.
  bool bareEllipsoid(std::optional<double> fixed_height_m) const;
  /// The same along a refracted line of sight (atmosphere.refraction_k ≠ 0).
  Intersection intersectArc(const Eigen::Vector3d& ecef, const Eigen::Vector3d& direction_ecef,
                            std::optional<double> fixed_height_m, const RayStart& start) const;
  PositionJacobian jacobianAt(const PoseGeometry& pose, const Pixel& pixel, const Eigen::Vector3d& ray_camera,
                              const Intersection& hit) const;
  PositionJacobian jacobianOnArc(const PoseGeometry& pose, const Pixel& pixel, const Eigen::Vector3d& ray_camera,
                                 const Intersection& hit) const;
  /// How every input moves the point at arc length @p s of the pixel's line of sight
  /// (ECEF, metres per unit of input; the surface height's column zero).
  ArcMotion arcMotion(const PoseGeometry& pose, const Pixel& pixel, const Eigen::Vector3d& ray_camera, double s) const;
  /// @p on_arc: @p hit is on the refracted line of sight (not the straight or flat one).
  void propagate(const PoseGeometry& pose, const Pixel& pixel, const Eigen::Vector3d& ray_camera,
                 const Intersection& hit, bool on_arc, Geolocation& out) const;
  /// Sigmas, correlation, CEP95, the correlated part and the image's area from @p jacobian.
  void setUncertainty(const PositionJacobian& jacobian, Geolocation& out) const;
  /// The located point of a detection with a laser range (ranging.cpp): @p hit is the
  /// surface's (hit or not), @p out its result so far (the pixel checked).
  void locateWithRange(const PoseGeometry& pose, const Pixel& pixel, const Eigen::Vector3d& ray_camera,
                       const Intersection& hit, double range_m, std::optional<double> surface_height_m,
                       const LocateOptions& options, Geolocation& out) const;

  Config config_;
  GeoidGrids grids_;
  CameraModel camera_;
  SurfaceModel surface_;
  InsHeightModel ins_heights_;
  double refraction_k_;  ///< atmosphere.refraction_k: 0 is the straight ray
  std::array<double, kUncertaintyInputCount> sigmas_{};
  std::array<bool, kUncertaintyInputCount> correlated_{};  ///< correlatedAcrossFrames, from the config
};

}  // namespace sea_target_geolocation
