// seageo calibrate --from-flight (docs/cli.md): its options and runner.
#pragma once

#include <string>
#include <vector>

#include "commands.h"
#include "inputs.h"

namespace sea_target_geolocation::cli {

struct FlightOptions {
  std::vector<std::string> configs;
  StreamInputs inputs;
  std::string landmarks;  ///< landmarks.csv
  std::string truth;      ///< truth.csv of surveyed targets: landmarks bound to their ids
  std::string ids = "detector";  ///< detector | track
  std::string out, report;
};

int runCalibrateFromFlight(const FlightOptions& options);

}  // namespace sea_target_geolocation::cli
