#include "rlnav/agents/collector.h"

#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "configs.h"
#include "point_env.h"
#include "rlnav/agents/ddpg.h"
#include "rlnav/agents/sac.h"
#include "rlnav/env/navigation_env.h"
#include "scratch_dir.h"

namespace rlnav::agents {
namespace {

using testing::PointEnv;
using testing::WithHidden;

SacAgent MakeSac(int obs, int act, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  return SacAgent(obs, act, WithHidden<SacConfig>({16, 16}), rng);
}

TEST(CollectorTest, OneEnvTakesTheAgentsExploreActionsAndEndsEpisodesLikeTheEnv) {
  SacAgent agent = MakeSac(1, 1, 3);
  const CollectorConfig config{.num_envs = 1, .seed = 77, .random_actions = 0};
  Collector collector(PointEnv(), config);
  collector.SetPolicy(agent.PolicyBytes());
  Transitions t;
  collector.Collect(50, &t);  // 2.5 episodes of 20 steps
  ASSERT_EQ(t.size(), 50);

  PointEnv env;
  ResetResult reset;
  StepResult step;
  env.ResetInto(77, &reset);
  Eigen::VectorXd obs = reset.observation;
  std::mt19937_64 rng(SplitMix64(77));
  Eigen::VectorXd action(1);
  std::vector<double> returns;
  double ret = 0.0;
  for (int k = 0; k < 50; ++k) {
    agent.Explore(obs, rng, action);
    EXPECT_EQ(t.observations(0, k), obs[0]) << k;
    EXPECT_EQ(t.actions(0, k), action[0]) << k;
    env.StepInto(action, &step);
    EXPECT_EQ(t.rewards[k], step.reward) << k;
    EXPECT_EQ(t.next_observations(0, k), step.observation[0]) << k;
    EXPECT_EQ(t.terminated[k], step.terminated) << k;
    EXPECT_EQ(t.truncated[k], step.truncated) << k;
    ret += step.reward;
    obs = step.observation;
    if (step.terminated || step.truncated) {
      returns.push_back(ret);
      ret = 0.0;
      env.ResetInto(std::nullopt, &reset);  // the vector env's autoreset continues the env's RNG
      obs = reset.observation;
    }
  }
  ASSERT_EQ(returns.size(), 2u);
  EXPECT_EQ(t.episode_returns, returns);
  EXPECT_EQ(t.episode_lengths, (std::vector<long>{20, 20}));
  EXPECT_TRUE(t.truncated[19] && t.truncated[39] && !t.truncated[20]);
  // An episode's first observation and action are its first transition's.
  EXPECT_EQ(t.episode_first_observations(0, 1), t.observations(0, 20));
  EXPECT_EQ(t.episode_first_actions(0, 1), t.actions(0, 20));
  EXPECT_EQ(collector.total_steps(), 50);
}

TEST(CollectorTest, TheWarmUpTakesTheFirstTransitionsStepMajorAsUniformActions) {
  SacAgent agent = MakeSac(1, 1, 4);
  const CollectorConfig config{.num_envs = 3, .seed = 5, .random_actions = 4};
  Collector collector(PointEnv(), config);
  collector.SetPolicy(agent.PolicyBytes());
  Transitions t;
  collector.Collect(2, &t);
  collector.Collect(1, &t);  // a second call continues: 9 transitions in all
  ASSERT_EQ(t.size(), 3);

  // The same draws by hand: transitions 0-3 uniform, then the actor, in env order per step.
  std::vector<PointEnv> envs(3);
  std::vector<Eigen::VectorXd> obs(3);
  ResetResult reset;
  StepResult step;
  for (int i = 0; i < 3; ++i) {
    envs[static_cast<std::size_t>(i)].ResetInto(5 + static_cast<std::uint64_t>(i), &reset);
    obs[static_cast<std::size_t>(i)] = reset.observation;
  }
  std::mt19937_64 rng(SplitMix64(5));
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Eigen::VectorXd a(1);
  std::vector<double> actions;
  for (int s = 0; s < 3; ++s) {
    for (int i = 0; i < 3; ++i) {
      const auto u = static_cast<std::size_t>(i);
      if (s * 3 + i < 4) {
        a[0] = uniform(rng);
      } else {
        agent.Explore(obs[u], rng, a);
      }
      actions.push_back(a[0]);
      envs[u].StepInto(a, &step);
      obs[u] = step.observation;
    }
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(t.actions(0, i), actions[static_cast<std::size_t>(6 + i)]) << i;
    EXPECT_EQ(t.next_observations(0, i), obs[static_cast<std::size_t>(i)][0]) << i;
  }
}

TEST(CollectorTest, SameSeedAndWeightsGiveBitEqualTransitionsWhateverTheThreadsAnotherSeedNot) {
  NavigationEnv prototype{NavigationConfig{}};
  SacAgent first = MakeSac(prototype.observation_space().size(), 2, 1);
  SacAgent second = MakeSac(prototype.observation_space().size(), 2, 2);
  auto run = [&](std::uint64_t seed, int threads) {
    Collector c(prototype,
                CollectorConfig{
                    .num_envs = 4, .num_threads = threads, .seed = seed, .random_actions = 100});
    std::vector<Transitions> out(2);
    c.SetPolicy(first.PolicyBytes());
    c.Collect(120, &out[0]);
    c.SetPolicy(second.PolicyBytes());
    c.Collect(120, &out[1]);
    return out;
  };
  const std::vector<Transitions> a = run(9, 1), b = run(9, 2), c = run(10, 1);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(a[k].observations, b[k].observations);
    EXPECT_EQ(a[k].actions, b[k].actions);
    EXPECT_EQ(a[k].rewards, b[k].rewards);
    EXPECT_EQ(a[k].next_observations, b[k].next_observations);
    EXPECT_TRUE((a[k].terminated == b[k].terminated).all());
    EXPECT_EQ(a[k].episode_returns, b[k].episode_returns);
    EXPECT_NE(a[k].actions, c[k].actions);
  }
  // Navigation episodes end in 960 steps of 4 envs, and some by termination (goal, collision or
  // boundary), whose next observation is the final one, not the next episode's first.
  long ended = 0, terminated = 0;
  for (const Transitions& t : a) {
    ended += static_cast<long>(t.episode_returns.size());
    terminated += t.terminated.count();
  }
  EXPECT_GT(ended, 0);
  EXPECT_GT(terminated, 0);
}

TEST(CollectorTest, RefusesPoliciesThatDoNotFitAndActingWithoutOne) {
  Collector collector(PointEnv(), CollectorConfig{.num_envs = 2, .random_actions = 4});
  Transitions t;
  collector.Collect(2, &t);  // the 4 random actions need no policy
  EXPECT_THROW(collector.Collect(1, &t), std::logic_error);
  SacAgent wide = MakeSac(3, 1, 1);
  try {
    collector.SetPolicy(wide.PolicyBytes());
    ADD_FAILURE() << "a policy for 3 observations was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("expected a SAC policy for 1 observations and 1 "
                                         "actions, got a SAC policy for 3 and 1"),
              std::string::npos)
        << e.what();
  }
  std::mt19937_64 rng(1);
  Td3Agent td3(1, 1, WithHidden<Td3Config>({8}), rng);
  EXPECT_THROW(collector.SetPolicy(td3.PolicyBytes()), std::invalid_argument);
  EXPECT_THROW(collector.SetPolicy("not a policy"), CheckpointError);
  EXPECT_THROW(collector.Collect(0, &t), std::invalid_argument);
  EXPECT_THROW(Collector(PointEnv(), CollectorConfig{.num_envs = 0}), std::invalid_argument);
}

