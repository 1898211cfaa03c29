// `rlnav run SCENARIO [--policy P ...] [--episodes N] [--out DIR] [--force]`: the scenario's
// evaluation episodes with a policy (a trained model or a classical controller; by default the best
// available), written as episode records with the trajectory and time-series images, metrics.json
// and the markdown metrics table, which is also printed.
#include <algorithm>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "commands.h"
#include "episodes.h"
#include "interrupt.h"
#include "progress.h"
#include "rlnav/eval/episode_record.h"
#include "rlnav/eval/metrics.h"
#include "rlnav/io/file_io.h"
#include "rlnav/run/runner.h"
#include "rlnav/scenarios/scenario.h"
#include "run_directory.h"

namespace rlnav::tools {
namespace {

namespace fs = std::filesystem;

struct RunOptions {
  std::string scenario;
  // Empty: BestAvailablePolicy for every agent; one: every agent's; else one per agent, in agent
  // order ("default" = that agent's BestAvailablePolicy).
  std::vector<std::string> policies;
  int episodes = 0;  // if !episodes_given: the scenario's evaluation.episodes
  bool episodes_given = false;
  std::string out;  // empty: runs/<scenario>-<YYYYmmdd-HHMMSS>
  bool force = false;
  bool no_images = false;
  bool no_shield = false;  // run without the scenario's follower_shield
};

// What drives the scenario's scripted leader, for the table.
std::string LeaderPolicyLabel(const LeaderPolicySpec& spec) {
  switch (spec.kind) {
    case LeaderPolicySpec::Kind::kConstant: {
      char buffer[64];
      std::snprintf(buffer, sizeof buffer, "constant [%g, %g]", spec.action.x(), spec.action.y());
      return buffer;
    }
    case LeaderPolicySpec::Kind::kGoToGoal:
      return "go-to-goal";
    case LeaderPolicySpec::Kind::kApf:
      return "apf";
    case LeaderPolicySpec::Kind::kModel:
      return spec.model.filename().string();
  }
  return "?";
}

void RunRun(const RunOptions& o) {
  if (o.episodes_given && (o.episodes < 1 || o.episodes > kMaxEpisodes)) {
    throw UsageError("--episodes: expected 1 to " + std::to_string(kMaxEpisodes) + ", got " +
                     std::to_string(o.episodes));
  }
  std::vector<PolicySource> sources;
  for (const std::string& name : o.policies)
    sources.push_back(name == "default" ? PolicySource{name, std::nullopt}
                                        : ResolvePolicySource(name));
  // --no-shield turns the scenario's follower_shield off, so scenario.yaml says what ran.
  ScenarioRunner runner(LoadScenarioByName(o.scenario), sources,
                        o.no_shield ? ShieldChoice::kOff : ShieldChoice::kScenario);
  const Scenario& scenario = runner.scenario();
  const bool formation = scenario.kind() == EnvKind::kFormation;
  const EnvSpec& spec = runner.env().spec();
  const int agents = runner.env().num_agents();
  const std::string label = runner.label();
  const fs::path out = o.out.empty() ? DatedRunDirectory(scenario.name) : fs::path(o.out);
  std::vector<NamedFile> outputs = {{"--out's metrics.json", out / "metrics.json"},
                                    {"--out's metrics.md", out / "metrics.md"},
                                    {"--out's scenario.yaml", out / "scenario.yaml"},
                                    {"--out's trajectory.png", out / "trajectory.png"},
                                    {"--out's timeseries.png", out / "timeseries.png"}};
  for (int i = 0; i < agents; ++i) {
    const std::string& robot = spec.robots[static_cast<std::size_t>(spec.AgentRobot(i))].name;
    outputs.push_back({"--out's metrics_" + robot + ".json", out / ("metrics_" + robot + ".json")});
  }
  CheckDistinctFiles(ScenarioInputs(scenario, o.policies), outputs);
  // What `run` writes into its directory; --force removes exactly these (and a formation run's
  // metrics_<follower>.json) before writing.
  RunDirectory directory(
      out, "--out", o.force ? RunDirectory::Existing::kReplace : RunDirectory::Existing::kRefuse,
      {"episodes", "trajectory.png", "timeseries.png", "metrics.json", "metrics.md",
       "scenario.yaml", "metrics_*"},
      {"episodes"});

  PlanRequest request;
  request.episodes = o.episodes_given ? o.episodes : 0;
  const EpisodePlan plan = MakeEpisodePlan(scenario, request);
  const long episodes = static_cast<long>(plan.seeds.size());
  std::cerr << "run: " << scenario.name << " (" << ToString(scenario.kind()) << "), policy "
            << label << ", " << episodes << " episodes -> " << out.string() << "\n";
  // Records are written as they complete; only the first kMaxImageEpisodes are kept for the
  // images, so that memory does not grow with the episode count.
  std::vector<EpisodeRecord> records;
  std::vector<EpisodeMetrics> metrics;
  const InterruptGuard interrupt;
  ProgressBar progress("run " + scenario.name, episodes, "episodes");
  for (long i = 0; i < episodes && !interrupt.requested(); ++i) {
    EpisodeRecord record = runner.Run(plan, static_cast<std::size_t>(i));
    metrics.push_back(ComputeEpisodeMetrics(record));
    char name[32];
    std::snprintf(name, sizeof name, "ep%03ld", i);
    WriteRecordAtomically(record, out / "episodes" / name);
    directory.Keep();
    if (static_cast<int>(records.size()) < kMaxImageEpisodes) records.push_back(std::move(record));
    progress.Update(i + 1);
  }
  progress.Finish();
  if (metrics.empty()) {
    throw Interrupted(interrupt.signal(), "run: " + interrupt.signal_name() +
                                              " before the first episode completed; nothing "
                                              "written");
  }
  const long completed = static_cast<long>(metrics.size());

  const std::string title = scenario.name + ": " + label;
  if (!o.no_images) {
    WriteEpisodeImages(records, title, out / "trajectory.png", out / "timeseries.png");
  }
  // metrics.json: the agent (formation: metrics_<follower>.json for each follower); the table:
  // every robot (the agents first, then the scripted leader of a follower or formation scenario).
  if (formation) {
    for (const RobotMetrics& robot : metrics.front().robots) {
      if (robot.agent) {
        WriteMetricsJson(Aggregate(metrics, robot.robot),
                         out / ("metrics_" + robot.robot + ".json"));
      }
    }
  } else {
    WriteMetricsJson(Aggregate(metrics), out / "metrics.json");
  }
  std::vector<LabeledMetrics> rows;
  const EpisodeMetrics& first = metrics.front();
  for (int pass = 0; pass < 2; ++pass) {
    for (const RobotMetrics& robot : first.robots) {
      if (robot.agent != (pass == 0)) continue;
      std::string row = LeaderPolicyLabel(scenario.leader_policy);
      for (int i = 0; i < agents; ++i) {
        if (spec.robots[static_cast<std::size_t>(spec.AgentRobot(i))].name == robot.robot)
          row = runner.policy_label(i);
      }
      row += " (" + robot.robot + (robot.agent ? ")" : ", env-driven)");
      rows.push_back({row, Aggregate(metrics, robot.robot)});
    }
  }
  std::string table = "Scenario `" + scenario.name + "`, " + std::to_string(completed) +
                      " episodes, policy " + label;
  if (completed < episodes) {
    table += " (interrupted by " + interrupt.signal_name() + " after " + std::to_string(completed) +
             " of " + std::to_string(episodes) + ")";
  }
  table += "\n\n";
  table += MetricsMarkdownTable(rows);
  WriteFileAtomically(out / "metrics.md", table);
  SaveScenario(scenario, out / "scenario.yaml");
  std::cout << table;
  if (const auto& shields = runner.shields(); !shields.empty()) {
    std::cerr << "run: follower_shield replaced " << runner.interventions()
              << " of the followers' actions (" << shields.size() << " follower"
              << (shields.size() == 1 ? "" : "s") << "; --no-shield runs without it)\n";
  }
  std::cerr << "run: wrote " << completed << " records, "
            << (o.no_images ? "" : "trajectory.png, timeseries.png, ")
            << (formation ? "metrics_<follower>.json" : "metrics.json") << " and metrics.md to "
            << out.string() << "\n";
  if (completed < episodes) {
    throw Interrupted(interrupt.signal(), "run: " + interrupt.signal_name() + " after " +
                                              std::to_string(completed) + " of " +
                                              std::to_string(episodes) +
                                              " episodes; their records and metrics are written");
  }
}

}  // namespace

void RegisterRun(CLI::App& app) {
  auto o = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand(
      "run",
      "Run a scenario's evaluation episodes with a policy: episode records, trajectory and "
      "time-series images, metrics.json and the metrics table (docs/scenarios.md)");
  cmd->add_option("scenario", o->scenario, "scenario name (e.g. follower_deploy) or YAML file")
      ->required();
  cmd->add_option(
         "--policy", o->policies,
         "policy file (or a shipped model's name, e.g. navigation_sac.policy), or "
         "go-to-goal, apf, dwa, follow, random (default: a shipped <env>_sac|td3|ddpg.policy "
         "that fits, else the env's classical controller); once for every agent, or "
         "repeated once per agent in agent order ('default': that agent's default)")
      ->allow_extra_args(false);
  CLI::Option* episodes =
      cmd->add_option("--episodes", o->episodes,
                      "episodes, 1 to 10000 (default: the scenario's evaluation.episodes)");
  cmd->add_option("--out", o->out, "run directory (default runs/<scenario>-<YYYYmmdd-HHMMSS>)");
  cmd->add_flag("--force", o->force,
                "replace the outputs of an earlier run in --out (otherwise a directory that "
                "holds files is refused)");
  cmd->add_flag("--no-images", o->no_images, "do not draw trajectory.png and timeseries.png");
  cmd->add_flag("--no-shield", o->no_shield,
                "run the followers without the scenario's follower_shield (the policies alone)");
  cmd->callback([o, episodes] {
    o->episodes_given = episodes->count() > 0;
    RunRun(*o);
  });
}

}  // namespace rlnav::tools
