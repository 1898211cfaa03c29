// `rlnav train SCENARIO [--algo sac|td3|ddpg]`: off-policy training with the scenario file's
// `agent:` and `training:` settings (Tables 4.3/4.4 where the file is silent), each overridden by
// its flag, a per-episode log, checkpoints (SIGINT writes one and exits 130) and the policy.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <string>
#include <system_error>

#include "commands.h"
#include "interrupt.h"
#include "rlnav/agents/archive.h"
#include "rlnav/agents/factory.h"
#include "rlnav/agents/trainer.h"
#include "rlnav/env/leader_env.h"
#include "rlnav/io/file_io.h"
#include "rlnav/scenarios/scenario.h"
#include "run_directory.h"

namespace rlnav::tools {
namespace {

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
  int threads = 1;
  int curriculum_episodes = 0;
  double curriculum_start_radius = 2.0;
  int n_step = 1;
  int batch = 512;
  int checkpoint_every = 50;
  double stop_score = 0.0;
  double actor_lr = 0.0;
  double critic_lr = 0.0;
  bool force = false;
  bool no_replay = false;
  bool quiet = false;
  // Which flags were given: those override the scenario's values.
  bool seed_given = false, max_episodes_given = false, max_minutes_given = false;
  bool update_every_given = false, updates_per_round_given = false, batch_given = false;
  bool checkpoint_every_given = false, stop_score_given = false, threads_given = false;
  bool curriculum_episodes_given = false, curriculum_start_radius_given = false;
  bool n_step_given = false;
  bool actor_lr_given = false, critic_lr_given = false;
  bool out_given = false, model_given = false, resume_given = false;
};

// The scenario key each override flag sets, so that a value the scenario's checks refuse is
// reported under the flag that gave it.
struct FlagKey {
  const char* flag;
  const char* key;  // a prefix of the path in the Validate message
};
constexpr FlagKey kFlagKeys[] = {
    {"--max-episodes", "training.max_episodes"},
    {"--batch", "training.batch_size"},
    {"--batch", "training.replay_capacity"},
    {"--update-every", "training.update_every"},
    {"--updates-per-round", "training.updates_per_round"},
    {"--threads", "training.update_threads"},
    {"--n-step", "training.n_step"},
    {"--curriculum-episodes", "training.curriculum_episodes"},
    {"--curriculum-start-radius", "training.curriculum_start_radius"},
    {"--checkpoint-every", "training.checkpoint_every"},
    {"--max-minutes", "training.max_wall_seconds"},
    {"--stop-score", "training.stop_score"},
    {"--actor-lr", ".actor_learning_rate"},
    {"--critic-lr", ".critic_learning_rate"},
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
  const Scenario scenario = LoadScenarioByName(o.scenario);
  const std::string algo = o.algo.empty() ? scenario.agent.algorithm : o.algo;
  if (algo != "sac" && algo != "td3" && algo != "ddpg") {
    std::string message = "--algo: expected sac, td3 or ddpg, got '";
    message += algo;
    message += '\'';
    throw UsageError(message);
  }
  if (o.out_given && o.out.empty()) {
    throw UsageError("--out: expected a directory, got an empty path");
  }
  if (o.model_given && o.model.empty()) {
    throw UsageError("--model: expected a file name, got an empty path");
  }
  if (o.resume_given && o.resume.empty()) {
    throw UsageError("--resume: expected a checkpoint file, got an empty path");
  }
  if (o.force && !o.resume.empty()) {
    throw UsageError(
        "--force and --resume exclude each other (--resume continues the run in "
        "--out, --force replaces it)");
  }
  // The flags given override the scenario's training and agent sections (Table 4.4 / 4.3 where
  // it is silent), and the result is checked as a scenario file is: one set of ranges.
  Scenario trained = scenario;
  agents::TrainerConfig& t = trained.training.trainer;
  if (o.stop_score_given) trained.training.stop_score = o.stop_score;
  if (o.seed_given) t.seed = o.seed;
  if (o.max_episodes_given) t.max_episodes = o.max_episodes;
  if (o.max_minutes_given) t.max_wall_seconds = 60.0 * o.max_minutes;
  if (o.update_every_given) t.update_every = o.update_every;
  if (o.updates_per_round_given) t.updates_per_round = o.updates_per_round;
  if (o.batch_given) t.batch_size = o.batch;
  if (o.threads_given) t.update_threads = o.threads;
  if (o.curriculum_episodes_given) t.curriculum_episodes = o.curriculum_episodes;
  if (o.n_step_given) t.n_step = o.n_step;
  if (o.curriculum_start_radius_given) t.curriculum_start_radius = o.curriculum_start_radius;
  if (o.checkpoint_every_given) t.checkpoint_every = o.checkpoint_every;
  if (o.no_replay) t.checkpoint_replay = false;
  agents::AgentConfigs& configs = trained.agent.configs;
  if (o.actor_lr_given) {
    configs.sac.actor_learning_rate = configs.td3.actor_learning_rate =
        configs.ddpg.actor_learning_rate = o.actor_lr;
  }
  if (o.critic_lr_given) {
    configs.sac.critic_learning_rate = configs.td3.critic_learning_rate =
        configs.ddpg.critic_learning_rate = o.critic_lr;
  }
  try {
    Validate(trained);
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    for (const FlagKey& f : kFlagKeys) {
      if (message.find(f.key) != std::string::npos && message.find(f.key) < message.find(": ")) {
        throw UsageError(std::string(f.flag) + ": " + message);
      }
    }
    throw;
  }
  const agents::TrainerConfig config = TrainerConfigFor(trained, algo);
  std::unique_ptr<Env> env = MakeEnv(trained);
  const std::string stem = scenario.name + "_" + algo;
  const std::filesystem::path out =
      o.out.empty() ? std::filesystem::path("runs") / stem : std::filesystem::path(o.out);
  // The network initialisation has its own stream so that it does not shift the trainer's.
  std::mt19937_64 init_rng(agents::SplitMix64(config.seed ^ 0x5EEDu));
  std::unique_ptr<agents::Agent> agent = agents::MakeAgent(
      algo, env->observation_space().size(), env->action_space().size(), configs, init_rng);

  const std::filesystem::path model =
      o.model.empty() ? out / (stem + ".policy") : std::filesystem::path(o.model);
  if (!o.model.empty()) {
    const std::filesystem::path dir = model.parent_path();
    std::error_code ec;
    if (!dir.empty() && !std::filesystem::is_directory(dir, ec)) {
      throw UsageError("--model: directory '" + dir.string() + "' does not exist");
    }
    PrepareOutputFile(model);  // a FIFO or a device is refused before training, not after
  }
  // A resumed run continues in its directory; a new one needs a new or empty one (--force: the
  // earlier run's files are replaced).
  const RunDirectory::Existing existing = !o.resume.empty() ? RunDirectory::Existing::kReuse
                                          : o.force         ? RunDirectory::Existing::kReplace
                                                            : RunDirectory::Existing::kRefuse;
  RunDirectory directory(
      out, "--out", existing,
      {"train_log.csv", "checkpoint.rlckpt", "best.policy", "summary.json", "*.policy"});

  agents::TrainerOutput output;
  output.log_csv = out / "train_log.csv";
  output.checkpoint = out / "checkpoint.rlckpt";
  output.best_policy = out / "best.policy";
  output.progress = !o.quiet;
  agents::Trainer trainer(*env, *agent, config, output);
  if (config.curriculum_episodes > 0) {
    // Start-distance curriculum (a training aid): the trainer's evaluation env, cloned above,
    // keeps the scenario's own start radius.
    auto* leader = dynamic_cast<LeaderEnv*>(env.get());
    if (leader == nullptr) {
      throw UsageError(
          "training.curriculum_episodes: the start curriculum is for env 'leader', "
          "this scenario's env is '" +
          std::string(env->name()) + "'");
    }
    const double from = config.curriculum_start_radius;
    const double to = leader->config().start_radius;
    if (!(from > leader->config().start_min_goal_distance) || !(from <= to)) {
      throw UsageError("training.curriculum_start_radius: expected in (" +
                       std::to_string(leader->config().start_min_goal_distance) + ", " +
                       std::to_string(to) + "], got " + std::to_string(from));
    }
    const int n = config.curriculum_episodes;
    trainer.SetEpisodeHook([leader, from, to, n](long episode) {
      const double f = std::min(1.0, static_cast<double>(episode) / n);
      leader->SetStartRadius(from + f * (to - from));
    });
  }
  if (!o.resume.empty()) {
    try {
      trainer.Resume(o.resume);
    } catch (const agents::CheckpointError& e) {
      throw UsageError(std::string("--resume: ") + e.what());
    }
    std::cerr << "train: resumed " << o.resume << " at episode " << trainer.episodes() << ", step "
              << trainer.total_steps() << "\n";
  }
  directory.Keep();
  const InterruptGuard interrupt;
  const agents::TrainResult result = trainer.Run(&InterruptGuard::flag());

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
  field("algorithm", quoted(algo));
  field("seed", std::to_string(config.seed));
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
  field("update_threads", std::to_string(config.update_threads));
  field("curriculum_episodes", std::to_string(config.curriculum_episodes));
  field("n_step", std::to_string(config.n_step));
  field("curriculum_start_radius", JsonNumber(config.curriculum_start_radius));
  field("load_average_at_end", quoted(LoadAverage()));
  field("model", quoted(model.string()), true);
  json += "}\n";
  WriteFileAtomically(out / "summary.json", json);
  std::cerr << "train: " << OutcomeName(result.outcome) << " after " << result.episodes
            << " episodes (" << result.steps << " steps, " << wall << " s); policy " << model
            << ", checkpoint " << output.checkpoint.string() << "\n";
  if (result.outcome == agents::TrainOutcome::kInterrupted) {
    throw Interrupted(interrupt.signal(), "train: " + interrupt.signal_name() + " after " +
                                              std::to_string(result.episodes) +
                                              " episodes; the checkpoint, log, policy and "
                                              "summary are written (continue with --resume)");
  }
}

}  // namespace

