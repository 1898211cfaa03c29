// `rlnav eval SCENARIO --policy MODEL|go-to-goal|apf|dwa|follow|random --out DIR`: deterministic
// evaluation episodes (Table 5.1 protocol) with metrics.json, a markdown table in the thesis's
// columns, a per-episode summary, one episode record per episode (episodes/epNNN, as `rlnav run`
// writes them; with --observations also each step's observation), and the trajectory and
// time-series images.
// The episodes are planned, run and recorded by the run layer (rlnav/run/runner.h), as `rlnav run`
// and every Python door run them.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "commands.h"
#include "episodes.h"
#include "input_files.h"
#include "interrupt.h"
#include "progress.h"
#include "rlnav/eval/episode_record.h"
#include "rlnav/eval/metrics.h"
#include "rlnav/io/csv.h"
#include "rlnav/io/file_io.h"
#include "rlnav/run/runner.h"
#include "rlnav/scenarios/scenario.h"
#include "run_directory.h"

namespace rlnav::tools {
namespace {

struct EvalOptions {
  std::string scenario;
  std::string policy = "default";
  std::string seeds;
  std::string out;
  int episodes = 0;
  bool episodes_given = false;
  bool out_given = false;
  bool force = false;
  bool no_images = false;
  bool observations = false;  // write episodes/epNNN/observations.csv
  bool no_shield = false;     // evaluate without the scenario's follower_shield
};

struct EpisodeSummary {
  double reward = 0.0;
  bool success = false;
  double settling_time = std::numeric_limits<double>::quiet_NaN();
  double final_distance = 0.0;
  bool collision = false;
  bool boundary = false;
  double path_length = 0.0;
  double min_clearance = std::numeric_limits<double>::infinity();
  double mean_distance = 0.0;
  double mean_distance_after_reach = std::numeric_limits<double>::quiet_NaN();
  long steps = 0;
  std::string reason;
};

std::string Fixed(double v, int digits) {
  if (!std::isfinite(v)) return "–";
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
  return buffer;
}

void RunEval(const EvalOptions& o) {
  if (o.episodes_given && (o.episodes < 1 || o.episodes > kMaxEpisodes)) {
    throw UsageError("--episodes: expected 1 to " + std::to_string(kMaxEpisodes) + ", got " +
                     std::to_string(o.episodes));
  }
  if (o.out_given && o.out.empty()) {
    throw UsageError("--out: expected a directory, got an empty path");
  }
  Scenario loaded = LoadScenarioByName(o.scenario);
  if (loaded.kind() == EnvKind::kFormation) {
    throw UsageError("scenario '" + loaded.name +
                     "' is a formation (multi-agent) scenario: eval runs single-agent envs; use "
                     "rlnav run");
  }
  // "default": the best policy shipped for the scenario's agent, as `rlnav run` takes it.
  const PolicySource source =
      o.policy == "default" ? PolicySource{o.policy, std::nullopt} : ResolvePolicySource(o.policy);
  ScenarioRunner runner(std::move(loaded), std::span(&source, 1),
                        o.no_shield ? ShieldChoice::kOff : ShieldChoice::kScenario);
  const Scenario& scenario = runner.scenario();
  const int obs_dim = runner.env().spec().ObservationSpaceOf(0).size();
  const std::string label = runner.label();  // the --policy text, + " + shield"
  const bool follower = scenario.kind() == EnvKind::kFollower;
  PlanRequest request;
  if (!o.seeds.empty()) {
    const double follower_radius =
        follower ? std::get<FollowerConfig>(scenario.config).follower.radius : 0.0;
    for (StartPoses& start : ReadStarts(o.seeds, follower, scenario.world(), follower_radius))
      request.starts.push_back(std::move(start));
    if (request.starts.size() > static_cast<std::size_t>(kMaxEpisodes)) {
      throw UsageError("--seeds: expected at most " + std::to_string(kMaxEpisodes) +
                       " starts, got " + std::to_string(request.starts.size()));
    }
    if (o.episodes_given && o.episodes != static_cast<int>(request.starts.size())) {
      throw UsageError("--episodes: " + std::to_string(o.episodes) + " given with the " +
                       std::to_string(request.starts.size()) +
                       " starts of --seeds (one episode "
                       "per start: leave --episodes out)");
    }
  } else if (o.episodes_given) {
    request.episodes = o.episodes;
    request.drawn_starts = true;
  }
  const EpisodePlan plan = MakeEpisodePlan(scenario, request);
  const int episodes = static_cast<int>(plan.size());
  // As `rlnav run`: a dated run directory unless --out names one.
  const std::filesystem::path out =
      o.out_given ? std::filesystem::path(o.out) : DatedRunDirectory(scenario.name, "eval");
  std::vector<NamedFile> inputs = ScenarioInputs(scenario, std::span(&o.policy, 1));
  inputs.push_back({"--seeds", o.seeds});
  CheckDistinctFiles(inputs, {{"--out's metrics.json", out / "metrics.json"},
                              {"--out's metrics.md", out / "metrics.md"},
                              {"--out's episodes.csv", out / "episodes.csv"},
                              {"--out's trajectory.png", out / "trajectory.png"},
                              {"--out's timeseries.png", out / "timeseries.png"}});
  // "records" is where the records went before issue 28: --force replaces such a run whole.
  RunDirectory directory(
      out, "--out", o.force ? RunDirectory::Existing::kReplace : RunDirectory::Existing::kRefuse,
      {"episodes", "records", "episodes.csv", "trajectory.png", "timeseries.png", "metrics.json",
       "metrics.md"},
      {"episodes"});

  std::vector<EpisodeSummary> summaries;
  // Only the first kMaxImageEpisodes records stay in memory, for the images.
  std::vector<EpisodeRecord> records;
  std::vector<EpisodeMetrics> metrics;
  const InterruptGuard interrupt;
  ProgressBar progress("eval " + scenario.name, episodes, "episodes");
  std::vector<std::string> columns = {"step"};
  for (int k = 0; k < obs_dim; ++k)
    columns.push_back("o" + std::to_string(k));
  for (int i = 0; i < episodes && !interrupt.requested(); ++i) {
    CsvWriter observations(columns);
    EpisodeSummary summary;
    double distance_sum = 0.0, after_sum = 0.0;
    long after_count = 0;
    bool reached = false;
    StepResult last;
    const auto observe = [&](int, const Eigen::VectorXd&, const Eigen::VectorXd&,
                             const StepResult& step) {
      summary.reward += step.reward;
      ++summary.steps;
      summary.min_clearance = std::min(summary.min_clearance, step.info.d_min);
      distance_sum += step.info.d_goal;
      if (step.info.d_goal <= 0.1) reached = true;
      if (reached) {
        after_sum += step.info.d_goal;
        ++after_count;
      }
      if (o.observations) {
        observations.Add(summary.steps);
        for (int k = 0; k < obs_dim; ++k)
          observations.Add(step.observation[k]);
        observations.EndRow();
      }
      last = step;
    };
    EpisodeRecord episode_record = runner.Run(plan, static_cast<std::size_t>(i), observe);
    const StepResult& step = last;
    summary.reason = std::string(ToString(step.info.reason));
    summary.success = step.info.reason == TerminationReason::kSuccess;
    if (summary.success) summary.settling_time = step.info.time;
    summary.collision = step.info.reason == TerminationReason::kCollision;
    summary.boundary = step.info.reason == TerminationReason::kBoundary;
    summary.final_distance = step.info.d_goal;
    summary.mean_distance = distance_sum / static_cast<double>(summary.steps);
    if (after_count > 0) summary.mean_distance_after_reach = after_sum / after_count;
    // The episode as a record directory (docs/records.md), for `rlnav plot`, `video`, `metrics`:
    // the layout of `rlnav run` and rlnav.distributed.evaluate.
    char name[32];
    std::snprintf(name, sizeof name, "ep%03d", i);
    std::vector<RecordFile> extra;
    if (o.observations) extra.push_back({std::string(kObservationsCsv), observations.text()});
    WriteRecordAtomically(episode_record, out / "episodes" / name, extra);
    directory.Keep();
    metrics.push_back(ComputeEpisodeMetrics(episode_record));
    // The agent's robot's path in the world (as metrics.json): a follower's observation holds its
    // slot error, not its position.
    summary.path_length = metrics.back()
                              .robots[static_cast<std::size_t>(runner.env().spec().AgentRobot(0))]
                              .path_length;
    summaries.push_back(summary);
    if (static_cast<int>(records.size()) < kMaxImageEpisodes) {
      records.push_back(std::move(episode_record));
    }
    progress.Update(i + 1);
  }
  progress.Finish();
  if (summaries.empty()) {
    throw Interrupted(interrupt.signal(), "eval: " + interrupt.signal_name() +
                                              " before the first episode completed; nothing "
                                              "written");
  }
  if (!o.no_images) {
    WriteEpisodeImages(records, scenario.name + ": " + label, out / "trajectory.png",
                       out / "timeseries.png");
  }

  CsvWriter table({"episode", "reward", "success", "reason", "steps", "settling_time",
                   "final_distance", "path_length", "min_clearance"});
  for (std::size_t i = 0; i < summaries.size(); ++i) {
    const EpisodeSummary& s = summaries[i];
    table.Add(static_cast<long>(i)).Add(s.reward).Add(s.success ? 1 : 0).Add(s.reason);
    table.Add(s.steps).Add(s.settling_time).Add(s.final_distance).Add(s.path_length);
    table.Add(s.min_clearance).EndRow();
  }
  table.Save(out / "episodes.csv");
  // metrics.json: the library's metrics of the records (SPEC §8, docs/records.md), the format
  // `rlnav metrics` writes and `rlnav plot bars` reads.
  const AggregateMetrics m = Aggregate(metrics);
  WriteMetricsJson(m, out / "metrics.json");

  std::string md = "| Policy | Success Rate (%) | Avg. Reward | Reward Std. Dev. | ";
  md += "Avg. Settling Time (s) | Avg. Final Distance (m) |\n|---|---|---|---|---|---|\n| ";
  md += label;
  md += " | " + Fixed(100.0 * m.success_rate, 1) + " | " + Fixed(m.reward_mean, 2) + " | " +
        Fixed(m.reward_std, 2) + " | " + Fixed(m.settling_time_mean, 2) + " | " +
        Fixed(m.final_distance_mean, 4) + " |\n";
  const int completed = static_cast<int>(summaries.size());
  if (completed < episodes) {
    md += "\nInterrupted by " + interrupt.signal_name() + " after " + std::to_string(completed) +
          " of " + std::to_string(episodes) + " episodes.\n";
  }
  WriteFileAtomically(out / "metrics.md", md);
  std::printf("%s", md.c_str());
  if (!runner.shields().empty()) {
    std::fprintf(stderr,
                 "eval: follower_shield replaced %ld of the follower's actions (--no-shield "
                 "evaluates without it)\n",
                 runner.interventions());
  }
  if (completed < episodes) {
    throw Interrupted(interrupt.signal(), "eval: " + interrupt.signal_name() + " after " +
                                              std::to_string(completed) + " of " +
                                              std::to_string(episodes) +
                                              " episodes; their records and metrics are written");
  }
}

}  // namespace

void RegisterEval(CLI::App& app) {
  auto options = std::make_shared<EvalOptions>();
  CLI::App* cmd = app.add_subcommand(
      "eval", "Evaluate a trained policy or a classical controller (Table 5.1; docs/agents.md)");
  cmd->add_option("scenario", options->scenario, "scenario name (e.g. navigation) or YAML file")
      ->required();
  cmd->add_option(
         "--policy", options->policy,
         "policy file from `rlnav train` (or a shipped model's name, e.g. "
         "navigation_sac.policy), go-to-goal, apf, dwa, follow, random, or default (the best "
         "shipped policy for the scenario's agent, as `rlnav run`)")
      ->default_str("default");
  CLI::Option* episodes =
      cmd->add_option("--episodes", options->episodes,
                      "episodes from random starts, 1 to 10000 (default: the scenario's "
                      "evaluation starts)");
  cmd->add_option("--seeds", options->seeds,
                  "starts file, one per line: x,y,theta (follower: xL,yL,thL,xF,yF,thF)");
  CLI::Option* out = cmd->add_option(
      "--out", options->out,
      "output directory, new or empty (default: runs/<scenario>-eval-<YYYYmmdd-HHMMSS>)");
  cmd->add_flag("--force", options->force,
                "replace the outputs of an earlier evaluation in --out (otherwise a directory "
                "that holds files is refused)");
  cmd->add_flag("--no-shield", options->no_shield,
                "evaluate the follower without the scenario's follower_shield (the policy alone)");
  cmd->add_flag("--no-images", options->no_images,
                "do not draw trajectory.png and timeseries.png of the episodes");
  cmd->add_flag("--observations", options->observations,
                "also write each step's observation of the agent, o0 ... (after the step; step 0 "
                "is not written), as episodes/epNNN/observations.csv");
  cmd->callback([options, episodes, out] {
    options->episodes_given = episodes->count() > 0;
    options->out_given = out->count() > 0;
    RunEval(*options);
  });
}

}  // namespace rlnav::tools
