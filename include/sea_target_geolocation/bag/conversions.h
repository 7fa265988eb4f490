/**
 * @file conversions.h
 * @brief Our messages ↔ the core's types, and stamps: every message the package
 * builds is built here (the jobs only wire them). Stamps travel as whole microseconds
 * (like LCM's utime) so that a bag, a log and a CSV of one flight give bit-identical
 * seconds; frame ids are the core's frame names.
 */
#pragma once

#include <ros/time.h>
#include <sensor_msgs/NavSatFix.h>

#include <optional>

#include "sea_target_geolocation/DetectionArray.h"
#include "sea_target_geolocation/InsSolution.h"
#include "sea_target_geolocation/LineOfSight.h"
#include "sea_target_geolocation/PodState.h"
#include "sea_target_geolocation/TargetGeolocation.h"
#include "sea_target_geolocation/TargetGeolocationArray.h"
#include "sea_target_geolocation/TargetTrackArray.h"
#include "sea_target_geolocation/geometry/frame_chain.h"
#include "sea_target_geolocation/geometry/geolocator.h"
#include "sea_target_geolocation/geometry/line_of_sight.h"
#include "sea_target_geolocation/core/pose.h"
#include "sea_target_geolocation/core/streams.h"
#include "sea_target_geolocation/estimation/target_tracker.h"

namespace sea_target_geolocation {

/// Seconds → ros::Time, rounded to the microsecond; nothing when the value is not a
/// time ros::Time holds (negative, not finite, past 2106).
std::optional<ros::Time> rosTimeFromSeconds(double seconds);
/// The same, throwing std::out_of_range for a stamp ros::Time does not hold.
ros::Time rosTime(double seconds);
double seconds(const ros::Time& t);

InsSample insSample(const InsSolution& msg);
PodSample podSample(const PodState& msg);
InsSolution insMessage(const InsSample& s);
PodState podMessage(const PodSample& s);

/// One image's detections (all of one stamp and frame; @p count may be 0). A stamp
/// ROS cannot hold goes out as 0, so that the geolocator reports the detections
/// INVALID_INPUT rather than losing them.
DetectionArray::Ptr detectionArrayMessage(double stamp, std::int64_t frame, const Detection* detections,
                                          std::size_t count);

/// A located detection as a message (status constants as in TargetGeolocation.msg).
/// The name of a TargetGeolocation status ("OK", "NO_POSE", …; "?" for a value no
/// Status has: a message from a newer or broken sender).
const char* statusText(std::uint8_t status);

TargetGeolocation geolocationMessage(std::int64_t target_id, const Pixel& pixel, const Geolocation& g);

/// A located target as sensor_msgs/NavSatFix (ellipsoidal altitude, the east/north
/// covariance, @p surface_sigma_m up), frame_id `earth` (a frame of the TF chain; the
/// topic says which target).
sensor_msgs::NavSatFix::Ptr navSatFixMessage(const ros::Time& stamp, const Geolocation& g, double surface_sigma_m);

/// A located target (status OK) of an image at @p stamp as the tracker takes it: the
/// covariance exactly as `process` forms it (Geolocation::covariance).
TrackMeasurement trackMeasurement(double stamp, const TargetGeolocation& t);
/// A track as a message.
TargetTrack trackMessage(const TrackState& s);
/// A track from its message at the array's @p stamp (the drift's correlation, which the
/// message does not carry, 0).
TrackState trackState(const TargetTrack& m, double stamp);
/// A track's position as sensor_msgs/NavSatFix in the frame `track_<id>` (the east/north
/// covariance, @p surface_sigma_m up).
sensor_msgs::NavSatFix::Ptr navSatFixMessage(const ros::Time& stamp, const TrackState& s, double surface_sigma_m);

/// The filter's output at @p stamp (image clock): the filtered attitude, its 1σ, and
/// the attitude measured.
LineOfSight::Ptr lineOfSightMessage(double stamp, const LosAttitude& filtered, const std::array<double, 3>& sigma_deg,
                                    const LosAttitude& measured);

}  // namespace sea_target_geolocation