TEST(ReplayLearnerTest, StoresTransitionsInOrderAndUpdatesAsAHandWrittenLoop) {
  SacAgent agent = MakeSac(1, 1, 8), reference = MakeSac(1, 1, 8);
  TrainerConfig config;
  config.batch_size = 16;
  config.seed = 21;
  config.replay_capacity = 1000;
  ReplayLearner learner(agent, config);
  Collector collector(PointEnv(), CollectorConfig{.num_envs = 2, .random_actions = 1000});
  Transitions t;
  collector.Collect(5, &t);  // 10 transitions: less than a batch
  t.terminated[3] = true;    // a terminal flag travels too
  learner.Add(t);
  EXPECT_EQ(learner.Update(4).updates, 0);
  collector.Collect(20, &t);
  learner.Add(t);
  const LearnerStats stats = learner.Update(3);
  EXPECT_EQ(stats.updates, 3);
  EXPECT_EQ(learner.updates(), 3);
  EXPECT_TRUE(std::isfinite(stats.critic_loss) && std::isfinite(stats.alpha));
  ASSERT_EQ(learner.replay().size(), 50);
  Batch one;
  learner.replay().Get(3, &one);
  EXPECT_EQ(one.terminals(0, 0), 1.0f);
  learner.replay().Get(10 + 7, &one);
  EXPECT_EQ(one.observations(0, 0), static_cast<float>(t.observations(0, 7)));
  EXPECT_EQ(one.actions(0, 0), static_cast<float>(t.actions(0, 7)));
  EXPECT_EQ(one.rewards(0, 0), static_cast<float>(t.rewards[7]));

  // The same updates by hand: one RNG seeded with config.seed samples and drives the updates.
  std::mt19937_64 rng(21);
  Batch batch;
  for (int k = 0; k < 3; ++k) {
    learner.replay().Sample(16, rng, &batch);
    reference.Update(batch, rng);
  }
  EXPECT_EQ(agent.PolicyBytes(), reference.PolicyBytes());
  EXPECT_THROW(learner.Update(-1), std::invalid_argument);
  Transitions wrong = t;
  wrong.observations.resize(2, t.size());
  EXPECT_THROW(learner.Add(wrong), std::invalid_argument);
}

