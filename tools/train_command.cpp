// `rlnav train SCENARIO --algo sac|td3|ddpg`: off-policy training with the Table 4.3/4.4 settings,
// a per-episode log, checkpoints (SIGINT writes one and exits cleanly) and the trained policy.
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <string>

#include "commands.h"
#include "rlnav/agents/factory.h"
#include "rlnav/agents/trainer.h"
#include "rlnav/io/file_io.h"
#include "rlnav/scenarios/scenario.h"

namespace rlnav::tools {
namespace {

// Set by SIGINT/SIGTERM, read by the trainer between env steps.
std::atomic<bool> g_stop{false};

extern "C" void OnSignal(int) {
  g_stop.store(true);
}

struct TrainOptions {
  std::string scenario;
  std::string algo;
  std::string out;
  std::string resume;
  std::string model;
  std::uint64_t seed = 1;
  int max_episodes = -1;
  double max_minutes = 0.0;
  int update_every = 1;
  int updates_per_round = 1;
  int batch = 512;
  int checkpoint_every = 50;
  double stop_score = 0.0;
  double actor_lr = 0.0;
  double critic_lr = 0.0;
  bool no_replay = false;
  bool quiet = false;
};

std::string JsonNumber(double v) {
  if (!std::isfinite(v)) return "null";
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.10g", v);
  return buffer;
}

std::string_view OutcomeName(agents::TrainOutcome outcome) {
  switch (outcome) {
    case agents::TrainOutcome::kThresholdReached:
      return "threshold_reached";
    case agents::TrainOutcome::kEpisodeLimit:
      return "episode_limit";
    case agents::TrainOutcome::kWallTimeLimit:
      return "wall_time_limit";
    case agents::TrainOutcome::kInterrupted:
      return "interrupted";
  }
  return "unknown";
}

std::string LoadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  std::string out = a;
  out += ' ';
  out += b;
  out += ' ';
  out += c;
  return out;
}

void RunTrain(const TrainOptions& o) {
  if (o.algo != "sac" && o.algo != "td3" && o.algo != "ddpg") {
    std::string message = "--algo: expected sac, td3 or ddpg, got '";
    message += o.algo;
    message += '\'';
    throw UsageError(message);
  }
  const Scenario scenario = LoadScenarioByName(o.scenario);
  std::unique_ptr<Env> env = MakeEnv(scenario);
  const std::string stem = scenario.name + "_" + o.algo;
  const std::filesystem::path out =
      o.out.empty() ? std::filesystem::path("runs") / stem : std::filesystem::path(o.out);
  std::filesystem::create_directories(out);

  agents::TrainerConfig config = agents::DefaultTrainerConfig(o.algo);
  if (scenario.kind == EnvKind::kLeader) config.stop_score = 1600.0;    // SPEC §7
  if (scenario.kind == EnvKind::kFollower) config.stop_score = 4200.0;  // SPEC §7
  if (o.stop_score != 0.0) config.stop_score = o.stop_score;
  config.seed = o.seed;
  if (o.max_episodes > 0) config.max_episodes = o.max_episodes;
  config.max_wall_seconds = 60.0 * o.max_minutes;
  config.update_every = o.update_every;
  config.updates_per_round = o.updates_per_round;
  config.batch_size = o.batch;
  config.checkpoint_every = o.checkpoint_every;
  config.checkpoint_replay = !o.no_replay;

  agents::AgentConfigs configs;
  if (o.actor_lr > 0.0) {
    configs.sac.actor_learning_rate = configs.td3.actor_learning_rate =
        configs.ddpg.actor_learning_rate = o.actor_lr;
  }
  if (o.critic_lr > 0.0) {
    configs.sac.critic_learning_rate = configs.td3.critic_learning_rate =
        configs.ddpg.critic_learning_rate = o.critic_lr;
  }
  // The network initialisation has its own stream so that it does not shift the trainer's.
  std::mt19937_64 init_rng(agents::SplitMix64(o.seed ^ 0x5EEDu));
  std::unique_ptr<agents::Agent> agent = agents::MakeAgent(
      o.algo, env->observation_space().size(), env->action_space().size(), configs, init_rng);

  agents::TrainerOutput output;
  output.log_csv = out / "train_log.csv";
  output.checkpoint = out / "checkpoint.rlckpt";
  output.best_policy = out / "best.policy";
  output.progress = !o.quiet;
  agents::Trainer trainer(*env, *agent, config, output);
  if (!o.resume.empty()) {
    trainer.Resume(o.resume);
    std::cerr << "train: resumed " << o.resume << " at episode " << trainer.episodes() << ", step "
              << trainer.total_steps() << "\n";
  }
  g_stop.store(false);
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  const agents::TrainResult result = trainer.Run(&g_stop);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);

