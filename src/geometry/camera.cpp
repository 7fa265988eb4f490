#include "sea_target_geolocation/geometry/camera.h"

#include <opencv2/calib3d.hpp>

#include <algorithm>
#include <cmath>

#include <vector>

namespace sea_target_geolocation {

CameraModel::CameraModel(const CameraConfig& config)
    : config_(config),
      cu_(config.principalU()),
      cv_(config.principalV()),
      distorted_(config.hasDistortion()),
      min_focal_mm_(std::max(cu_, config.width_px - cu_) * config.pixel_pitch_mm[0] /
                    std::tan(kMaxFieldOfViewDeg / 2.0 * M_PI / 180.0)) {}

const char* CameraModel::focalProblem(double focal_mm) const {
  if (!(focal_mm >= min_focal_mm_)) {
    return "focal length too short for this camera: a field of view over 170 degrees (a focal length in metres?)";
  }
  const auto& range = config_.focal_range_mm;
  if (range && !(focal_mm >= 0.99 * (*range)[0] && focal_mm <= 1.01 * (*range)[1])) {
    return "focal length outside the lens's range (camera.focal_range_mm): centimetres, a zoom factor or a field of "
           "view for millimetres?";
  }
  return nullptr;
}

bool CameraModel::contains(const Pixel& p) const {
  return p.u >= 0.0 && p.u <= config_.width_px && p.v >= 0.0 && p.v <= config_.height_px;
}

namespace {
cv::Matx33d intrinsics(double fx_px, double fy_px, double cu, double cv) {
  return cv::Matx33d(fx_px, 0, cu, 0, fy_px, cv, 0, 0, 1);
}
}  // namespace

Eigen::Vector3d CameraModel::rayFromPixel(const Pixel& p, double focal_mm) const {
  const double dx = config_.pixel_pitch_mm[0];
  const double dy = config_.pixel_pitch_mm[1];
  if (!distorted_) {
    return Eigen::Vector3d((p.u - cu_) * dx, focal_mm, -(p.v - cv_) * dy);
  }
  // OpenCV works in (x right, y down) normalised coordinates X/Z, Y/Z.
  const std::vector<cv::Point2d> in{cv::Point2d(p.u, p.v)};
  std::vector<cv::Point2d> out;
  const cv::Matx<double, 1, 5> k(config_.distortion.data());
  cv::undistortPoints(in, out, intrinsics(focal_mm / dx, focal_mm / dy, cu_, cv_), k);
  return Eigen::Vector3d(out[0].x * focal_mm, focal_mm, -out[0].y * focal_mm);
}

Eigen::Matrix3d CameraModel::rayJacobian(const Pixel& p, double focal_mm) const {
  Eigen::Matrix3d j;
  if (!distorted_) {
    j << config_.pixel_pitch_mm[0], 0, 0,
         0, 0, 1,
         0, -config_.pixel_pitch_mm[1], 0;
    return j;
  }
  // Central differences through undistortPoints: 0.01 px and 1 µm of focal length are
  // far inside the region where the distortion polynomial is linear.
  const double du = 0.01, df = 1e-3;
  j.col(0) = (rayFromPixel({p.u + du, p.v}, focal_mm) - rayFromPixel({p.u - du, p.v}, focal_mm)) / (2 * du);
  j.col(1) = (rayFromPixel({p.u, p.v + du}, focal_mm) - rayFromPixel({p.u, p.v - du}, focal_mm)) / (2 * du);
  j.col(2) = (rayFromPixel(p, focal_mm + df) - rayFromPixel(p, focal_mm - df)) / (2 * df);
  return j;
}

std::optional<Pixel> CameraModel::pixelFromRay(const Eigen::Vector3d& ray, double focal_mm) const {
  if (!(ray.y() > 0.0)) return std::nullopt;
  const double dx = config_.pixel_pitch_mm[0];
  const double dy = config_.pixel_pitch_mm[1];
  const double xn = ray.x() / ray.y();   // normalised, x right
  const double yn = -ray.z() / ray.y();  // normalised, y down
  if (!distorted_) return Pixel{cu_ + xn * focal_mm / dx, cv_ + yn * focal_mm / dy};
  const std::vector<cv::Point3d> object{cv::Point3d(xn, yn, 1.0)};
  std::vector<cv::Point2d> image;
  const cv::Matx<double, 1, 5> k(config_.distortion.data());
  cv::projectPoints(object, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0),
                    intrinsics(focal_mm / dx, focal_mm / dy, cu_, cv_), k, image);
  return Pixel{image[0].x, image[0].y};
}

CameraConfig cameraFromIntrinsics(const Intrinsics& k, double pitch_x_mm, double& focal_mm) {
  auto finite = [](double v) { return std::isfinite(v); };
  if (k.width_px <= 0 || k.height_px <= 0) throw ConfigError("camera intrinsics: image size not positive");
  if (!(k.fx_px > 0.0) || !(k.fy_px > 0.0) || !finite(k.fx_px) || !finite(k.fy_px)) {
    throw ConfigError("camera intrinsics: fx and fy must be positive");
  }
  if (!(k.cx_px >= 0.0 && k.cx_px <= k.width_px && k.cy_px >= 0.0 && k.cy_px <= k.height_px)) {
    throw ConfigError("camera intrinsics: principal point off the image");
  }
  for (double d : k.distortion) {
    if (!finite(d)) throw ConfigError("camera intrinsics: distortion coefficient not finite");
  }
  if (!(pitch_x_mm > 0.0) || !finite(pitch_x_mm)) throw ConfigError("camera intrinsics: pixel pitch not positive");
  CameraConfig c;
  c.width_px = k.width_px;
  c.height_px = k.height_px;
  c.pixel_pitch_mm = {pitch_x_mm, pitch_x_mm * k.fx_px / k.fy_px};
  c.principal_point_px = std::array<double, 2>{k.cx_px, k.cy_px};
  c.distortion = k.distortion;
  focal_mm = k.fx_px * pitch_x_mm;
  return c;
}

}  // namespace sea_target_geolocation