class ReplayLearnerFileTest : public test::ScratchDirTest {};

TEST_F(ReplayLearnerFileTest, PolicyBytesAreThePolicyFileAndTheCheckpointWarmStartsATrainer) {
  SacAgent agent = MakeSac(1, 1, 12);
  TrainerConfig config;
  config.batch_size = 8;
  ReplayLearner learner(agent, config);
  Collector collector(PointEnv(), CollectorConfig{.num_envs = 1, .random_actions = 100});
  Transitions t;
  collector.Collect(20, &t);
  learner.Add(t);
  learner.Update(5);
  agent.SavePolicy(dir_ / "a.policy");
  std::ifstream file(dir_ / "a.policy", std::ios::binary);
  std::stringstream content;
  content << file.rdbuf();
  EXPECT_EQ(content.str(), agent.PolicyBytes());
  // ParsePolicy of the bytes acts as the agent does.
  std::unique_ptr<ActorPolicy> parsed = ParsePolicy(agent.PolicyBytes(), "bytes");
  Eigen::VectorXd obs(1), a(1), b(1);
  obs << 0.3;
  parsed->Act(PolicyInput{obs, nullptr}, a);
  agent.Act(PolicyInput{obs, nullptr}, b);
  EXPECT_EQ(a, b);

  learner.SaveCheckpoint(dir_ / "apex.rlckpt");
  PointEnv env;
  SacAgent fresh = MakeSac(1, 1, 99);
  ASSERT_NE(fresh.PolicyBytes(), agent.PolicyBytes());
  Trainer trainer(env, fresh, config);
  trainer.WarmStart(dir_ / "apex.rlckpt");
  EXPECT_EQ(fresh.PolicyBytes(), agent.PolicyBytes());
  EXPECT_EQ(fresh.updates(), 5);
}

TEST(EvaluatePolicyTest, IsTheMeanReturnOfDeterministicEpisodesFromConsecutiveSeeds) {
  SacAgent agent = MakeSac(1, 1, 6);
  PointEnv env;
  // testing::AverageReturn runs seeds 100 + i by its own loop.
  EXPECT_EQ(EvaluatePolicy(env, agent, 5, 100), testing::AverageReturn(env, agent, 5));
  EXPECT_NE(EvaluatePolicy(env, agent, 5, 200), testing::AverageReturn(env, agent, 5));
  EXPECT_THROW(EvaluatePolicy(env, agent, 0, 1), std::invalid_argument);
}

}  // namespace
}  // namespace rlnav::agents
