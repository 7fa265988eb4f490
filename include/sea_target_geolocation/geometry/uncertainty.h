/**
 * @file uncertainty.h
 * @brief The first-order uncertainty of a located position (docs/frames.md): the inputs
 * propagated, their Jacobian, and the radius of the 95 % circle.
 */
#pragma once

#include <Eigen/Core>

namespace sea_target_geolocation {

/// The indices of the inputs of the uncertainty propagation.
enum UncertaintyInput : int {
  kInsEast, kInsNorth, kInsUp, kInsHeading, kInsPitch, kInsRoll,
  kInstallHeading, kInstallPitch, kInstallRoll, kPodPan, kPodTilt, kPodRoll,
  kPixelU, kPixelV, kFocal, kSurfaceHeight, kRefractionK, kLaserRange, kUncertaintyInputCount
};

/// The angles of the rotation chain, heading (kInsHeading) to gimbal roll (kPodRoll).
constexpr int kChainAngles = 9;

/// d(east, north of the target)/d(input): metres per metre, radian, pixel, mm or unit of k.
using PositionJacobian = Eigen::Matrix<double, 2, kUncertaintyInputCount>;
/// The same for a point in space (ECEF x, y, z), before any surface holds it.
using ArcMotion = Eigen::Matrix<double, 3, kUncertaintyInputCount>;

/// Names of the uncertainty inputs, in index order (for budgets and reports).
const char* uncertaintyInputName(int input);

/**
 * @brief Whether an input's error stays the same from frame to frame and for every
 * target of a frame, so that averaging detections does not shrink it: installation,
 * focal length and surface height always; INS position and attitude when
 * @p correlated_ins, pod pan/tilt when @p correlated_pod; the pixel never. The
 * coefficient of refraction always (the air of one pass); a laser range never (each
 * shot's own).
 */
bool correlatedAcrossFrames(int input, bool correlated_ins, bool correlated_pod);

/**
 * @brief Radius of the circle centred on the estimate that holds 95 % of a 2-D
 * Gaussian error with this east/north covariance (exact to 1e-6 relative).
 */
double cep95FromCovariance(double var_east, double var_north, double cov_east_north);

/**
 * @brief The same circle for any @p probability in (0, 1), computed on each call
 * (~0.1 ms: for exports, not per detection). With probability erf(1/√2) ≈ 0.6827 (what
 * ±1σ holds in one dimension) it is Cursor-on-Target's `ce` (docs/formats.md).
 */
double circularErrorRadius(double var_east, double var_north, double cov_east_north, double probability);

}  // namespace sea_target_geolocation