void RegisterTrain(CLI::App& app) {
  auto options = std::make_shared<TrainOptions>();
  CLI::App* cmd = app.add_subcommand(
      "train", "Train DDPG, TD3 or SAC on a scenario (Tables 4.3, 4.4; docs/agents.md)");
  cmd->add_option("scenario", options->scenario, "scenario name (e.g. navigation) or YAML file")
      ->required();
  cmd->add_option("--algo", options->algo,
                  "sac, td3 or ddpg (default: the scenario's agent.algorithm)");
  CLI::Option* out = cmd->add_option(
      "--out", options->out,
      "output directory, new or empty unless --resume or --force (default runs/<scenario>_<algo>)");
  CLI::Option* resume =
      cmd->add_option("--resume", options->resume, "continue from this checkpoint (in --out)");
  cmd->add_flag("--force", options->force,
                "replace the outputs of an earlier training in --out (otherwise a directory that "
                "holds files is refused)");
  // Each flag below overrides the scenario's `training:` (or `agent:`) key named after it.
  CLI::Option* seed = cmd->add_option("--seed", options->seed, "seed of the run (training.seed)");
  CLI::Option* model = cmd->add_option(
      "--model", options->model, "policy file to write (default OUT/<scenario>_<algo>.policy)");
  CLI::Option* max_episodes = cmd->add_option("--max-episodes", options->max_episodes,
                                              "episode limit (training.max_episodes)");
  CLI::Option* max_minutes =
      cmd->add_option("--max-minutes", options->max_minutes,
                      "wall-clock limit in minutes, 0: none (training.max_wall_seconds / 60)");
  CLI::Option* update_every =
      cmd->add_option("--update-every", options->update_every,
                      "env steps between update rounds (training.update_every)");
  CLI::Option* updates_per_round =
      cmd->add_option("--updates-per-round", options->updates_per_round,
                      "updates per round (training.updates_per_round)");
  CLI::Option* batch =
      cmd->add_option("--batch", options->batch, "minibatch size (training.batch_size)");
  CLI::Option* threads = cmd->add_option(
      "--threads", options->threads,
      "1 or 2: SAC's twin critics updated in parallel, same results (training.update_threads)");
  CLI::Option* n_step = cmd->add_option(
      "--n-step", options->n_step,
      "n-step returns: transitions span n env steps, 1: one-step TD (training.n_step)");
  CLI::Option* curriculum_episodes =
      cmd->add_option("--curriculum-episodes", options->curriculum_episodes,
                      "leader: episodes over which the start radius grows to the env's, 0: off "
                      "(training.curriculum_episodes)");
  CLI::Option* curriculum_start_radius =
      cmd->add_option("--curriculum-start-radius", options->curriculum_start_radius,
                      "m, the curriculum's first start radius (training.curriculum_start_radius)");
  CLI::Option* actor_lr = cmd->add_option(
      "--actor-lr", options->actor_lr,
      "actor learning rate of every algorithm, > 0 (agent.<algo>.actor_learning_rate)");
  CLI::Option* critic_lr = cmd->add_option(
      "--critic-lr", options->critic_lr,
      "critic learning rate of every algorithm, > 0 (agent.<algo>.critic_learning_rate)");
  CLI::Option* stop_score = cmd->add_option(
      "--stop-score", options->stop_score,
      "evaluation mean that stops training (training.stop_score; default Table 4.4)");
  CLI::Option* checkpoint_every =
      cmd->add_option("--checkpoint-every", options->checkpoint_every,
                      "episodes, 0: only at end (training.checkpoint_every)");
  cmd->add_flag("--no-replay-checkpoint", options->no_replay,
                "leave the replay buffer out of checkpoints (smaller; resume is then inexact)");
  cmd->add_flag("--quiet", options->quiet, "no progress output");
  cmd->callback([options, seed, max_episodes, max_minutes, update_every, updates_per_round, batch,
                 stop_score, checkpoint_every, threads, curriculum_episodes,
                 curriculum_start_radius, n_step, actor_lr, critic_lr, out, model, resume] {
    options->actor_lr_given = actor_lr->count() > 0;
    options->critic_lr_given = critic_lr->count() > 0;
    options->out_given = out->count() > 0;
    options->model_given = model->count() > 0;
    options->resume_given = resume->count() > 0;
    options->seed_given = seed->count() > 0;
    options->max_episodes_given = max_episodes->count() > 0;
    options->max_minutes_given = max_minutes->count() > 0;
    options->update_every_given = update_every->count() > 0;
    options->updates_per_round_given = updates_per_round->count() > 0;
    options->batch_given = batch->count() > 0;
    options->threads_given = threads->count() > 0;
    options->curriculum_episodes_given = curriculum_episodes->count() > 0;
    options->n_step_given = n_step->count() > 0;
    options->curriculum_start_radius_given = curriculum_start_radius->count() > 0;
    options->stop_score_given = stop_score->count() > 0;
    options->checkpoint_every_given = checkpoint_every->count() > 0;
    RunTrain(*options);
  });
}

}  // namespace rlnav::tools
