#include "rlnav/eval/episode_runner.h"

#include <array>
#include <filesystem>
#include <memory>
#include <numbers>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "rlnav/env/formation_env.h"
#include "rlnav/env/leader_env.h"
#include "rlnav/env/navigation_env.h"
#include "rlnav/env/nearest_rows_encoder.h"
#include "rlnav/env/world.h"
#include "rlnav/io/file_io.h"

namespace rlnav {
namespace {

// Drives at full force and turns by the heading's sine: a deterministic policy that counts its
// resets and remembers whether it was given an edge reading.
class SteerPolicy final : public Policy {
 public:
  void Act(const PolicyInput& input, Eigen::Ref<Eigen::VectorXd> action) override {
    saw_edges = saw_edges || input.edges != nullptr;
    action << 1.0, -2.0 * input.observation[5];  // a_T outside [-1, 1]: the env clips it
  }
  void Reset() override { ++resets; }
  int resets = 0;
  bool saw_edges = false;
};

class ZeroPolicy final : public Policy {
 public:
  void Act(const PolicyInput&, Eigen::Ref<Eigen::VectorXd> action) override { action.setZero(); }
  void Reset() override { ++resets; }
  int resets = 0;
};

std::shared_ptr<const ObservationEncoder> Encoder() {
  return std::make_shared<NearestRowsEncoder>(10, 5, 10.0);
}

TEST(RunEpisode, RecordsASingleAgentEpisodeAsAHandWrittenLoopDoes) {
  NavigationEnv env;
  const std::array<Pose2, 1> start{Pose2{1.5, 0.5, 2.0}};
  SteerPolicy policy;
  EpisodeRecorder recorder;
  std::vector<int> observed_agents;
  std::vector<double> observed_rewards;
  const EpisodeRecord record =
      RunEpisode(env, policy, 7, start, recorder,
                 [&](int agent, const Eigen::VectorXd&, const Eigen::VectorXd& action,
                     const StepResult& step) {
                   observed_agents.push_back(agent);
                   observed_rewards.push_back(step.reward);
                   EXPECT_EQ(action.size(), 2);  // as the policy gave it, before clipping
                 });
  EXPECT_EQ(policy.resets, 1);
  EXPECT_FALSE(policy.saw_edges);  // navigation has no sensor

  // The same episode by hand: reset from the start, step with the same policy, record.
  env.SetNextStart(start[0]);
  ResetResult reset;
  env.ResetInto(7, &reset);
  EpisodeRecorder by_hand;
  by_hand.Begin(*env.world(), reset.info, "navigation", 7);
  Eigen::VectorXd obs = reset.observation, action(2);
  SteerPolicy again;
  StepResult step;
  std::vector<double> rewards;
  do {
    again.Act(PolicyInput{obs, nullptr}, action);
    env.StepInto(action, &step);
    by_hand.Append(*env.world(), step.info, action);
    rewards.push_back(step.reward);
    obs = step.observation;
  } while (!step.terminated && !step.truncated);
  const EpisodeRecord& expected = by_hand.record();

  ASSERT_EQ(record.num_steps(), expected.num_steps());
  EXPECT_EQ(record.env, "navigation");
  EXPECT_EQ(record.seed, std::optional<std::uint64_t>(7));
  EXPECT_EQ(record.reason, expected.reason);
  EXPECT_EQ(record.success, expected.success);
  ASSERT_EQ(record.robots.size(), 1u);
  EXPECT_EQ(record.robots[0].role, RobotRole::kRobot);
  for (int k = 0; k < record.num_steps(); ++k) {
    const RobotSample& a = record.robots[0].samples[static_cast<std::size_t>(k)];
    const RobotSample& b = expected.robots[0].samples[static_cast<std::size_t>(k)];
    ASSERT_EQ(a.x, b.x) << "row " << k;
    ASSERT_EQ(a.theta, b.theta) << "row " << k;
    ASSERT_EQ(a.a_torque, b.a_torque) << "row " << k;
    ASSERT_LE(std::abs(a.a_torque), 1.0);
  }
  EXPECT_EQ(record.robots[0].samples[0].x, 1.5);  // from the fixed start
  EXPECT_EQ(observed_rewards, rewards);
  EXPECT_EQ(observed_agents, std::vector<int>(rewards.size(), 0));
}

TEST(RunEpisode, GivesEachPolicyItsAgentsEdgeReading) {
  LeaderConfig c;
  LeaderEnv env(c, Encoder());
  SteerPolicy policy;
  EpisodeRecorder recorder;
  const EpisodeRecord record = RunEpisode(env, policy, 3, {}, recorder);
  EXPECT_TRUE(policy.saw_edges);
  EXPECT_EQ(record.robots[0].role, RobotRole::kLeader);
  EXPECT_LE(record.num_steps(), c.max_steps + 1);
}

TEST(RunEpisode, RunsAFormationWithOnePolicyPerFollowerUntilEveryoneIsDone) {
  FormationConfig c;
  c.follower.leader.world.obstacles.clear();
  c.follower.leader.obstacle_jitter = 0.0;
  c.max_steps = 40;
  FormationEnv env(c, Encoder(), [] { return std::make_unique<ZeroPolicy>(); });
  ZeroPolicy a, b;
  Policy* const policies[] = {&a, &b};
  EpisodeRecorder recorder;
  std::vector<int> steps_of(2, 0);
  const EpisodeRecord record =
      RunEpisode(env, policies, 5, {}, recorder,
                 [&](int agent, const Eigen::VectorXd&, const Eigen::VectorXd&, const StepResult&) {
                   ++steps_of[static_cast<std::size_t>(agent)];
                 });
  EXPECT_EQ(a.resets, 1);
  EXPECT_EQ(b.resets, 1);
  // Idle followers behind an idle leader: nobody reaches anything, the step limit ends it.
  EXPECT_EQ(record.num_steps(), c.max_steps + 1);
  EXPECT_EQ(steps_of, std::vector<int>(2, c.max_steps));
  EXPECT_EQ(record.reason, TerminationReason::kTimeLimit);
  EXPECT_FALSE(record.success);
  ASSERT_EQ(record.robots.size(), 3u);
  EXPECT_EQ(record.env, "formation");
  EXPECT_FALSE(record.robots[0].agent);  // the leader is driven by the env
  EXPECT_EQ(record.robots[1].role, RobotRole::kFollower);
  EXPECT_EQ(record.robots[2].name, "follower_2");
}

TEST(RunEpisode, AFormationThatCompletesIsARecordedSuccess) {
  FormationConfig c;
  c.follower.leader.world.obstacles.clear();
  c.follower.leader.obstacle_jitter = 0.0;
  FormationEnv env(c, Encoder(), [] { return std::make_unique<ZeroPolicy>(); });
  // Leader parked at the goal, both followers 1 cm from their slots: complete at the first step.
  const std::array<Pose2, 3> start{Pose2{0.05, 0.0, 0.0}, Pose2{-0.96, 0.75, 0.0},
                                   Pose2{-0.95, -0.75, 0.0}};
  ZeroPolicy a, b;
  Policy* const policies[] = {&a, &b};
  EpisodeRecorder recorder;
  const EpisodeRecord record = RunEpisode(env, policies, 1, start, recorder);
  EXPECT_EQ(record.num_steps(), 2);
  EXPECT_TRUE(record.success);
  EXPECT_EQ(record.reason, TerminationReason::kSuccess);
}

TEST(RunEpisode, RejectsAPolicyCountOtherThanTheAgentsAndABadStart) {
  FormationEnv env(FormationConfig{}, Encoder(), [] { return std::make_unique<ZeroPolicy>(); });
  ZeroPolicy a;
  EpisodeRecorder recorder;
  EXPECT_THROW(RunEpisode(env, a, 1, {}, recorder), std::invalid_argument);
  NavigationEnv navigation;
  const std::array<Pose2, 2> two{Pose2{1.0, 0.0, 0.0}, Pose2{0.0, 1.0, 0.0}};
  EXPECT_THROW(RunEpisode(navigation, a, 1, two, recorder), std::invalid_argument);
}

// An env with a spec but no world: it cannot be recorded.
class NoWorldEnv final : public Env {
 public:
  NoWorldEnv() {
    spec_.name = "no_world";
    spec_.observation_space = Box::Uniform(1, -1.0, 1.0);
    spec_.action_space = Box::Uniform(2, -1.0, 1.0);
    spec_.robots = {RobotSpec{.name = "robot"}};
    spec_.max_steps = 1;
  }
  const EnvSpec& spec() const override { return spec_; }
  void ResetInto(std::optional<std::uint64_t>, ResetResult* out) override {
    out->observation = Eigen::VectorXd::Zero(1);
  }
  void StepInto(const Eigen::Ref<const Eigen::VectorXd>&, StepResult* out) override {
    out->observation = Eigen::VectorXd::Zero(1);
    out->truncated = true;
  }
  std::unique_ptr<Env> Clone() const override { return std::make_unique<NoWorldEnv>(); }

