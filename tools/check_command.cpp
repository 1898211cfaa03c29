// `rlnav check SCENARIO`: load a scenario (a file or a built-in name), build its env, run CheckEnv.
#include <cmath>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.h"
#include "rlnav/eval/check_env.h"
#include "rlnav/scenarios/build.h"

namespace rlnav::tools {
namespace {

void PrintScenario(const Scenario& s, std::ostream& out) {
  const WorldConfig& w = s.world();
  out << "scenario: " << s.name;
  if (!s.file.empty()) out << " (" << s.file.string() << ")";
  out << "\n";
  if (!s.description.empty()) out << "description: " << s.description << "\n";
  out << "env: " << ToString(s.kind()) << "\n";
  out << "workspace: +-" << w.workspace.half_extent.x() << " x +-" << w.workspace.half_extent.y()
      << " m, " << w.obstacles.size() << " obstacles, sensor rows " << w.sensor.max_rows << "\n";
  out << "evaluation: " << s.evaluation.episodes << " episodes"
      << (s.evaluation.starts.empty() ? "" : " from fixed starts") << "\n";
}

}  // namespace

void RegisterCheck(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "check",
      "Load a scenario (a .yaml path or a built-in name), build its env and run CheckEnv (the gym "
      "contract checks) on it. Exit 0 if every check passes, 2 if the scenario is malformed "
      "(file:line:column: key: message), 1 if a check fails");
  auto scenario = std::make_shared<std::string>();
  cmd->add_option("SCENARIO", *scenario, "Scenario file or built-in name (e.g. leader_deploy)")
      ->required();
  cmd->callback([scenario] {
    const Scenario s = LoadScenarioByName(*scenario);
    PrintScenario(s, std::cout);
    const std::unique_ptr<EnvBase> env = Build(s).TakeEnv();
    const EnvSpec& spec = env->spec();
    std::cout << "agents: " << spec.num_agents() << ", observation: ";
    if (spec.observations_alike()) {
      std::cout << env->observation_space().size();
    } else {
      for (int i = 0; i < spec.num_agents(); ++i)
        std::cout << (i == 0 ? "" : "/") << spec.ObservationSpaceOf(i).size();
    }
    std::cout << ", action: " << env->action_space().size() << "\n";
    CheckEnvOptions options;
    options.seed = s.evaluation.SeedOf(0);
    const CheckEnvReport report = CheckEnv(*env, options);
    std::cout << report.Summary();
    if (!report.passed()) {
      std::string failed;
      for (const std::string& name : report.failed()) {
        if (!failed.empty()) failed += ", ";
        failed += name;
      }
      throw std::runtime_error("CheckEnv failed for scenario '" + s.name + "': " + failed);
    }
    std::cout << "CheckEnv: passed\n";
  });
}

}  // namespace rlnav::tools
