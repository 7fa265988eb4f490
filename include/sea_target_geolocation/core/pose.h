/**
 * @file pose.h
 * @brief What the INS and the pod report: the platform pose and the pod state, alone and
 * as time-stamped samples (docs/frames.md, docs/formats.md).
 */
#pragma once


namespace sea_target_geolocation {

/// The INS solution: WGS-84 position (height per `ins.height_reference`) and the
/// heading/pitch/roll of the body frame (right, forward, up).
struct InsPose {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double height_m = 0.0;
  double heading_deg = 0.0;
  double pitch_deg = 0.0;
  double roll_deg = 0.0;
};

/// Pod turret angles and the zoom lens focal length at the image time.
struct PodAngles {
  double pan_deg = 0.0;
  double tilt_deg = 0.0;
  double focal_mm = 0.0;
  /// About the optical axis; 0 for a two-axis gimbal (docs/formats.md).
  double roll_deg = 0.0;
};

/// Image-plane pixel: origin top-left, u right, v down.
struct Pixel {
  double u = 0.0;
  double v = 0.0;
};

struct InsSample {
  double stamp = 0.0;  ///< seconds, on the stream's own clock
  InsPose pose;
};

struct PodSample {
  double stamp = 0.0;
  PodAngles pod;
};

}  // namespace sea_target_geolocation
