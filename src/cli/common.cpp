// Helpers shared by the subcommands.
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "commands.h"
#include "sea_target_geolocation/csv.h"
#include "sea_target_geolocation/numbers.h"

#ifndef SEAGEO_SCRIPTS_DIR
#define SEAGEO_SCRIPTS_DIR ""
#endif

namespace sea_target_geolocation::cli {

std::string scriptPath(const std::string& name) {
  namespace fs = std::filesystem;
  const char* env = std::getenv("SEAGEO_SCRIPTS_DIR");
  if (env && *env) return std::string(env) + "/" + name;
  std::error_code error;
  const fs::path beside = fs::read_symlink("/proc/self/exe", error).parent_path() / name;
  if (!error && fs::exists(beside, error)) return beside.string();
  return std::string(SEAGEO_SCRIPTS_DIR) + "/" + name;
}

std::optional<Config> loadCommandConfig(const std::vector<std::string>& paths, const std::string& command) {
  try {
    return loadConfig(paths);
  } catch (const ConfigError& e) {
    std::cerr << "seageo " << command << ": configuration error: " << e.what() << "\n";
    return std::nullopt;
  }
}

}  // namespace sea_target_geolocation::cli
