// rlnav: the command line of the library. Exit codes: 0 success, 2 bad input, 1 failure.
#include <exception>
#include <iostream>

#include <CLI/CLI.hpp>

#include "commands.h"

int main(int argc, char** argv) {
  CLI::App app{"rlnav: physics-backed gym environments for mobile-robot navigation"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "rlnav 0.1.0");
  rlnav::tools::RegisterFidelity(app);
  rlnav::tools::RegisterRollout(app);
  rlnav::tools::RegisterTrain(app);
  rlnav::tools::RegisterEval(app);
  rlnav::tools::RegisterRun(app);
  rlnav::tools::RegisterEncoder(app);
  rlnav::tools::RegisterCheck(app);
  rlnav::tools::RegisterBench(app);
  rlnav::tools::RegisterPlot(app);
  rlnav::tools::RegisterVideo(app);
  rlnav::tools::RegisterMetrics(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const rlnav::tools::UsageError& e) {
    std::cerr << "rlnav: error: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "rlnav: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "rlnav: failure: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
