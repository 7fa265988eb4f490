// Helpers shared by the subcommands.
#include <iostream>

#include "commands.h"
#include "sea_target_geolocation/csv.h"
#include "sea_target_geolocation/numbers.h"

namespace sea_target_geolocation::cli {

std::optional<Config> loadCommandConfig(const std::vector<std::string>& paths, const std::string& command) {
  try {
    return loadConfig(paths);
  } catch (const ConfigError& e) {
    std::cerr << "seageo " << command << ": configuration error: " << e.what() << "\n";
    return std::nullopt;
  }
}

}  // namespace sea_target_geolocation::cli
