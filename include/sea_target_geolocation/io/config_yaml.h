/**
 * @file config_yaml.h
 * @brief The configuration in YAML (docs/formats.md, "Configuration"): files applied in
 * order on top of the defaults, one key table read and written, strict about what it
 * takes.
 */
#pragma once

#include <string>
#include <vector>

#include "sea_target_geolocation/core/config.h"
#include "sea_target_geolocation/estimation/calibration.h"
#include "sea_target_geolocation/estimation/flight_calibration.h"

namespace sea_target_geolocation {

/**
 * @brief Applies one YAML file on top of @p config: keys present override, keys
 * absent keep their value. Throws ConfigError naming file, line and key for an unknown
 * key, a value of the wrong type, or a value out of range.
 */
void applyConfigFile(Config& config, const std::string& path);

/// Same as applyConfigFile for YAML text; @p origin names it in messages.
void applyConfigText(Config& config, const std::string& yaml_text, const std::string& origin);

/// The whole configuration as YAML that applyConfigText reads back unchanged.
std::string configToYaml(const Config& config);

/// Defaults, then each file in order (later files override earlier keys), then
/// checkPhysical(). An empty file (or one of comments only) is a ConfigError: a file
/// given is meant to say something.
Config loadConfig(const std::vector<std::string>& paths);

/// The file `seageo calibrate` writes: `install:` (angles and sigma_deg) and a
/// `calibration:` block of information that the locator does not read.
std::string calibrationYaml(const CalibrationResult& result, std::size_t points_given);

/// The overlay `seageo calibrate --from-flight` writes (docs/cli.md): the determined
/// terms as `install:` and `time_matching:` keys — or, for a KLV flight (@p klv), as
/// `klv:` keys, which `--klv` applies on top of ST 0601's conventions — and the block
/// `flight_calibration:` (every term's value, σ, whether determined and why not, the
/// correlations, the counts), information for people.
std::string flightCalibrationYaml(const FlightCalibration& c, bool klv);

}  // namespace sea_target_geolocation
