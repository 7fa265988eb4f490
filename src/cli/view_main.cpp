// seageo_view: `seageo view` in an executable of its own, so that the GUI libraries it
// needs (OpenCV highgui: GTK) load only when a person views images — linked into
// seageo they tripled the start-up time of every other command. seageo execs it.
#include <iostream>

#include "commands.h"

int main(int argc, char** argv) {
  using namespace sea_target_geolocation::cli;
  CLI::App app{"seageo view"};
  app.name("seageo");
  app.require_subcommand(1);
  const Runner run = addViewCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::cerr << "seageo view: " << e.what() << "\n(run 'seageo view --help')\n";
    return kExitUsage;
  }
  try {
    return run();
  } catch (const std::exception& e) {
    std::cerr << "seageo view: " << e.what() << "\n";
    return kExitFailure;
  }
}
