/**
 * @file flight_coverage.h
 * @brief The area searched over a recorded flight (reporting/coverage.h): the pose at
 * every coverage sample time (coverageSampleTime) from the streams' first sample to their
 * last (max_gap_s beyond either end: the timeline decides which have a pose, as live),
 * its camera footprint (cameraFootprint), gathered by a CoverageAccumulator. Times with
 * no sample of the INS or of the pod within max_gap_s have none and are skipped at once
 * (streams on different clocks are years apart).
 * Images that held no detection count too: the sea was looked at.
 */
#pragma once

#include "sea_target_geolocation/core/config.h"
#include "sea_target_geolocation/core/streams.h"
#include "sea_target_geolocation/geometry/geolocator.h"
#include "sea_target_geolocation/reporting/coverage.h"

namespace sea_target_geolocation {

/// Sweeps the flight into @p coverage (finished when it returns).
void sweepFlightCoverage(const Config& config, const RecordedStreams& streams, const Geolocator& locator,
                         CoverageAccumulator& coverage);

}  // namespace sea_target_geolocation