 private:
  EnvSpec spec_;
};

TEST(RunEpisode, AnEnvWithoutAWorldIsAClearError) {
  NoWorldEnv env;
  ZeroPolicy a;
  EpisodeRecorder recorder;
  try {
    RunEpisode(env, a, 1, {}, recorder);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'no_world' has no world"), std::string::npos) << e.what();
  }
}

// A short navigation episode (zero actions from 1 m off the goal) to write.
EpisodeRecord ShortRecord() {
  NavigationEnv env;
  ZeroPolicy a;
  EpisodeRecorder recorder;
  const std::array<Pose2, 1> start{Pose2{1.0, 0.0, std::numbers::pi}};
  return RunEpisode(env, a, 2, start, recorder);
}

TEST(WriteRecordAtomically, WritesTheRecordDirectoryWholeAndRefusesAnExistingOne) {
  const EpisodeRecord record = ShortRecord();
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / "episode_runner_test_record";
  std::filesystem::remove_all(dir);
  WriteRecordAtomically(record, dir);
  const EpisodeRecord back = ReadEpisodeRecord(dir);
  EXPECT_EQ(back.num_steps(), record.num_steps());
  EXPECT_EQ(back.robots[0].samples.back().x, record.robots[0].samples.back().x);
  EXPECT_ANY_THROW(WriteRecordAtomically(record, dir));  // the directory exists
  EXPECT_EQ(ReadEpisodeRecord(dir).num_steps(), record.num_steps());
  std::filesystem::remove_all(dir);
}

TEST(WriteRecordAtomically, WritesExtraFilesWithTheRecordAndRefusesNamesOutsideIt) {
  const EpisodeRecord record = ShortRecord();
  const std::filesystem::path root =
      std::filesystem::path(::testing::TempDir()) / "episode_runner_test_extra";
  std::filesystem::remove_all(root);
  std::filesystem::create_directories(root);
  const RecordFile notes{"notes.txt", "a,b\n1,2\n"};
  WriteRecordAtomically(record, root / "ep000", std::span(&notes, 1));
  EXPECT_EQ(ReadTextFile(root / "ep000" / "notes.txt"), notes.contents);
  EXPECT_EQ(ReadEpisodeRecord(root / "ep000").num_steps(), record.num_steps());
  for (const char* bad : {"", "../escape.csv", "sub/x.csv", "..", "episode.csv", "robots.csv"}) {
    const RecordFile file{bad, "x"};
    EXPECT_THROW(WriteRecordAtomically(record, root / "ep001", std::span(&file, 1)),
                 std::invalid_argument)
        << bad;
  }
  // Nothing of the refused writes is left: no ep001, no temporary, no escaped file.
  std::vector<std::string> entries;
  for (const auto& e : std::filesystem::directory_iterator(root))
    entries.push_back(e.path().filename().string());
  EXPECT_EQ(entries, std::vector<std::string>{"ep000"});
  std::filesystem::remove_all(root);
}

}  // namespace
}  // namespace rlnav
