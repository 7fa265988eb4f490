/**
 * @file frame_chain.h
 * @brief The frames of docs/frames.md as the TF tree names them (REP-103/105) for one INS
 * pose and pod state: earth (ECEF) → map (ENU at a datum) → base_link (INS, x forward,
 * y left, z up) → pod_base (installation) → pod_pan → pod_camera → pod_camera_optical
 * (z forward, x right, y down). The seed's right-forward-up axes are converted here,
 * at the TF boundary; the rest of the core keeps them. Geometry only: the ROS layer
 * turns these into transform messages.
 */
#pragma once

#include <Eigen/Geometry>

#include "sea_target_geolocation/geometry/camera.h"
#include "sea_target_geolocation/core/config.h"
#include "sea_target_geolocation/geometry/geodesy.h"
#include "sea_target_geolocation/core/pose.h"
#include "sea_target_geolocation/geometry/rotations.h"

namespace sea_target_geolocation {

/// Frame names (no leading '/'), for TF and the frame ids of every message.
namespace frames {
constexpr const char* kEarth = "earth";
constexpr const char* kMap = "map";
constexpr const char* kBaseLink = "base_link";
constexpr const char* kPodBase = "pod_base";
constexpr const char* kPodPan = "pod_pan";
constexpr const char* kPodCamera = "pod_camera";
constexpr const char* kPodCameraOptical = "pod_camera_optical";
/// map → tracks_centre: the centroid of the confirmed tracks (the Tracker), which the
/// operator's view follows.
constexpr const char* kTracksCentre = "tracks_centre";
}  // namespace frames

/// parent ← child rotation taking a forward-left-up frame to the seed's
/// right-forward-up one (and so every FLU frame here to its RFU twin in the core).
Eigen::Matrix3d rfuFromFlu();

/**
 * @brief The INS attitude of docs/frames.md (heading clockwise from true north, pitch nose-up,
 * roll right-wing-down; degrees) from a REP-103 orientation: the rotation
 * ENU ← base_link (x forward, y left, z up), as a sensor_msgs/Imu of an INS driver
 * following REP-145 reports it. The inverse of the chain's map ← base_link rotation.
 */
HeadingPitchRoll insAttitudeFromEnuOrientation(const Eigen::Quaterniond& enu_from_base_link);

/// optical ← core camera: x right stays, the optical axis (core y) is optical z, the
/// image-up axis (core z) is optical −y.
Eigen::Matrix3d opticalFromCamera();

/// The transforms of the chain as parent ← child poses.
struct FrameChain {
  Eigen::Isometry3d earth_from_map;               ///< static: the datum
  Eigen::Isometry3d map_from_base_link;           ///< INS position and attitude
  Eigen::Isometry3d base_link_from_pod_base;      ///< static: the installation
  Eigen::Isometry3d pod_base_from_pod_pan;        ///< pan about z
  Eigen::Isometry3d pod_pan_from_pod_camera;      ///< tilt about the lateral axis
  Eigen::Isometry3d pod_camera_from_optical;      ///< static: FLU → optical axes
};

/**
 * @brief The chain for an INS pose (ellipsoidal height: convert msl first) and pod
 * angles, with the map frame at @p datum. Throws std::invalid_argument for a pose
 * outside its valid ranges.
 */
FrameChain frameChain(const Config& config, const GeodeticPoint& datum, const InsPose& ins, const PodAngles& pod);

/// pod_base ← pod_pan (pan about z) and pod_pan ← pod_camera (tilt about the lateral
/// axis): the gimbal alone, no INS needed.
void gimbalTransforms(const Config& config, const PodAngles& pod, Eigen::Isometry3d& pod_base_from_pod_pan,
                      Eigen::Isometry3d& pod_pan_from_pod_camera);

/// The camera's attitude in the platform's ENU frame (the core's camera axes) from
/// the chain's earth ← pod_camera_optical rotation (as TF interpolates it) and the
/// platform's ECEF ← ENU: what Geolocator::prepare takes as enu_from_camera.
Eigen::Matrix3d enuFromCamera(const Eigen::Matrix3d& ecef_from_enu, const Eigen::Matrix3d& earth_from_optical);

/// The unit ray of a pixel in pod_camera_optical (after distortion removal).
Eigen::Vector3d opticalRay(const CameraModel& camera, const Pixel& pixel, double focal_mm);

}  // namespace sea_target_geolocation
