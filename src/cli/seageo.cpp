// seageo: the command-line front end of sea_target_geolocation (docs/cli.md).
#include <iostream>
#include <map>
#include <string>

#include "commands.h"
#include "sea_target_geolocation/io/output_file.h"

int main(int argc, char** argv) {
  using namespace sea_target_geolocation::cli;
  CLI::App app{"seageo — locate sea-surface targets seen by an EO/IR gimbal pod and an INS"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("seageo 0.1.0"));

  std::map<const CLI::App*, Runner> runners;
  for (const auto& [name, add] : {std::pair{"locate", &addLocateCommand}, std::pair{"process", &addProcessCommand},
                                  std::pair{"simulate", &addSimulateCommand}, std::pair{"convert", &addConvertCommand},
                                  std::pair{"calibrate", &addCalibrateCommand}, std::pair{"analyze", &addAnalyzeCommand},
                                  std::pair{"point", &addPointCommand}}) {
    const Runner runner = add(app);
    runners[app.get_subcommand(name)] = runner;
  }

  // `view` runs seageo_view (installed beside seageo): the GUI libraries load only then.
  CLI::App* view = app.add_subcommand("view", "Step through recorded images with their INS/pod readings and located "
                                              "detections; click to locate (seageo view --help)");
  view->prefix_command();
  view->set_help_flag();  // (seageo_view prints the help)
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "seageo: " << e.what() << "\n(run 'seageo --help' or 'seageo <command> --help')\n";
    return kExitUsage;
  }
  // An interrupted run leaves no partial output under a real name.
  sea_target_geolocation::removePartialOutputsOnSignal();
  if (view->parsed()) return execBeside("seageo_view", "view", view->remaining());
  for (const auto& [command, runner] : runners) {
    if (!command->parsed()) continue;
    try {
      return runner();
    } catch (const std::exception& e) {  // never an abort: whatever escaped a command is reported
      std::cerr << "seageo " << command->get_name() << ": " << e.what() << "\n";
      return kExitFailure;
    }
  }
  return kExitUsage;
}
