// Helpers shared by the subcommands.
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>

#include <unistd.h>

#include "commands.h"
#include "sea_target_geolocation/io/csv.h"
#include "sea_target_geolocation/core/numbers.h"
#include "sea_target_geolocation/io/config_yaml.h"

#ifndef SEAGEO_SCRIPTS_DIR
#define SEAGEO_SCRIPTS_DIR ""
#endif

namespace sea_target_geolocation::cli {

int execBeside(const std::string& name, const std::string& command, const std::vector<std::string>& args) {
  namespace fs = std::filesystem;
  std::error_code error;
  const std::string path = (fs::read_symlink("/proc/self/exe", error).parent_path() / name).string();
  std::vector<std::string> words{path, command};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  ::execv(path.c_str(), argv.data());
  std::cerr << "seageo " << command << ": cannot run " << path << ": " << std::strerror(errno) << "\n";
  return kExitFailure;
}

std::string scriptPath(const std::string& name) {
  namespace fs = std::filesystem;
  const char* env = std::getenv("SEAGEO_SCRIPTS_DIR");
  if (env && *env) return std::string(env) + "/" + name;
  std::error_code error;
  const fs::path beside = fs::read_symlink("/proc/self/exe", error).parent_path() / name;
  if (!error && fs::exists(beside, error)) return beside.string();
  return std::string(SEAGEO_SCRIPTS_DIR) + "/" + name;
}

void addConfigOption(CLI::App* command, std::vector<std::string>& configs, const std::string& what) {
  command->add_option("--config", configs,
                      "Configuration YAML" + (what.empty() ? "" : " (" + what + ")") +
                          "; repeat to layer files (later keys win)")
      ->check(CLI::ExistingFile);
}

bool pathsAreSafe(const RunPaths& paths, const std::string& command) {
  const std::string clash = paths.clash();
  if (clash.empty()) return true;
  std::cerr << "seageo " << command << ": " << clash << ": it would be destroyed; choose another output\n";
  return false;
}

std::optional<OutputFolder> openOutputFolder(const std::string& dir, const std::vector<std::string>& names,
                                             const std::vector<std::string>& writes, RunPaths paths,
                                             const std::string& command, const std::string& option) {
  for (const std::string& name : names) paths.output(option, dir + "/" + name);
  paths.output(option, dir + "/" + OutputFolder::kManifest);
  if (!pathsAreSafe(paths, command)) return std::nullopt;
  try {
    OutputFolder folder(dir, names, writes);
    if (const std::string refusal = folder.refusal(); !refusal.empty()) {
      std::cerr << "seageo " << command << ": " << refusal << "\n";
      return std::nullopt;
    }
    return folder;
  } catch (const std::exception& e) {  // (a file where the folder should be, no permission)
    std::cerr << "seageo " << command << ": cannot write into " << dir << ": " << e.what() << "\n";
    return std::nullopt;
  }
}

void sayRemovedAndKept(const OutputFolder& folder, const std::string& command) {
  auto list = [](const std::vector<std::string>& names) {
    std::string out;
    for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
    return out;
  };
  if (!folder.removed().empty()) {
    std::cerr << command << ": removed from an earlier run in " << folder.dir() << ": " << list(folder.removed()) << "\n";
  }
  if (!folder.kept().empty()) {
    std::cerr << command << ": kept " << list(folder.kept()) << " in " << folder.dir() << " (no " << OutputFolder::kManifest
              << " lists them: not seageo's)\n";
  }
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
