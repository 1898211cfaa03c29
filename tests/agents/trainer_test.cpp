#include "rlnav/agents/trainer.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <random>
#include <utility>

#include <gtest/gtest.h>

#include "point_env.h"
#include "rlnav/agents/ddpg.h"
#include "rlnav/agents/factory.h"
#include "rlnav/agents/sac.h"
#include "rlnav/io/archive.h"
#include "rlnav/io/csv.h"
#include "scratch_dir.h"

namespace rlnav::agents {
namespace {

namespace fs = std::filesystem;
using testing::AverageReturn;
using testing::PointEnv;

class TrainerTest : public test::ScratchDirTest {
 protected:
};

AgentConfigs TinyConfigs() {
  AgentConfigs c;
  c.sac.hidden = c.td3.hidden = c.ddpg.hidden = {16, 16};
  c.sac.target_entropy = -1.0;
  c.sac.actor_learning_rate = c.td3.actor_learning_rate = c.ddpg.actor_learning_rate = 1e-3;
  return c;
}

TrainerConfig TinyTrainer() {
  TrainerConfig t;
  t.max_episodes = 12;
  t.batch_size = 32;
  t.replay_capacity = 10000;
  t.warmup_actions = 40;
  t.eval_every = 4;
  t.eval_episodes = 2;
  t.stop_score = 1e9;
  t.average_window = 5;
  t.checkpoint_every = 0;
  t.seed = 7;
  return t;
}

// Everything but the wall time, bit for bit.
void ExpectSameLog(const std::vector<EpisodeLog>& a, const std::vector<EpisodeLog>& b) {
  ASSERT_EQ(a.size(), b.size());
  auto same = [](double x, double y) { return (std::isnan(x) && std::isnan(y)) || x == y; };
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].episode, b[i].episode);
    EXPECT_EQ(a[i].steps, b[i].steps);
    EXPECT_TRUE(same(a[i].reward, b[i].reward)) << i;
    EXPECT_TRUE(same(a[i].running_average, b[i].running_average)) << i;
    EXPECT_TRUE(same(a[i].eval_score, b[i].eval_score)) << i;
    EXPECT_TRUE(same(a[i].q0, b[i].q0)) << i;
    EXPECT_TRUE(same(a[i].critic_loss, b[i].critic_loss)) << i;
    EXPECT_TRUE(same(a[i].actor_loss, b[i].actor_loss)) << i;
    EXPECT_TRUE(same(a[i].alpha, b[i].alpha)) << i;
  }
}

void ExpectSameParameters(const nn::Sequential<float>& a, const nn::Sequential<float>& b) {
  ASSERT_EQ(a.parameters().size(), b.parameters().size());
  for (std::size_t k = 0; k < a.parameters().size(); ++k)
    EXPECT_EQ(a.parameters()[k]->value, b.parameters()[k]->value) << k;
}

