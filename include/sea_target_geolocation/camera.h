/**
 * @file camera.h
 * @brief Pixel ↔ ray in the camera frame C (x right, y optical axis, z image-up),
 * SPEC §2.
 */
#pragma once

#include <Eigen/Core>
#include <optional>

#include "sea_target_geolocation/config.h"

namespace sea_target_geolocation {

/// Image-plane pixel: origin top-left, u right, v down.
struct Pixel {
  double u = 0.0;
  double v = 0.0;
};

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

  const CameraConfig& config() const { return config_; }

 private:
  CameraConfig config_;
  double cu_, cv_;
  bool distorted_;
};

}  // namespace sea_target_geolocation
