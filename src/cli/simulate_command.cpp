// seageo simulate: a scenario YAML → every input format plus truth.
#include <filesystem>
#include <iostream>
#include <memory>

#include "commands.h"
#include "sea_target_geolocation/core/numbers.h"
#include "sea_target_geolocation/bag/bag_io.h"
#include "sea_target_geolocation/app/simulator.h"

namespace sea_target_geolocation::cli {

namespace {

struct SimulateOptions {
  std::string scenario;
  std::string out;
  std::optional<std::uint64_t> seed;
};

int runSimulate(const SimulateOptions& options) {
  Scenario scenario;
  try {
    scenario = loadScenario(options.scenario);
  } catch (const ConfigError& e) {
    std::cerr << "seageo simulate: " << e.what() << "\n";
    return kExitUsage;
  }
  if (options.seed) scenario.seed = *options.seed;
  RunPaths paths;
  paths.input("--scenario", options.scenario);
  const auto& names = simulationFileNames();
  auto folder = openOutputFolder(options.out, names, names, paths, "simulate");
  if (!folder) return kExitUsage;
  try {
    const Simulation sim = simulate(scenario);
    folder->begin();
    writeSimulationFiles(sim, options.out);
    writeBag(options.out + "/flight.bag", sim.ins, sim.pod, sim.detections);
    folder->finish(names);
    sayRemovedAndKept(*folder, "simulate");
    std::cerr << "simulate: " << sim.ins.size() << " INS, " << sim.pod.size() << " pod samples, "
              << sim.detections.size() << " detections of " << scenario.targets.size() << " targets over "
              << scenario.duration_s << " s → " << options.out << "/{ins,pod,detections,truth,truth_detections}.csv, flight.{lcmlog,bag,klv,ts}, config.yaml\n";
    if (sim.drawn) {
      std::cerr << "simulate: drawn from the configuration's budget (draw_budgeted_errors): installation off by "
                << fixed(sim.drawn->install_deg[0], 4) << "°, " << fixed(sim.drawn->install_deg[1], 4) << "°, "
                << fixed(sim.drawn->install_deg[2], 4) << "°, the sea " << fixed(sim.drawn->surface_m, 2)
                << " m above the configured surface, k " << fixed(sim.drawn->refraction_k, 3) << " from the scenario's\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "seageo simulate: " << e.what() << "\n";
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace

Runner addSimulateCommand(CLI::App& app) {
  auto options = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand("simulate", "Simulate a flight: INS, pod, detections and truth in every input format");
  cmd->add_option("--scenario", options->scenario, "Scenario YAML (see config/scenarios/)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", options->out, "Output directory (created)")->required();
  cmd->add_option_function<std::uint64_t>("--seed", [options](std::uint64_t s) { options->seed = s; },
                                          "Override the scenario's random seed");
  return [options] { return runSimulate(*options); };
}

}  // namespace sea_target_geolocation::cli
