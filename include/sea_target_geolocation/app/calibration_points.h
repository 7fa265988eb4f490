/**
 * @file calibration_points.h
 * @brief The calibration points of a recorded flight with surveyed truth: what
 * `seageo calibrate` takes from logs (the solver is estimation/calibration.h).
 */
#pragma once

#include <cstddef>
#include <vector>

#include "sea_target_geolocation/core/streams.h"
#include "sea_target_geolocation/estimation/calibration.h"
#include "sea_target_geolocation/io/truth.h"

namespace sea_target_geolocation {

/**
 * @brief Every detection of a surveyed target in recorded streams, time-matched as
 * `process` does, is a calibration point (id "t<target>f<frame>"); the surveyed
 * height is the surface height of that point. @p skipped counts detections without a
 * pose or without truth.
 */
std::vector<CalibrationPoint> pointsFromStreams(const Config& config, const RecordedStreams& streams,
                                                const TruthTable& truth, std::size_t& skipped);

/**
 * @brief The parsed detections of @p streams for a flight calibration, each with its
 * target: the detector's id (@p by_track false), or the confirmed track it fed as
 * `process` tracks them with @p config (kNoDetectorId: none) — for detectors whose ids
 * do not last. Counts the unparsed rows in @p unparsed.
 */
std::vector<Detection> flightDetections(const Config& config, const RecordedStreams& streams, bool by_track,
                                        std::size_t& unparsed);

}  // namespace sea_target_geolocation
