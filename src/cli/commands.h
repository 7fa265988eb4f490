// Subcommands of the seageo executable. Each registers its options on the app and
// returns the function that runs it; the function returns the process exit code.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sea_target_geolocation/core/config.h"
#include "sea_target_geolocation/io/output_file.h"

namespace sea_target_geolocation::cli {

/// Exit codes of docs/cli.md.
constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;
/// `calibrate --from-flight`: some terms not determined by the flight (the rest written).
constexpr int kExitUndetermined = 3;

using Runner = std::function<int()>;

/// The --config option of a command, into @p configs (existing files, repeatable);
/// @p what, when given, says what the command takes from them.
void addConfigOption(CLI::App* command, std::vector<std::string>& configs, const std::string& what = "");

/// Loads the --config files; on a ConfigError prints "seageo COMMAND: configuration
/// error: …" and returns nothing (the caller exits with kExitUsage).
std::optional<Config> loadCommandConfig(const std::vector<std::string>& paths, const std::string& command);

/// Where a plotting script @p name (plot_results.py, plot_heatmap.py) is:
/// $SEAGEO_SCRIPTS_DIR when set; else beside the seageo executable (an install space or
/// a package, where they are installed together); else the source tree it was built from.
std::string scriptPath(const std::string& name);

/// Replaces this process by the executable @p name beside seageo, with the arguments
/// @p command and @p args; returns kExitFailure (with a message) when it cannot.
int execBeside(const std::string& name, const std::string& command, const std::vector<std::string>& args);

/// The output folder @p dir (given as @p option) of a command that writes @p writes there (of all the
/// @p names it can write), after refusing a run whose outputs would replace one of
/// its inputs (@p paths: the inputs so far) or files that are not seageo's. On
/// refusal prints "seageo COMMAND: …" and returns nothing (the caller exits with
/// kExitUsage).
std::optional<OutputFolder> openOutputFolder(const std::string& dir, const std::vector<std::string>& names,
                                             const std::vector<std::string>& writes, RunPaths paths,
                                             const std::string& command, const std::string& option = "--out");
/// Refuses (prints, returns false) a run whose outputs clash with its inputs.
bool pathsAreSafe(const RunPaths& paths, const std::string& command);
/// "COMMAND: removed from an earlier run: …" and the files kept, on stderr.
void sayRemovedAndKept(const OutputFolder& folder, const std::string& command);

Runner addLocateCommand(CLI::App& app);
Runner addProcessCommand(CLI::App& app);
Runner addSimulateCommand(CLI::App& app);
Runner addConvertCommand(CLI::App& app);
Runner addCalibrateCommand(CLI::App& app);
Runner addAnalyzeCommand(CLI::App& app);
Runner addPointCommand(CLI::App& app);
Runner addViewCommand(CLI::App& app);

}  // namespace sea_target_geolocation::cli