// The trainer's state is one struct whose checkpoint entries are fixed: the 12 doubles of
// "trainer/episode" in their documented order (docs/agents.md), the log as 10 doubles per row.
TEST_F(TrainerTest, TrainerStateWritesItsDocumentedEntriesAndReadsThemBack) {
  TrainerState s{
      .env = "point",
      .observation_dim = 1,
      .seed = 42,
      .scenario = "env: point\n",
      .rng = std::mt19937_64(5),
      .total_steps = 77,
      .log = {{.episode = 1, .steps = 20, .reward = -3.5, .running_average = -3.5, .q0 = 0.25}},
      .in_episode = true,
      .episode_actions = {0.5, -0.25},
      .episode_reward = 1.5,
      .episode_q0 = 2.5,
      .critic_loss_sum = 3.5,
      .actor_loss_sum = 4.5,
      .critic_loss_count = 6,
      .actor_loss_count = 7,
      .last_alpha = 0.125,
      .best_eval = 9.5,
      .wall_time = 10.5,
      .last_eval_score = 11.5,
      .threshold_episode = 12,
      .threshold_wall_time = 13.5};
  s.rng.discard(3);
  ArchiveWriter out;
  s.Save(out);
  const ArchiveReader in = ArchiveReader::Parse(out.Bytes(), "mem");
  std::vector<double> episode(12);
  in.GetDoubles("trainer/episode", episode);
  EXPECT_EQ(episode,
            (std::vector<double>{1.5, 2.5, 3.5, 4.5, 6, 7, 0.125, 9.5, 10.5, 11.5, 12, 13.5}));
  EXPECT_EQ(in.GetString("trainer/seed"), "42");
  EXPECT_EQ(in.GetString("trainer/scenario"), "env: point\n");
  EXPECT_EQ(in.DoubleCount("trainer/log"), 10u);
  EXPECT_EQ(in.GetInt("trainer/in_episode"), 1);

  const TrainerState back = TrainerState::Load(in);
  EXPECT_EQ(back.env, "point");
  EXPECT_EQ(back.seed, std::optional<std::uint64_t>(42));
  EXPECT_EQ(back.scenario, "env: point\n");
  EXPECT_EQ(back.rng, s.rng);
  EXPECT_EQ(back.total_steps, 77);
  ASSERT_EQ(back.log.size(), 1u);
  EXPECT_EQ(back.log[0].steps, 20);
  EXPECT_EQ(back.log[0].q0, 0.25);
  EXPECT_TRUE(back.in_episode);
  EXPECT_EQ(back.episode_actions, s.episode_actions);
  EXPECT_EQ(back.actor_loss_count, 7);
  EXPECT_EQ(back.threshold_episode, 12);
  EXPECT_EQ(back.threshold_wall_time, 13.5);
  ArchiveWriter again;
  back.Save(again);
  EXPECT_EQ(again.Bytes(), out.Bytes());
}

// A trainer of `algo` (TinyConfigs) on its own PointEnv, networks initialised from `init_seed`.
struct PointRun {
  PointRun(const char* algo, const TrainerConfig& config, std::uint64_t init_seed,
           TrainerOutput output = {})
      : init(init_seed),
        agent(MakeAgent(algo, 1, 1, TinyConfigs(), init)),
        trainer(env, *agent, config, std::move(output)) {}
  PointEnv env;
  std::mt19937_64 init;
  std::unique_ptr<Agent> agent;
  Trainer trainer;
};

// Trains `algo` (networks from seed 11) until the stop flag is set after env step `stop_at`, with
// the checkpoint going to `checkpoint`; `hook`, if given, is the episode hook. Returns the steps.
std::int64_t RunUntilStopped(const char* algo, const TrainerConfig& config, long stop_at,
                             const fs::path& checkpoint,
                             std::function<void(PointRun&, long)> hook = {}) {
  TrainerOutput output;
  output.checkpoint = checkpoint;
  PointRun run(algo, config, 11, output);
  std::atomic<bool> stop{false};
  run.env.StopAfter(stop_at, &stop);
  if (hook) run.trainer.SetEpisodeHook([&run, &hook](long episode) { hook(run, episode); });
  const TrainResult result = run.trainer.Run(&stop);
  EXPECT_EQ(result.outcome, TrainOutcome::kInterrupted);
  return result.steps;
}

