// `rlnav eval SCENARIO --policy MODEL|go-to-goal|apf|follow|random --out DIR`: deterministic
// evaluation episodes (Table 5.1 protocol) with metrics.json, a markdown table in the thesis's
// columns, a per-episode summary, one CSV per episode, and the trajectory and time-series images.
// The episodes are run and recorded by episodes.h, which `rlnav run` shares.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "episodes.h"
#include "progress.h"
#include "rlnav/io/csv.h"
#include "rlnav/io/file_io.h"
#include "rlnav/scenarios/scenario.h"

namespace rlnav::tools {
namespace {

struct EvalOptions {
  std::string scenario;
  std::string policy;
  std::string seeds;
  std::string out;
  int episodes = 0;
  bool no_images = false;
};

using Start = EpisodeStart;

std::vector<Start> ReadStarts(const std::filesystem::path& path, bool two_poses) {
  const std::string text = ReadTextFile(path);
  std::vector<Start> starts;
  std::size_t pos = 0;
  int line = 0;
  while (pos <= text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string row = text.substr(pos, end - pos);
    pos = end + 1;
    ++line;
    if (const std::size_t hash = row.find('#'); hash != std::string::npos) row.resize(hash);
    if (row.find_first_not_of(" \t\r") == std::string::npos) {
      if (end == text.size()) break;
      continue;
    }
    std::vector<double> values;
    std::size_t p = 0;
    while (p <= row.size()) {
      std::size_t comma = row.find(',', p);
      if (comma == std::string::npos) comma = row.size();
      const std::string field = row.substr(p, comma - p);
      char* tail = nullptr;
      const double v = std::strtod(field.c_str(), &tail);
      if (tail == field.c_str() || !std::isfinite(v) ||
          std::string(tail).find_first_not_of(" \t\r") != std::string::npos) {
        std::string message = path.string();
        message += ":" + std::to_string(line) + ": expected a number, got '";
        message += field;
        message += "'";
        throw UsageError(message);
      }
      values.push_back(v);
      p = comma + 1;
    }
    const std::size_t expected = two_poses ? 6 : 3;
    if (values.size() != expected) {
      std::string message = path.string();
      message += ":" + std::to_string(line) + ": expected " + std::to_string(expected) +
                 " values (" + (two_poses ? "xL,yL,thetaL,xF,yF,thetaF" : "x,y,theta") + "), got " +
                 std::to_string(values.size());
      throw UsageError(message);
    }
    Start s;
    s.first = {values[0], values[1], values[2]};
    if (two_poses) s.second = {values[3], values[4], values[5]};
    starts.push_back(s);
    if (end == text.size()) break;
  }
  if (starts.empty()) {
    std::string message = path.string();
    message += ": no starts";
    throw UsageError(message);
  }
  return starts;
}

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

double Mean(const std::vector<double>& v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  double s = 0.0;
  for (double x : v)
    s += x;
  return s / static_cast<double>(v.size());
}

// Sample standard deviation (N - 1), as MATLAB's std.
double Std(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  const double m = Mean(v);
  double s = 0.0;
  for (double x : v)
    s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

std::string Json(double v) {
  if (!std::isfinite(v)) return "null";
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.10g", v);
  return buffer;
}

std::string Fixed(double v, int digits) {
  if (!std::isfinite(v)) return "–";
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
  return buffer;
}

void RunEval(const EvalOptions& o) {
  const Scenario scenario = LoadScenarioByName(o.scenario);
  std::unique_ptr<Env> env = MakeEnv(scenario);
  const int obs_dim = env->observation_space().size();
  std::unique_ptr<Policy> policy = MakeNamedPolicy(o.policy, obs_dim).policy;
  const bool follower = scenario.kind == EnvKind::kFollower;
  std::vector<Start> starts;
  if (!o.seeds.empty()) {
    starts = ReadStarts(o.seeds, follower);
  } else if (o.episodes == 0) {
    for (const Pose2& p : scenario.evaluation.starts)
      starts.push_back({p, {}});
  }
  const int episodes = !starts.empty()  ? static_cast<int>(starts.size())
                       : o.episodes > 0 ? o.episodes
                                        : scenario.evaluation.episodes;
  const std::filesystem::path out = o.out;
  std::filesystem::create_directories(out / "episodes");

  std::vector<EpisodeSummary> summaries;
  std::vector<EpisodeRecord> records;
  EpisodeRecorder recorder;
  ProgressBar progress("eval " + scenario.name, episodes, "episodes");
  for (int i = 0; i < episodes; ++i) {
    std::vector<std::string> columns = {"step",  "time",    "reward",  "d_goal",
                                        "d_min", "a_force", "a_torque"};
    for (int k = 0; k < obs_dim; ++k)
      columns.push_back("o" + std::to_string(k));
    CsvWriter record(columns);
    EpisodeSummary summary;
    double distance_sum = 0.0, after_sum = 0.0;
    long after_count = 0;
    bool reached = false;
    StepResult last;
    const auto observe = [&](const Eigen::VectorXd& observation, const Eigen::VectorXd& action,
                             const StepResult& step) {
      summary.reward += step.reward;
      ++summary.steps;
      if (!follower) {
        summary.path_length +=
            std::hypot(step.observation[0] - observation[0], step.observation[1] - observation[1]);
      }
      summary.min_clearance = std::min(summary.min_clearance, step.info.d_min);
      distance_sum += step.info.d_goal;
      if (step.info.d_goal <= 0.1) reached = true;
      if (reached) {
        after_sum += step.info.d_goal;
        ++after_count;
      }
      record.Add(summary.steps).Add(step.info.time).Add(step.reward).Add(step.info.d_goal);
      record.Add(step.info.d_min).Add(action[0]).Add(action[1]);
      for (int k = 0; k < obs_dim; ++k)
        record.Add(step.observation[k]);
      record.EndRow();
      last = step;
    };
    const Start* start = starts.empty() ? nullptr : &starts[static_cast<std::size_t>(i)];
    records.push_back(
        RunEpisode(*env, *policy, scenario.evaluation.SeedOf(i), start, recorder, observe));
    const StepResult& step = last;
    summary.reason = std::string(ToString(step.info.reason));
    summary.success = step.info.reason == TerminationReason::kSuccess;
    if (summary.success) summary.settling_time = step.info.time;
    summary.collision = step.info.reason == TerminationReason::kCollision;
    summary.boundary = step.info.reason == TerminationReason::kBoundary;
    summary.final_distance = step.info.d_goal;
    summary.mean_distance = distance_sum / static_cast<double>(summary.steps);
    if (after_count > 0) summary.mean_distance_after_reach = after_sum / after_count;
    char name[32];
    std::snprintf(name, sizeof name, "episode_%03d.csv", i);
    record.Save(out / "episodes" / name);
    summaries.push_back(summary);
    progress.Update(i + 1);
  }
  progress.Finish();
  if (!o.no_images) {
    WriteEpisodeImages(records, scenario.name + ": " + o.policy, out / "trajectory.png",
                       out / "timeseries.png");
  }

  std::vector<double> rewards, settling, final_distance, path, clearance, mean_d, after_d;
  int successes = 0, collisions = 0, boundaries = 0;
  CsvWriter table({"episode", "reward", "success", "reason", "steps", "settling_time",
                   "final_distance", "path_length", "min_clearance"});
  for (std::size_t i = 0; i < summaries.size(); ++i) {
    const EpisodeSummary& s = summaries[i];
    rewards.push_back(s.reward);
    if (s.success) {
      ++successes;
      settling.push_back(s.settling_time);
    }
    collisions += s.collision ? 1 : 0;
    boundaries += s.boundary ? 1 : 0;
    final_distance.push_back(s.final_distance);
    path.push_back(s.path_length);
    if (std::isfinite(s.min_clearance)) clearance.push_back(s.min_clearance);
    mean_d.push_back(s.mean_distance);
    if (std::isfinite(s.mean_distance_after_reach)) after_d.push_back(s.mean_distance_after_reach);
    table.Add(static_cast<long>(i)).Add(s.reward).Add(s.success ? 1 : 0).Add(s.reason);
    table.Add(s.steps).Add(s.settling_time).Add(s.final_distance).Add(s.path_length);
    table.Add(s.min_clearance).EndRow();
  }
  table.Save(out / "episodes.csv");
  const double n = static_cast<double>(summaries.size());
  std::string json = "{\n";
  auto field = [&](std::string_view key, const std::string& value) {
    if (json.size() > 2) json += ",\n";
    json += "  \"";
    json += key;
    json += "\": ";
    json += value;
  };
  auto quoted = [](std::string_view s) {
    std::string q = "\"";
    q += s;
    q += '"';
    return q;
  };
  field("scenario", quoted(scenario.name));
  field("policy", quoted(o.policy));
  field("episodes", std::to_string(summaries.size()));
  field("success_rate", Json(successes / n));
  field("reward_mean", Json(Mean(rewards)));
  field("reward_std", Json(Std(rewards)));
  field("settling_time_mean", Json(Mean(settling)));
  field("final_distance_mean", Json(Mean(final_distance)));
  field("collision_rate", Json(collisions / n));
  field("boundary_rate", Json(boundaries / n));
  field("path_length_mean", Json(follower ? std::numeric_limits<double>::quiet_NaN() : Mean(path)));
  field("min_clearance_mean", Json(Mean(clearance)));
  if (follower) {
    field("formation_success_rate", Json(successes / n));
    field("formation_time_mean", Json(Mean(settling)));
    field("tracking_error_final_mean", Json(Mean(final_distance)));
    field("tracking_error_mean", Json(Mean(mean_d)));
    field("tracking_error_after_reach_mean", Json(Mean(after_d)));
  }
  json += "\n}\n";
  WriteFileAtomically(out / "metrics.json", json);

  std::string md = "| Policy | Success Rate (%) | Avg. Reward | Reward Std. Dev. | ";
  md += "Avg. Settling Time (s) | Avg. Final Distance (m) |\n|---|---|---|---|---|---|\n| ";
  md += o.policy;
  md += " | " + Fixed(100.0 * successes / n, 1) + " | " + Fixed(Mean(rewards), 2) + " | " +
        Fixed(Std(rewards), 2) + " | " + Fixed(Mean(settling), 2) + " | " +
        Fixed(Mean(final_distance), 4) + " |\n";
  WriteFileAtomically(out / "metrics.md", md);
  std::printf("%s", md.c_str());
}

}  // namespace

void RegisterEval(CLI::App& app) {
  auto options = std::make_shared<EvalOptions>();
  CLI::App* cmd = app.add_subcommand(
      "eval", "Evaluate a trained policy or a classical controller (Table 5.1; docs/agents.md)");
  cmd->add_option("scenario", options->scenario, "scenario name (e.g. navigation) or YAML file")
      ->required();
  cmd->add_option("--policy", options->policy,
                  "policy file from `rlnav train` (or a shipped model's name, e.g. "
                  "navigation_sac.policy), or go-to-goal, apf, follow, random")
      ->required();
  cmd->add_option("--episodes", options->episodes,
                  "episodes from random starts (default: the scenario's evaluation starts)");
  cmd->add_option("--seeds", options->seeds,
                  "starts file, one per line: x,y,theta (follower: xL,yL,thL,xF,yF,thF)");
  cmd->add_option("--out", options->out, "output directory")->required();
  cmd->add_flag("--no-images", options->no_images,
                "do not draw trajectory.png and timeseries.png of the episodes");
  cmd->callback([options] { RunEval(*options); });
}

}  // namespace rlnav::tools
