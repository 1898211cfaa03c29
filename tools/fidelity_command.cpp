#include <iostream>
#include <memory>

#include "commands.h"
#include "rlnav/eval/fidelity.h"

namespace rlnav::tools {

void RegisterFidelity(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "fidelity",
      "Bullet robot against the unicycle model: canonical manoeuvres at substeps 0.02, 0.01, "
      "0.005 and 0.0025 s (errors, convergence order, energy balance, lateral velocity)");
  auto json = std::make_shared<bool>(false);
  cmd->add_flag("--json", *json, "Print the report as one JSON object");
  cmd->callback([json] {
    const FidelityReport report = RunFidelity();
    std::cout << (*json ? FormatFidelityJson(report) : FormatFidelityText(report));
  });
}

}  // namespace rlnav::tools