// An interrupted (mid-episode, via the stop flag) and resumed run equals an uninterrupted one.
TEST_F(TrainerTest, ResumedRunEqualsUninterruptedRunStepForStep) {
  for (const char* algo : {"sac", "td3", "ddpg"}) {
    SCOPED_TRACE(algo);
    PointRun a(algo, TinyTrainer(), 11);
    const TrainResult ra = a.trainer.Run();
    EXPECT_EQ(ra.outcome, TrainOutcome::kEpisodeLimit);
    EXPECT_EQ(ra.steps, 12 * 20);

    // Interrupted at step 133: in episode 7, after the warm-up and with updates running.
    const fs::path checkpoint = dir_ / (std::string(algo) + ".rlckpt");
    EXPECT_EQ(RunUntilStopped(algo, TinyTrainer(), 133, checkpoint), 133);
    PointRun c(algo, TinyTrainer(), 999);  // different init: everything from the checkpoint
    c.trainer.Resume(checkpoint);
    EXPECT_EQ(c.trainer.total_steps(), 133);
    const TrainResult rc = c.trainer.Run();
    EXPECT_EQ(rc.steps, ra.steps);
    ExpectSameLog(a.trainer.log(), c.trainer.log());
    ExpectSameParameters(a.agent->actor(), c.agent->actor());
  }
}

// The episode hook sees every episode's 0-based index before its reset, and a resumed run calls
// it again for the episode it replays, so a schedule of the episode alone resumes exactly.
TEST_F(TrainerTest, EpisodeHookRunsBeforeEveryResetAndAgainForAResumedEpisode) {
  std::vector<long> seen;
  const fs::path checkpoint = dir_ / "hook.rlckpt";
  // Stopped inside episode 7 (index 6): 20 steps per episode.
  RunUntilStopped("sac", TinyTrainer(), 133, checkpoint, [&seen](PointRun& run, long episode) {
    seen.push_back(episode);
    EXPECT_EQ(run.env.resets(), episode);  // called before the reset of that episode
    // ... and the env was told the episode first (EnvBase::SetTrainingEpisode: the leader's
    // start curriculum follows it).
    EXPECT_EQ(run.env.training_episodes().back(), episode);
  });
  EXPECT_EQ(seen, (std::vector<long>{0, 1, 2, 3, 4, 5, 6}));
  seen.clear();
  PointRun resumed("sac", TinyTrainer(), 11);
  Trainer& t = resumed.trainer;
  t.SetEpisodeHook([&seen](long episode) { seen.push_back(episode); });
  t.Resume(checkpoint);
  t.Run();
  EXPECT_EQ(seen, (std::vector<long>{6, 7, 8, 9, 10, 11}));
  EXPECT_EQ(resumed.env.training_episodes(), seen);
}

// n-step returns: every stored transition spans min(n, steps to the episode's end) steps, its
// reward is the discounted sum of those rewards and s' the observation after them; a resumed
// n-step run equals an uninterrupted one.
TEST_F(TrainerTest, NStepTransitionsSpanTheWindowAndResumeExactly) {
  TrainerConfig tc = TinyTrainer();
  tc.n_step = 3;
  tc.max_episodes = 2;
  PointRun run("sac", tc, 11);
  Trainer& t = run.trainer;
  t.Run();
  ASSERT_EQ(t.replay().size(), 40);  // one transition per env step, 2 episodes of 20
  // Episode 1's transitions: the window length, then each sum against the env's own rewards.
  const double g = run.agent->discount();
  Batch b;
  std::vector<double> r(20), x(21);
  for (int i = 0; i < 20; ++i) {
    t.replay().Get(i, &b);
    EXPECT_EQ(b.steps(0, 0), i <= 17 ? 3.0f : static_cast<float>(20 - i)) << i;
    EXPECT_EQ(b.terminals(0, 0), 0.0f);  // PointEnv only truncates
    x[static_cast<std::size_t>(i)] = b.observations(0, 0);
  }
  // PointEnv's reward is -x'^2 of the state after the step: recompute each window's sum from the
  // stored starting states (x_{t+1} is the start of transition t+1) and the episode's last s'.
  t.replay().Get(19, &b);
  x[20] = b.next_observations(0, 0);
  for (int i = 0; i < 20; ++i)
    r[static_cast<std::size_t>(i)] = -static_cast<double>(x[static_cast<std::size_t>(i) + 1]) *
                                     static_cast<double>(x[static_cast<std::size_t>(i) + 1]);
  for (int i = 0; i < 20; ++i) {
    t.replay().Get(i, &b);
    const int m = std::min(3, 20 - i);
    double want = 0.0;
    for (int k = 0; k < m; ++k)
      want += std::pow(g, k) * r[static_cast<std::size_t>(i + k)];
    EXPECT_NEAR(b.rewards(0, 0), want, 1e-5 * (1.0 + std::abs(want))) << i;
    EXPECT_EQ(b.next_observations(0, 0), static_cast<float>(x[static_cast<std::size_t>(i + m)]))
        << i;
  }

  // Interrupted mid-window (step 33 = episode 2, step 13) and resumed: the same log and actor.
  tc.max_episodes = 4;
  PointRun a("sac", tc, 11);
  a.trainer.Run();
  const fs::path checkpoint = dir_ / "nstep.rlckpt";
  RunUntilStopped("sac", tc, 33, checkpoint);
  PointRun c("sac", tc, 5);
  c.trainer.Resume(checkpoint);
  c.trainer.Run();
  ExpectSameLog(a.trainer.log(), c.trainer.log());
  ExpectSameParameters(a.agent->actor(), c.agent->actor());
  ASSERT_EQ(a.trainer.replay().size(), c.trainer.replay().size());
  for (std::int64_t i = 0; i < a.trainer.replay().size(); ++i) {
    Batch ba, bc;
    a.trainer.replay().Get(i, &ba);
    c.trainer.replay().Get(i, &bc);
    EXPECT_EQ(ba.rewards, bc.rewards) << i;
    EXPECT_EQ(ba.steps, bc.steps) << i;
  }
}

