/**
 * @file status.h
 * @brief The status of a result (SPEC §4): every detection ends in exactly one.
 */
#pragma once


namespace sea_target_geolocation {

/// Result status of one detection (SPEC §4).
enum class Status { Ok, NoIntersection, NoPose, InvalidInput };

/// `OK`, `NO_INTERSECTION`, `NO_POSE`, `INVALID_INPUT`.
const char* statusName(Status status);

}  // namespace sea_target_geolocation
