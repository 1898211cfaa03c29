// Subcommands of the `rlnav` program. Each Register* adds one subcommand to the app; its callback
// throws rlnav::tools::UsageError for bad input (exit code 2) and anything else for failures (1).
#pragma once

#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

namespace rlnav::tools {

/// Bad input from the user: exit code 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void RegisterFidelity(CLI::App& app);
void RegisterRollout(CLI::App& app);
void RegisterTrain(CLI::App& app);  ///< `rlnav train` (docs/agents.md)
void RegisterEval(CLI::App& app);   ///< `rlnav eval` (docs/agents.md)
void RegisterRun(CLI::App& app);    ///< `rlnav run SCENARIO` (docs/scenarios.md)
void RegisterEncoder(CLI::App& app);
void RegisterCheck(CLI::App& app);    ///< `rlnav check SCENARIO`
void RegisterBench(CLI::App& app);    ///< `rlnav bench SCENARIO [--steps N]`
void RegisterPlot(CLI::App& app);     ///< `rlnav plot trajectory|timeseries|training|bars`
void RegisterVideo(CLI::App& app);    ///< `rlnav video`
void RegisterMetrics(CLI::App& app);  ///< `rlnav metrics`

}  // namespace rlnav::tools