  const std::filesystem::path model =
      o.model.empty() ? out / (stem + ".policy") : std::filesystem::path(o.model);
  agent->SavePolicy(model);
  const double wall = trainer.log().empty() ? 0.0 : trainer.log().back().wall_time;
  std::string json = "{\n";
  auto field = [&](std::string_view key, const std::string& value, bool last = false) {
    json += "  \"";
    json += key;
    json += "\": ";
    json += value;
    json += last ? "\n" : ",\n";
  };
  auto quoted = [](std::string_view s) {
    std::string q = "\"";
    q += s;
    q += '"';
    return q;
  };
  field("scenario", quoted(scenario.name));
  field("algorithm", quoted(o.algo));
  field("seed", std::to_string(o.seed));
  field("outcome", quoted(OutcomeName(result.outcome)));
  field("episodes", std::to_string(result.episodes));
  field("steps", std::to_string(result.steps));
  field("stop_score", JsonNumber(config.stop_score));
  field("last_eval_score", JsonNumber(result.last_eval_score));
  field("threshold_episode", std::to_string(result.threshold_episode));
  field("threshold_wall_time_s", JsonNumber(result.threshold_wall_time));
  field("wall_time_s", JsonNumber(wall));
  field("batch_size", std::to_string(config.batch_size));
  field("update_every", std::to_string(config.update_every));
  field("updates_per_round", std::to_string(config.updates_per_round));
  field("load_average_at_end", quoted(LoadAverage()));
  field("model", quoted(model.string()), true);
  json += "}\n";
  WriteFileAtomically(out / "summary.json", json);
  std::cerr << "train: " << OutcomeName(result.outcome) << " after " << result.episodes
            << " episodes (" << result.steps << " steps, " << wall << " s); policy " << model
            << ", checkpoint " << output.checkpoint.string() << "\n";
}

}  // namespace

void RegisterTrain(CLI::App& app) {
  auto options = std::make_shared<TrainOptions>();
  CLI::App* cmd = app.add_subcommand(
      "train", "Train DDPG, TD3 or SAC on a scenario (Tables 4.3, 4.4; docs/agents.md)");
  cmd->add_option("scenario", options->scenario, "scenario name (e.g. navigation) or YAML file")
      ->required();
  cmd->add_option("--algo", options->algo, "sac, td3 or ddpg")->required();
  cmd->add_option("--out", options->out, "output directory (default runs/<scenario>_<algo>)");
  cmd->add_option("--resume", options->resume, "continue from this checkpoint");
  cmd->add_option("--seed", options->seed, "seed of the run (default 1)");
  cmd->add_option("--model", options->model,
                  "policy file to write (default OUT/<scenario>_<algo>.policy)");
  cmd->add_option("--max-episodes", options->max_episodes, "episode limit (default 10000)");
  cmd->add_option("--max-minutes", options->max_minutes, "wall-clock limit in minutes (0: none)");
  cmd->add_option("--update-every", options->update_every, "env steps between update rounds (1)");
  cmd->add_option("--updates-per-round", options->updates_per_round, "updates per round (1)");
  cmd->add_option("--batch", options->batch, "minibatch size (512)");
  cmd->add_option("--actor-lr", options->actor_lr, "actor learning rate (1e-4)");
  cmd->add_option("--critic-lr", options->critic_lr, "critic learning rate (1e-3)");
  cmd->add_option("--stop-score", options->stop_score,
                  "evaluation mean that stops training (default: Table 4.4)");
  cmd->add_option("--checkpoint-every", options->checkpoint_every, "episodes (50; 0: only at end)");
  cmd->add_flag("--no-replay-checkpoint", options->no_replay,
                "leave the replay buffer out of checkpoints (smaller; resume is then inexact)");
  cmd->add_flag("--quiet", options->quiet, "no progress output");
  cmd->callback([options] { RunTrain(*options); });
}

}  // namespace rlnav::tools
