// `rlnav train SCENARIO [--algo sac|td3|ddpg]`: off-policy training with the scenario file's
// `agent:` and `training:` settings (Tables 4.3/4.4 where the file is silent), each overridden by
// its flag, a per-episode log, checkpoints (SIGINT writes one and exits 130) and the policy.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iostream>
#include <optional>
#include <random>
#include <string>
#include <system_error>
#include <type_traits>
#include <variant>

#include "commands.h"
#include "interrupt.h"
#include "rlnav/agents/factory.h"
#include "rlnav/agents/trainer.h"
#include "rlnav/io/archive.h"
#include "rlnav/io/file_io.h"
#include "rlnav/io/json.h"
#include "rlnav/io/text.h"
#include "rlnav/scenarios/build.h"
#include "run_directory.h"

namespace rlnav::tools {
namespace {

struct TrainOptions {
  std::string scenario;
  std::string algo;
  bool force = false;
  bool no_replay = false;
  bool quiet = false;
  bool snapshots = false;
  bool allow_scenario_change = false;
  // Set only when the flag is given: each overrides the scenario's key named in its help.
  std::optional<std::string> out, resume, model, warm_start;
  std::optional<std::uint64_t> seed;
  std::optional<int> max_episodes, update_every, updates_per_round, threads, curriculum_episodes,
      n_step, batch, checkpoint_every;
  std::optional<double> max_minutes, curriculum_start_radius, stop_score, actor_lr, critic_lr;
};

// The flags whose value, when given, replaces the scenario's: the member it goes to and the help
// (which names the scenario key the flag overrides).
struct OptionalFlag {
  const char* flag;
  std::variant<std::optional<std::string> TrainOptions::*,
               std::optional<std::uint64_t> TrainOptions::*, std::optional<int> TrainOptions::*,
               std::optional<double> TrainOptions::*>
      member;
  const char* help;
};
constexpr OptionalFlag kOptionalFlags[] = {
    {"--out", &TrainOptions::out,
     "output directory, new or empty unless --resume or --force (default runs/<scenario>_<algo>)"},
    {"--resume", &TrainOptions::resume, "continue from this checkpoint (in --out)"},
    {"--warm-start", &TrainOptions::warm_start,
     "start the agent from this checkpoint's (any env with the same sizes; a fresh run)"},
    {"--seed", &TrainOptions::seed, "seed of the run (training.seed)"},
    {"--model", &TrainOptions::model,
     "policy file to write (default OUT/<scenario>_<algo>.policy)"},
    {"--max-episodes", &TrainOptions::max_episodes, "episode limit (training.max_episodes)"},
    {"--max-minutes", &TrainOptions::max_minutes,
     "wall-clock limit in minutes, 0: none (training.max_wall_seconds / 60)"},
    {"--update-every", &TrainOptions::update_every,
     "env steps between update rounds (training.update_every)"},
    {"--updates-per-round", &TrainOptions::updates_per_round,
     "updates per round (training.updates_per_round)"},
    {"--batch", &TrainOptions::batch, "minibatch size (training.batch_size)"},
    {"--threads", &TrainOptions::threads,
     "1 or 2: SAC's twin critics updated in parallel, same results (training.update_threads)"},
    {"--n-step", &TrainOptions::n_step,
     "n-step returns: transitions span n env steps, 1: one-step TD (training.n_step)"},
    {"--curriculum-episodes", &TrainOptions::curriculum_episodes,
     "leader: episodes over which the start radius grows to the env's, 0: off "
     "(training.curriculum_episodes)"},
    {"--curriculum-start-radius", &TrainOptions::curriculum_start_radius,
     "m, the curriculum's first start radius (training.curriculum_start_radius)"},
    {"--actor-lr", &TrainOptions::actor_lr,
     "actor learning rate of every algorithm, > 0 (agent.<algo>.actor_learning_rate)"},
    {"--critic-lr", &TrainOptions::critic_lr,
     "critic learning rate of every algorithm, > 0 (agent.<algo>.critic_learning_rate)"},
    {"--stop-score", &TrainOptions::stop_score,
     "evaluation mean that stops training (training.stop_score; default Table 4.4)"},
    {"--checkpoint-every", &TrainOptions::checkpoint_every,
     "episodes, 0: only at end (training.checkpoint_every)"},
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

constexpr EnumNames<agents::TrainOutcome, 4> kOutcomeNames{{{
    {agents::TrainOutcome::kThresholdReached, "threshold_reached"},
    {agents::TrainOutcome::kEpisodeLimit, "episode_limit"},
    {agents::TrainOutcome::kWallTimeLimit, "wall_time_limit"},
    {agents::TrainOutcome::kInterrupted, "interrupted"},
}}};

std::string_view OutcomeName(agents::TrainOutcome outcome) {
  return kOutcomeNames.Name(outcome);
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
  if (o.out && o.out->empty()) {
    throw UsageError("--out: expected a directory, got an empty path");
  }
  if (o.model && o.model->empty()) {
    throw UsageError("--model: expected a file name, got an empty path");
  }
  if (o.resume && o.resume->empty()) {
    throw UsageError("--resume: expected a checkpoint file, got an empty path");
  }
  if (o.warm_start && o.warm_start->empty()) {
    throw UsageError("--warm-start: expected a checkpoint file, got an empty path");
  }
  if (o.warm_start && o.resume) {
    throw UsageError(
        "--warm-start and --resume exclude each other (--resume continues a run, --warm-start "
        "starts a new one from another run's agent)");
  }
  if (o.force && o.resume) {
    throw UsageError(
        "--force and --resume exclude each other (--resume continues the run in "
        "--out, --force replaces it)");
  }
  // The flags given override the scenario's training and agent sections (Table 4.4 / 4.3 where
  // it is silent), and the result is checked as a scenario file is: one set of ranges.
  Scenario trained = scenario;
  agents::TrainerConfig& t = trained.training.trainer;
  if (o.stop_score) trained.training.stop_score = *o.stop_score;
  if (o.seed) t.seed = *o.seed;
  if (o.max_episodes) t.max_episodes = *o.max_episodes;
  if (o.max_minutes) t.max_wall_seconds = 60.0 * *o.max_minutes;
  if (o.update_every) t.update_every = *o.update_every;
  if (o.updates_per_round) t.updates_per_round = *o.updates_per_round;
  if (o.batch) t.batch_size = *o.batch;
  if (o.threads) t.update_threads = *o.threads;
  if (o.curriculum_episodes) t.curriculum_episodes = *o.curriculum_episodes;
  if (o.n_step) t.n_step = *o.n_step;
  if (o.curriculum_start_radius) t.curriculum_start_radius = *o.curriculum_start_radius;
  if (o.checkpoint_every) t.checkpoint_every = *o.checkpoint_every;
  if (o.no_replay) t.checkpoint_replay = false;
  agents::AgentConfigs& configs = trained.agent.configs;
  for (agents::ActorCriticConfig* common : std::initializer_list<agents::ActorCriticConfig*>{
           &configs.sac, &configs.td3, &configs.ddpg}) {
    if (o.actor_lr) common->actor_learning_rate = *o.actor_lr;
    if (o.critic_lr) common->critic_learning_rate = *o.critic_lr;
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
  // A formation trains one follower per episode among partners (training.partner_policy).
  std::unique_ptr<Env> env = BuildTrainingEnv(trained);
  const std::string stem = scenario.name + "_" + algo;
  const std::filesystem::path out =
      o.out ? std::filesystem::path(*o.out) : std::filesystem::path("runs") / stem;
  // The network initialisation has its own stream so that it does not shift the trainer's.
  std::mt19937_64 init_rng(agents::SplitMix64(config.seed ^ 0x5EEDu));
  std::unique_ptr<agents::Agent> agent = agents::MakeAgent(
      algo, env->observation_space().size(), env->action_space().size(), configs, init_rng);

  const std::filesystem::path model =
      o.model ? std::filesystem::path(*o.model) : out / (stem + ".policy");
  if (o.model) {
    const std::filesystem::path dir = model.parent_path();
    std::error_code ec;
    if (!dir.empty() && !std::filesystem::is_directory(dir, ec)) {
      throw UsageError("--model: directory '" + dir.string() + "' does not exist");
    }
    PrepareOutputFile(model);  // a FIFO or a device is refused before training, not after
  }
  // No output may replace what the run reads (the scenario, its model files, the checkpoint it
  // resumes or starts from) or another output; --resume DIR/checkpoint.rlckpt is continued in
  // place. Checked before --force removes anything.
  CheckDistinctFiles({{"the scenario file", scenario.file},
                      {"encoder.model", trained.encoder.model},
                      {"leader_policy.model", trained.leader_policy.model},
                      {"training.partner_policy", trained.training.partner_policy},
                      {"--resume", o.resume.value_or("")},
                      {"--warm-start", o.warm_start.value_or("")}},
                     {{"--out's checkpoint.rlckpt", out / "checkpoint.rlckpt", "--resume"},
                      {"--out's train_log.csv", out / "train_log.csv"},
                      {"--out's best.policy", out / "best.policy"},
                      {"--out's summary.json", out / "summary.json"},
                      {o.model ? "--model" : "the policy file (default --model)", model}});
  // A resumed run continues in its directory; a new one needs a new or empty one (--force: the
  // earlier run's files are replaced).
  const RunDirectory::Existing existing = o.resume  ? RunDirectory::Existing::kReuse
                                          : o.force ? RunDirectory::Existing::kReplace
                                                    : RunDirectory::Existing::kRefuse;
  // Only this run's own files: an input policy kept in --out (a partner or leader policy) stays.
  RunDirectory directory(out, "--out", existing,
                         {"train_log.csv", "checkpoint.rlckpt", "best.policy", "summary.json",
                          stem + ".policy", "snapshot_ep*"});

  agents::TrainerOutput output;
  output.log_csv = out / "train_log.csv";
  output.checkpoint = out / "checkpoint.rlckpt";
  output.best_policy = out / "best.policy";
  output.progress = !o.quiet;
  if (o.snapshots) output.snapshot_dir = out;
  agents::Trainer trainer(*env, *agent, config, output);
  // The whole task (reward, world, agent and training settings), so that --resume continues only
  // the run it was written by.
  trainer.SetScenario(TrainingScenarioText(trained, algo), o.allow_scenario_change);
  // The start curriculum (training.curriculum_*) is the leader env's config: the trainer tells
  // the env each episode (EnvBase::SetTrainingEpisode), its evaluation env keeps the full disc.
  if (o.warm_start) {
    try {
      trainer.WarmStart(*o.warm_start);
    } catch (const agents::CheckpointError& e) {
      throw UsageError(std::string("--warm-start: ") + e.what());
    }
    std::cerr << "train: the agent starts from " << *o.warm_start << "\n";
  }
  if (o.resume) {
    agents::Trainer::ResumeReport report;
    try {
      report = trainer.Resume(*o.resume);
    } catch (const agents::ScenarioChangeError& e) {
      throw UsageError(std::string("--resume: ") + e.what() +
                       "; resume with the scenario and options it was trained with, or pass "
                       "--allow-scenario-change to continue it on this one");
    } catch (const agents::CheckpointError& e) {
      throw UsageError(std::string("--resume: ") + e.what());
    }
    if (report.scenario.empty()) {
      std::cerr << "train: warning: --resume: " << *o.resume
                << " holds no scenario (written before checkpoints kept it); it is continued on "
                   "the assumption that this is the scenario it was trained on\n";
    } else if (!report.difference.empty()) {
      std::cerr << "train: warning: --allow-scenario-change: " << *o.resume
                << " was trained on another scenario (first difference at " << report.difference
                << "); it is continued on this one\n";
    }
    std::cerr << "train: resumed " << *o.resume << " at episode " << trainer.episodes() << ", step "
              << trainer.total_steps() << "\n";
  }
  directory.Keep();
  const InterruptGuard interrupt;
  const agents::TrainResult result = trainer.Run(&InterruptGuard::flag());

  agent->SavePolicy(model);
  const double wall = trainer.log().empty() ? 0.0 : trainer.log().back().wall_time;
  // %.10g: the summary is for reading, not for reading back bit-exactly.
  constexpr int kDigits = 10;
  JsonObjectWriter json;
  json.String("scenario", scenario.name)
      .String("algorithm", algo)
      .Integer("seed", config.seed)
      .String("outcome", OutcomeName(result.outcome))
      .Integer("episodes", result.episodes)
      .Integer("steps", result.steps)
      .Number("stop_score", config.stop_score, kDigits)
      .Number("last_eval_score", result.last_eval_score, kDigits)
      .Integer("threshold_episode", result.threshold_episode)
      .Number("threshold_wall_time_s", result.threshold_wall_time, kDigits)
      .Number("wall_time_s", wall, kDigits)
      .Integer("batch_size", config.batch_size)
      .Integer("update_every", config.update_every)
      .Integer("updates_per_round", config.updates_per_round)
      .Integer("update_threads", config.update_threads)
      .Integer("curriculum_episodes", config.curriculum_episodes)
      .Integer("n_step", config.n_step)
      .Integer("update_after", config.update_after)
      .Number("curriculum_start_radius", config.curriculum_start_radius, kDigits)
      .String("warm_start", o.warm_start.value_or(""))
      .String("load_average_at_end", LoadAverage())
      .String("model", model.string());
  WriteFileAtomically(out / "summary.json", json.Text());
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
  TrainOptions& o = *options;
  cmd->add_flag("--force", o.force,
                "replace the outputs of an earlier training in --out (otherwise a directory that "
                "holds files is refused)");
  for (const OptionalFlag& f : kOptionalFlags) {
    std::visit(
        [&](auto member) {
          auto* value = &(o.*member);
          using T = typename std::remove_reference_t<decltype(*value)>::value_type;
          cmd->add_option_function<T>(
              f.flag, [value](const T& v) { *value = v; }, f.help);
        },
        f.member);
  }
  cmd->add_flag("--no-replay-checkpoint", o.no_replay,
                "leave the replay buffer out of checkpoints (smaller; resume is then inexact)");
  cmd->add_flag("--allow-scenario-change", o.allow_scenario_change,
                "let --resume continue a checkpoint trained on another scenario (another "
                "reward, world, agent or training setting; refused otherwise)");
  cmd->add_flag("--quiet", o.quiet, "no progress output");
  cmd->add_flag("--snapshots", o.snapshots,
                "keep the policy of every checkpoint as OUT/snapshot_ep<N>.policy (to choose one "
                "afterwards by a larger evaluation)");
  cmd->callback([options] { RunTrain(*options); });
}

}  // namespace rlnav::tools
