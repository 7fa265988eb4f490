/**
 * @file track_exports.h
 * @brief The tracks for a search-and-rescue desk: GPX 1.1 (a waypoint at each
 * target's latest position, a track of its positions over time) and NMEA 0183 target
 * sentences (TLL and TTM, one pair per tracks.csv row, in time order).
 */
#pragma once

#include <string>
#include <string_view>

#include "sea_target_geolocation/reporting/track_log.h"

namespace sea_target_geolocation {

/// tracks.gpx: per target a `wpt` at the latest detection (name, ISO time, CEP95,
/// drift in the description) and a `trk` of its tracks.csv rows with their times.
std::string tracksGpx(const TrackLog& tracks);

/**
 * @brief tracks.nmea, a row at a time: for every tracks.csv row, `$IITLL` (target number, position,
 * name `T<target_id>`, UTC, status) and `$IITTM` (distance in nautical miles and true
 * bearing from where the platform was at the track's latest detection, drift in knots
 * and true course, CPA fields empty, name, status, UTC, automatic acquisition), each
 * with its checksum. The target number is target_id mod 100 (the sentences have two
 * digits); the name carries the whole id. Status T (tracking), or L (lost) on the rows
 * of a track that coasts with no detection for longer than 10 s.
 */
void appendNmea(std::string& out, const TrackLog::Row& row);

/**
 * @brief tracks.opendrift.geojson: a FeatureCollection, one Feature per confirmed target
 * at its latest detection, each in the form OpenDrift's `seed_from_geojson` reads (one
 * Feature; every property but `time` goes to `seed_elements`): a Point, properties
 * `time` (ISO UTC), `number` 1000, `radius` the per-axis 1σ of the isotropic Gaussian with
 * the position's total variance (m) and `radius_type` "gaussian" (OpenDrift's default:
 * radius is then the 1σ of each axis). The measured drift and the rest go beside the
 * seed, in the Feature's foreign member `seageo` (RFC 7946 §6.1), never in its properties.
 */
std::string tracksOpenDriftGeojson(const TrackLog& tracks);

/// The NMEA 0183 checksum of a sentence between `$` and `*` (XOR of its bytes).
unsigned nmeaChecksum(std::string_view body);

}  // namespace sea_target_geolocation