// Issue 14 item 8: resuming a mid-episode checkpoint under another seed replayed its actions in
// another episode and failed inside the env ("Step called on a finished episode").
TEST_F(TrainerTest, MidEpisodeCheckpointUnderAnotherSeedIsAClearError) {
  const fs::path checkpoint = dir_ / "mid.rlckpt";
  RunUntilStopped("sac", TinyTrainer(), 133, checkpoint);  // in episode 7
  TrainerConfig other_seed = TinyTrainer();
  other_seed.seed = 8;
  PointRun other("sac", other_seed, 11);
  Trainer& t = other.trainer;
  try {
    t.Resume(checkpoint);
    FAIL() << "no error";
  } catch (const CheckpointError& e) {
    EXPECT_EQ(std::string(e.what()),
              checkpoint.string() +
                  ": the checkpoint was written in the middle of an episode of a run with seed 7, "
                  "this run has seed 8; resume with the same seed (--seed 7)");
  }
  // The same seed resumes.
  PointRun same("sac", TinyTrainer(), 11);
  same.trainer.Resume(checkpoint);
  EXPECT_EQ(same.trainer.total_steps(), 133);
}

// The env kind and sizes agree, the task does not: a checkpoint keeps its run's scenario text
// (SetScenario), and Resume refuses another unless allowed, naming the first line that differs.
TEST_F(TrainerTest, ACheckpointOfAnotherScenarioIsRefusedUnlessTheChangeIsAllowed) {
  TrainerConfig tc = TinyTrainer();
  tc.max_episodes = 2;
  const std::string trained = "env: point\nreward:\n  success: 500\n";
  const std::string changed = "env: point\nreward:\n  success: 600\n";
  const fs::path path = dir_ / "ck.rlckpt";
  {
    PointRun run("sac", tc, 11);
    run.trainer.SetScenario(trained);
    run.trainer.Run();
    run.trainer.SaveCheckpoint(path);
  }
  EXPECT_EQ(ArchiveReader::Load(path).GetString("trainer/scenario"), trained);

  PointRun other("sac", tc, 11);
  other.trainer.SetScenario(changed);
  try {
    other.trainer.Resume(path);
    FAIL() << "a checkpoint of another scenario was resumed";
  } catch (const ScenarioChangeError& e) {  // a CheckpointError the caller can tell apart
    EXPECT_EQ(std::string(e.what()),
              path.string() +
                  ": the checkpoint was trained on another scenario (first difference at line "
                  "3: 'success: 500' in the checkpoint, 'success: 600' now)");
  }
  EXPECT_EQ(other.trainer.total_steps(), 0);

  // Allowed: resumed, the difference reported, and the next checkpoint holds this run's text.
  PointRun allowed("sac", tc, 11);
  allowed.trainer.SetScenario(changed, true);
  const Trainer::ResumeReport report = allowed.trainer.Resume(path);
  EXPECT_EQ(report.scenario, trained);
  EXPECT_EQ(report.difference, "line 3: 'success: 500' in the checkpoint, 'success: 600' now");
  EXPECT_EQ(allowed.trainer.episodes(), 2);
  EXPECT_EQ(allowed.trainer.state().scenario, changed);
  allowed.trainer.SaveCheckpoint(dir_ / "again.rlckpt");
  EXPECT_EQ(ArchiveReader::Load(dir_ / "again.rlckpt").GetString("trainer/scenario"), changed);

  // The same text resumes without a difference.
  PointRun same("sac", tc, 11);
  same.trainer.SetScenario(trained);
  EXPECT_TRUE(same.trainer.Resume(path).difference.empty());

  // A checkpoint without a scenario (written before they were kept) still resumes; the report
  // says it holds none.
  const fs::path old = dir_ / "old.rlckpt";
  {
    PointRun run("sac", tc, 11);
    run.trainer.Run();
    run.trainer.SaveCheckpoint(old);
  }
  EXPECT_FALSE(ArchiveReader::Load(old).Has("trainer/scenario"));
  PointRun later("sac", tc, 11);
  later.trainer.SetScenario(changed);
  const Trainer::ResumeReport none = later.trainer.Resume(old);
  EXPECT_TRUE(none.scenario.empty());
  EXPECT_TRUE(none.difference.empty());
  EXPECT_EQ(later.trainer.episodes(), 2);
}

