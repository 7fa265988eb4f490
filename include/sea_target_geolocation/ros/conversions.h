/**
 * @file conversions.h
 * @brief Our messages ↔ the core's types, and stamps. Stamps travel as whole
 * microseconds (like LCM's utime) so that a bag, a log and a CSV of one flight give
 * bit-identical seconds.
 */
#pragma once

#include <ros/time.h>

#include "sea_target_geolocation/DetectionArray.h"
#include "sea_target_geolocation/InsSolution.h"
#include "sea_target_geolocation/PodState.h"
#include "sea_target_geolocation/TargetGeolocation.h"
#include "sea_target_geolocation/lcm_log.h"
#include "sea_target_geolocation/time_matching.h"

namespace sea_target_geolocation {

/// Seconds → ros::Time, rounded to the microsecond. False (and @p out zero) when the
/// value is not a time ros::Time holds (negative, not finite, past 2106).
bool rosTimeFromSeconds(double seconds, ros::Time& out);
/// The same, throwing std::out_of_range for a stamp ros::Time does not hold.
ros::Time rosTime(double seconds);
double seconds(const ros::Time& t);

InsSample insSample(const InsSolution& msg);
PodSample podSample(const PodState& msg);
InsSolution insMessage(const InsSample& s);
PodState podMessage(const PodSample& s);

/// Frame names in the headers of our messages.
constexpr const char* kInsFrameId = "base_link";
constexpr const char* kPodFrameId = "pod_base";
constexpr const char* kDetectionsFrameId = "pod_camera_optical";

/// A located detection as a message (status constants as in TargetGeolocation.msg).
TargetGeolocation geolocationMessage(std::int64_t target_id, const Pixel& pixel, const Geolocation& g);

}  // namespace sea_target_geolocation
