/**
 * @file camera.h
 * @brief Pixel ↔ ray in the camera frame C (x right, y optical axis, z image-up),
 * docs/frames.md.
 */
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>

#include "sea_target_geolocation/core/config.h"
#include "sea_target_geolocation/core/pose.h"

namespace sea_target_geolocation {

class CameraModel {
 public:
  explicit CameraModel(const CameraConfig& config);

  /// True when (u, v) lies on the sensor: 0 ≤ u ≤ width, 0 ≤ v ≤ height.
  bool contains(const Pixel& pixel) const;

  /**
   * @brief The ray of a pixel in C, `(x, f, −y)` in millimetres with
   * x = (u − c_u)·d_x, y = (v − c_v)·d_y after removing lens distortion (OpenCV
   * plumb-bob, coefficients in normalised coordinates for this focal length).
   * Not normalised: its y component is the focal length.
   */
  Eigen::Vector3d rayFromPixel(const Pixel& pixel, double focal_mm) const;

  /// d ray / d(u, v, f) as columns, for the uncertainty propagation.
  Eigen::Matrix3d rayJacobian(const Pixel& pixel, double focal_mm) const;

  /// The pixel a direction in C images to (with distortion applied), or nothing when
  /// the direction points behind the image plane.
  std::optional<Pixel> pixelFromRay(const Eigen::Vector3d& ray_camera, double focal_mm) const;

  /// Widest field of view a focal length may give across the image (from the principal
  /// point to the farther edge, both sides): wider is no lens but a unit mistake.
  static constexpr double kMaxFieldOfViewDeg = 170.0;
  /// Why @p focal_mm cannot be this camera's focal length (static text), or null: its
  /// horizontal field of view would exceed kMaxFieldOfViewDeg (a focal length in metres),
  /// or it lies outside the configured lens's range (CameraConfig::focal_range_mm; by
  /// more than 1 %, a zoom encoder's rounding).
  const char* focalProblem(double focal_mm) const;
  /// The shortest focal length focalProblem() accepts, mm.
  double minimumFocalMm() const { return min_focal_mm_; }

  const CameraConfig& config() const { return config_; }
  /// Pixels on the sensor, width × height.
  double pixelCount() const { return static_cast<double>(config_.width_px) * config_.height_px; }

 private:
  CameraConfig config_;
  double cu_, cv_;
  bool distorted_;
  double min_focal_mm_;
};

/// A calibrated pinhole camera as OpenCV and sensor_msgs/CameraInfo give it: the image
/// size, the matrix K's fx, fy, cx, cy (pixels) and plumb-bob coefficients k1 k2 p1 p2 k3.
struct Intrinsics {
  int width_px = 0;
  int height_px = 0;
  double fx_px = 0.0, fy_px = 0.0, cx_px = 0.0, cy_px = 0.0;
  std::array<double, 5> distortion{0, 0, 0, 0, 0};
};

/**
 * @brief The camera of @p k in this package's terms: its size, principal point and
 * distortion; pixel pitch @p pitch_x_mm across and pitch_x·fx/fy down (so that K's
 * aspect ratio holds); and, in @p focal_mm, the focal length K implies, fx·pitch_x —
 * what the pod's focal length is then replaced by (the calibration is the better
 * measurement). Throws ConfigError when @p k is not a camera (a size or focal length
 * not positive, a principal point off the image, a value not finite).
 */
CameraConfig cameraFromIntrinsics(const Intrinsics& k, double pitch_x_mm, double& focal_mm);

}  // namespace sea_target_geolocation
