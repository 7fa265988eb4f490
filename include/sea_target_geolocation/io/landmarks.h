/**
 * @file landmarks.h
 * @brief landmarks.csv (docs/formats.md): the known positions a flight calibration may
 * use, and a truth.csv of surveyed targets read as landmarks.
 */
#pragma once

#include <string>
#include <vector>

#include "sea_target_geolocation/estimation/flight_calibration.h"

namespace sea_target_geolocation {

/// Reads `id,lat_deg,lon_deg,height_m[,stamp][,target_id]`. Rows of one id are one
/// landmark (several need stamps: a moving one; sorted by time here). Throws CsvError
/// naming the file and line of a bad row: a landmark is a yardstick, not a guess.
std::vector<FlightLandmark> readLandmarksCsv(const std::string& path);

/// A truth.csv of surveyed targets (`stamp,target_id,lat_deg,lon_deg,height_m`) as
/// landmarks, each bound to the detector id of its row.
std::vector<FlightLandmark> landmarksFromTruthCsv(const std::string& path);

}  // namespace sea_target_geolocation