TEST_F(TrainerTest, CorruptedOrMismatchedCheckpointIsRejected) {
  const AgentConfigs configs = TinyConfigs();
  PointEnv env;
  std::mt19937_64 init(1);
  auto agent = MakeAgent("sac", 1, 1, configs, init);
  TrainerConfig tc = TinyTrainer();
  tc.max_episodes = 3;
  Trainer trainer(env, *agent, tc);
  trainer.Run();
  const fs::path path = dir_ / "ck.rlckpt";
  trainer.SaveCheckpoint(path);
  {
    // A flipped byte in the middle fails the checksum.
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(fs::file_size(path) / 2));
    char c = 0;
    f.read(&c, 1);
    f.seekp(static_cast<std::streamoff>(fs::file_size(path) / 2));
    c = static_cast<char>(c ^ 0x10);
    f.write(&c, 1);
  }
  PointEnv env2;
  auto agent2 = MakeAgent("sac", 1, 1, configs, init);
  Trainer other(env2, *agent2, tc);
  try {
    other.Resume(path);
    FAIL() << "corrupted checkpoint accepted";
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("checksum"), std::string::npos) << e.what();
  }
  EXPECT_EQ(other.total_steps(), 0);
  // A truncated file and a checkpoint of another algorithm are rejected too.
  trainer.SaveCheckpoint(path);
  fs::resize_file(path, fs::file_size(path) - 7);
  EXPECT_THROW(other.Resume(path), CheckpointError);
  trainer.SaveCheckpoint(path);
  auto td3 = MakeAgent("td3", 1, 1, configs, init);
  PointEnv env3;
  Trainer wrong(env3, *td3, tc);
  EXPECT_THROW(wrong.Resume(path), CheckpointError);
  // A train_apex learner's checkpoint (apex/... entries, no trainer state) names what takes it.
  {
    ArchiveWriter apex;
    apex.PutString("kind", "rlnav-checkpoint");
    apex.PutInt("trainer/observation_dim", 1);
    apex.PutInt("trainer/has_replay", 0);
    apex.PutInt("apex/updates", 5);
    apex.Save(path);
  }
  try {
    other.Resume(path);
    FAIL() << "train_apex checkpoint accepted";
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("a train_apex checkpoint (it has apex/... entries and no "
                                         "trainer state): continue it with "
                                         "rlnav.distributed.train_apex(..., resume=True)"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(other.total_steps(), 0);
}

// A warm start takes the agent of another run's checkpoint (its networks, optimisers and alpha)
// and nothing of that run's trainer: episodes, replay and log start from zero.
TEST_F(TrainerTest, WarmStartTakesTheCheckpointsAgentAndStartsAFreshRun) {
  const AgentConfigs configs = TinyConfigs();
  PointRun a("sac", TinyTrainer(), 11);
  a.trainer.Run();
  const fs::path path = dir_ / "warm.rlckpt";
  a.trainer.SaveCheckpoint(path);
  PointRun b("sac", TinyTrainer(), 999);  // another init
  const auto before = b.agent->actor().parameters()[0]->value;
  ASSERT_NE(before, a.agent->actor().parameters()[0]->value);
  b.trainer.WarmStart(path);
  ExpectSameParameters(a.agent->actor(), b.agent->actor());
  EXPECT_EQ(b.trainer.total_steps(), 0);
  EXPECT_EQ(b.trainer.episodes(), 0);
  EXPECT_EQ(b.trainer.replay().size(), 0);
  EXPECT_TRUE(b.trainer.log().empty());
  // The critics came along too: the same Q for the same input.
  const Eigen::VectorXd o = Eigen::VectorXd::Constant(1, 0.3),
                        u = Eigen::VectorXd::Constant(1, -0.2);
  EXPECT_EQ(a.agent->QValue(o, u), b.agent->QValue(o, u));
  const TrainResult r = b.trainer.Run();
  EXPECT_EQ(r.episodes, 12);
  EXPECT_EQ(r.steps, 12 * 20);

  // Another algorithm's agent, a truncated file and a missing one are refused.
  PointEnv env;
  std::mt19937_64 init(1);
  auto td3 = MakeAgent("td3", 1, 1, configs, init);
  Trainer other(env, *td3, TinyTrainer());
  EXPECT_THROW(other.WarmStart(path), CheckpointError);
  fs::resize_file(path, fs::file_size(path) - 7);
  EXPECT_THROW(b.trainer.WarmStart(path), CheckpointError);
  EXPECT_THROW(b.trainer.WarmStart(dir_ / "missing.rlckpt"), CheckpointError);
}

// update_after holds the updates back until that many env steps, after which they run as
// before: the log's losses are NaN for exactly the episodes without an update.
TEST_F(TrainerTest, UpdateAfterDelaysTheFirstUpdate) {
  for (int after : {0, 100}) {
    SCOPED_TRACE(after);
    TrainerConfig tc = TinyTrainer();  // 20-step episodes, batch 32
    tc.update_after = after;
    tc.max_episodes = 8;
    PointRun run("sac", tc, 11);
    run.trainer.Run();
    const std::vector<EpisodeLog>& log = run.trainer.log();
    ASSERT_EQ(log.size(), 8u);
    // The first update is at the step where both the batch (32) and update_after are reached.
    const long first = std::max<long>(32, after);
    for (const EpisodeLog& row : log) {
      const bool updated = row.episode * 20 >= first;
      EXPECT_EQ(std::isnan(row.critic_loss), !updated) << "episode " << row.episode;
    }
  }
}

TEST_F(TrainerTest, WritesTheTrainingLogWithTheDocumentedColumns) {
  TrainerOutput output;
  output.log_csv = dir_ / "train_log.csv";
  output.best_policy = dir_ / "best.policy";
  TrainerConfig tc = TinyTrainer();
  tc.max_episodes = 8;
  PointRun("ddpg", tc, 1, output).trainer.Run();
  CsvReader csv = CsvReader::Load(output.log_csv);
  const std::vector<std::string> expected = {
      "episode", "steps",       "reward",     "running_average", "eval_score",
      "q0",      "critic_loss", "actor_loss", "alpha",           "wall_time"};
  EXPECT_EQ(csv.header(), expected);
  int rows = 0;
  const int eval = csv.RequireColumn("eval_score");
  const int avg = csv.RequireColumn("running_average");
  double sum = 0.0;
  while (csv.Next()) {
    ++rows;
    sum += csv.FiniteDouble(csv.RequireColumn("reward"));
    // Evaluation only on episodes 4 and 8; empty elsewhere.
    EXPECT_EQ(csv.Field(eval).empty(), rows % 4 != 0) << rows;
    if (rows <= 5) {
      EXPECT_NEAR(csv.FiniteDouble(avg), sum / rows, 1e-9);
    }
  }
  EXPECT_EQ(rows, 8);
  // The best evaluation's policy is loadable and acts like the agent did then.
  auto policy = LoadPolicy(output.best_policy);
  Eigen::VectorXd obs = Eigen::VectorXd::Constant(1, 0.5), action(1);
  policy->Act(PolicyInput{obs, nullptr}, action);
  EXPECT_LE(std::abs(action[0]), 1.0);
}

TEST_F(TrainerTest, SnapshotsKeepThePolicyOfEveryCheckpoint) {
  TrainerOutput output;
  output.checkpoint = dir_ / "checkpoint.rlckpt";
  output.snapshot_dir = dir_;
  TrainerConfig tc = TinyTrainer();
  tc.max_episodes = 9;
  tc.checkpoint_every = 4;
  PointRun run("sac", tc, 1, output);
  run.trainer.Run();
  EXPECT_TRUE(std::filesystem::exists(dir_ / "snapshot_ep4.policy"));
  ASSERT_TRUE(std::filesystem::exists(dir_ / "snapshot_ep8.policy"));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "snapshot_ep9.policy"));  // the end is no period
  // Episode 8's snapshot is the policy of that time: it acts as the final agent does only if
  // nothing was learned in episode 9, which updated it; episode 4's differs from episode 8's.
  Eigen::VectorXd obs = Eigen::VectorXd::Constant(1, 0.5), a4(1), a8(1), now(1);
  LoadPolicy(dir_ / "snapshot_ep4.policy")->Act(PolicyInput{obs, nullptr}, a4);
  LoadPolicy(dir_ / "snapshot_ep8.policy")->Act(PolicyInput{obs, nullptr}, a8);
  run.agent->SavePolicy(dir_ / "final.policy");
  LoadPolicy(dir_ / "final.policy")->Act(PolicyInput{obs, nullptr}, now);
  EXPECT_NE(a4[0], a8[0]);
  EXPECT_NE(a8[0], now[0]);
}

// Seconds-long learning check: SAC on the 1-D point must beat a random policy by far.
TEST_F(TrainerTest, SacLearnsThePointTaskBetterThanRandom) {
  TrainerConfig tc = TinyTrainer();
  tc.max_episodes = 60;  // 1200 steps, about 1150 updates at batch 32
  tc.eval_every = 0;
  PointRun run("sac", tc, 5);
  run.trainer.Run();
  PointEnv eval_env;
  RandomPolicy random(3);
  const double random_return = AverageReturn(eval_env, random, 20);
  const double learned_return = AverageReturn(eval_env, *run.agent, 20);
  // Staying put costs about 20 * E[x^2] = 6.7, random actions more; driving to 0 costs ~1.
  EXPECT_LT(random_return, -5.0);
  EXPECT_GT(learned_return, 0.4 * random_return) << random_return << " " << learned_return;
}

}  // namespace
}  // namespace rlnav::agents
