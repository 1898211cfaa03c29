// `rlnav run` end to end: the binary runs a short follower (and formation) scenario and the files
// it writes are read back and checked against each other (records -> metrics.json, images), with
// the run directory rules and the exit codes of bad input.
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "command.h"
#include "rlnav/eval/episode_record.h"
#include "rlnav/eval/metrics.h"
#include "rlnav/io/file_io.h"
#include "rlnav/render/image.h"
#include "scratch_dir.h"

namespace rlnav {
namespace {

namespace fs = std::filesystem;
using test::CommandResult;

const fs::path kScenarios = fs::path(RLNAV_SOURCE_DIR) / "scenarios";

class RunCommandTest : public test::CommandTest {
 protected:
  void SetUp() override {
    ScratchDirTest::SetUp();
    // follower_deploy cut to 80 steps and 3 episodes: a few tenths of a second.
    std::string text = "base: ";
    text += (kScenarios / "follower_deploy.yaml").string();
    text +=
        "\nname: short_follower\ndescription: follower_deploy, 80 steps\n"
        "config: {max_steps: 80}\nevaluation: {episodes: 3, seed: 7}\n";
    WriteFileAtomically(dir_ / "short.yaml", text);
  }
};

TEST_F(RunCommandTest, WritesRecordsImagesAndMetricsThatAgree) {
  const CommandResult run = Run("run short.yaml --policy follow --out out");
  ASSERT_EQ(run.code, 0) << run.err;
  const fs::path out = dir_ / "out";
  // One record per episode, seeds from the scenario's evaluation (seed + i).
  std::vector<EpisodeRecord> records;
  for (int i = 0; i < 3; ++i) {
    const fs::path ep = out / "episodes" / ("ep00" + std::to_string(i));
    ASSERT_TRUE(fs::is_directory(ep)) << ep;
    records.push_back(ReadEpisodeRecord(ep));
    const EpisodeRecord& r = records.back();
    EXPECT_EQ(r.env, "follower");
    ASSERT_TRUE(r.seed.has_value());
    EXPECT_EQ(*r.seed, 7u + static_cast<unsigned>(i));
    ASSERT_EQ(r.robots.size(), 2u);
    EXPECT_EQ(r.robots[0].role, RobotRole::kLeader);
    EXPECT_FALSE(r.robots[0].agent);
    EXPECT_EQ(r.robots[1].role, RobotRole::kFollower);
    EXPECT_LE(r.num_steps(), 81);  // at most max_steps control steps + the reset row
    EXPECT_EQ(r.obstacles.size(), 5u);
  }
  EXPECT_FALSE(fs::exists(out / "episodes" / "ep003"));
  // Not a terminal: progress as plain lines, the last with the total.
  EXPECT_NE(run.err.find("run short_follower: 3/3 episodes"), std::string::npos) << run.err;

  // metrics.json is the follower's aggregate; recompute it from the records by hand.
  const AggregateMetrics m = ReadMetricsJson(out / "metrics.json");
  EXPECT_EQ(m.episodes, 3);
  double reward = 0.0, final_distance = 0.0;
  int successes = 0;
  for (const EpisodeRecord& r : records) {
    const RobotTrack& f = r.robots[1];
    double total = 0.0;
    for (const RobotSample& s : f.samples)
      total += s.reward;
    reward += total / 3.0;
    final_distance += f.samples.back().d_goal / 3.0;
    successes += f.samples.back().reason == TerminationReason::kSuccess ? 1 : 0;
  }
  EXPECT_NEAR(m.reward_mean, reward, 1e-9 * (1.0 + std::abs(reward)));
  EXPECT_NEAR(m.final_distance_mean, final_distance, 1e-12);
  EXPECT_DOUBLE_EQ(m.success_rate, successes / 3.0);
  EXPECT_FALSE(std::isnan(m.tracking_error_mean));  // a follower's metrics

  // The table is printed and saved, the follower (agent) row first, then the scripted leader.
  const std::string table = ReadTextFile(out / "metrics.md");
  EXPECT_NE(run.out.find(table), std::string::npos);
  const std::size_t follower_row = table.find("| follow + shield (follower) | 3 |");
  const std::size_t leader_row = table.find("| leader_sac.policy (leader, env-driven) | 3 |");
  ASSERT_NE(follower_row, std::string::npos) << table;
  ASSERT_NE(leader_row, std::string::npos) << table;
  EXPECT_LT(follower_row, leader_row);

  // Both images decode with the drawn size: 1200 x 900, and 8 stacked panels (x, y, theta, v,
  // omega and the follower's x_rel, y_rel, theta_rel) of 160 px plus 120.
  const render::Image trajectory = render::ReadImage(out / "trajectory.png");
  EXPECT_EQ(trajectory.width, 1200);
  EXPECT_EQ(trajectory.height, 900);
  const render::Image series = render::ReadImage(out / "timeseries.png");
  EXPECT_EQ(series.width, 1200);
  EXPECT_EQ(series.height, 8 * 160 + 120);
  // The scenario as run, loadable.
  EXPECT_NE(ReadTextFile(out / "scenario.yaml").find("name: \"short_follower\""),
            std::string::npos);
}

TEST_F(RunCommandTest, NeverOverwritesARunUnlessForced) {
  ASSERT_EQ(Run("run short.yaml --policy follow --episodes 1 --out out").code, 0);
  const std::string first = ReadTextFile(dir_ / "out" / "metrics.json");
  WriteFileAtomically(dir_ / "out" / "notes.txt", "mine");

  const CommandResult again = Run("run short.yaml --policy follow --episodes 2 --out out");
  EXPECT_EQ(again.code, 2);
  EXPECT_NE(again.err.find("--out: 'out' already holds files; choose another directory or pass "
                           "--force"),
            std::string::npos)
      << again.err;
  EXPECT_EQ(ReadTextFile(dir_ / "out" / "metrics.json"), first);
  EXPECT_FALSE(fs::exists(dir_ / "out" / "episodes" / "ep001"));

  const CommandResult forced = Run("run short.yaml --policy follow --episodes 2 --out out --force");
  ASSERT_EQ(forced.code, 0) << forced.err;
  EXPECT_EQ(ReadMetricsJson(dir_ / "out" / "metrics.json").episodes, 2);
  EXPECT_TRUE(fs::exists(dir_ / "out" / "episodes" / "ep001"));
  EXPECT_EQ(ReadTextFile(dir_ / "out" / "notes.txt"), "mine");  // not ours: left alone

  // An empty directory is fine without --force.
  fs::create_directories(dir_ / "empty");
  EXPECT_EQ(Run("run short.yaml --policy follow --episodes 1 --out empty").code, 0);
}

TEST_F(RunCommandTest, DefaultOutputIsATimeStampedRunDirectory) {
  const CommandResult run = Run("run short.yaml --episodes 1 --no-images");
  ASSERT_EQ(run.code, 0) << run.err;
  std::vector<std::string> dirs;
  for (const auto& entry : fs::directory_iterator(dir_ / "runs"))
    dirs.push_back(entry.path().filename().string());
  ASSERT_EQ(dirs.size(), 1u);
  // short_follower-YYYYmmdd-HHMMSS
  const std::string& name = dirs[0];
  ASSERT_EQ(name.size(), std::string("short_follower-").size() + 15) << name;
  EXPECT_EQ(name.rfind("short_follower-", 0), 0u) << name;
  EXPECT_EQ(name[15 + 8], '-') << name;
  EXPECT_TRUE(fs::exists(dir_ / "runs" / name / "metrics.json"));
  EXPECT_FALSE(fs::exists(dir_ / "runs" / name / "trajectory.png"));  // --no-images
  // The shipped follower model (models/follower_sac.policy) is the best available, inside
  // follower_deploy's follower shield.
  EXPECT_NE(run.out.find("| follower_sac.policy + shield (follower) |"), std::string::npos)
      << run.out;
}

// follower_deploy's follower_shield wraps the follower's policy; --no-shield runs the policy
// alone, and the scenario.yaml of each run says which ran.
TEST_F(RunCommandTest, TheScenariosShieldWrapsTheFollowerAndNoShieldTurnsItOff) {
  const CommandResult on = Run("run short.yaml --episodes 1 --no-images --out on");
  ASSERT_EQ(on.code, 0) << on.err;
  EXPECT_NE(on.out.find("policy follower_sac.policy + shield\n"), std::string::npos) << on.out;
  EXPECT_NE(on.err.find("run: follower_shield replaced "), std::string::npos) << on.err;
  EXPECT_NE(on.err.find(" of the followers' actions (1 follower; --no-shield runs without it)"),
            std::string::npos)
      << on.err;
  EXPECT_NE(ReadTextFile(dir_ / "on" / "scenario.yaml").find("follower_shield:"),
            std::string::npos);
  const CommandResult off = Run("run short.yaml --episodes 1 --no-images --no-shield --out off");
  ASSERT_EQ(off.code, 0) << off.err;
  EXPECT_NE(off.out.find("policy follower_sac.policy\n"), std::string::npos) << off.out;
  EXPECT_NE(off.out.find("| follower_sac.policy (follower) |"), std::string::npos) << off.out;
  EXPECT_EQ(off.err.find("follower_shield"), std::string::npos) << off.err;
  EXPECT_EQ(ReadTextFile(dir_ / "off" / "scenario.yaml").find("follower_shield"),
            std::string::npos);
  // Without a shield in the scenario there is nothing to turn off: the flag changes nothing.
  const CommandResult nav = Run("run navigation --episodes 1 --no-images --no-shield --out nav");
  ASSERT_EQ(nav.code, 0) << nav.err;
  EXPECT_EQ(nav.out.find("shield"), std::string::npos) << nav.out;
}

TEST_F(RunCommandTest, NavigationUsesTheShippedModelAndTheFixedStarts) {
  const CommandResult run = Run("run navigation --episodes 2 --out nav");
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_NE(run.out.find("| navigation_sac.policy (robot) | 2 |"), std::string::npos) << run.out;
  const EpisodeRecord r = ReadEpisodeRecord(dir_ / "nav" / "episodes" / "ep001");
  EXPECT_EQ(*r.seed, 5101u);                    // navigation.yaml: seed 5100
  EXPECT_EQ(r.robots[0].samples[0].x, 1.0580);  // evaluation.starts[1]
  EXPECT_EQ(r.robots[0].samples[0].y, 1.4562);
  // Navigation has no follower panels: x, y, theta, v, omega of 160 px plus 120.
  EXPECT_EQ(render::ReadImage(dir_ / "nav" / "timeseries.png").height, 5 * 160 + 120);
}

TEST_F(RunCommandTest, BadInputExitsTwoNamingWhatAndWhere) {
  WriteFileAtomically(dir_ / "bad.yaml",
                      "env: follower\nconfig:\n  leader:\n    world:\n      obstacles:\n"
                      "        - {center: [1, 1], radius: -0.5}\n");
  const CommandResult bad = Run("run bad.yaml --out bad_run");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("bad.yaml:6:36: config.leader.world.obstacles[0].radius: expected "
                         "0.001 <= value <= 10000000 (m), got -0.5"),
            std::string::npos)
      << bad.err;
  EXPECT_FALSE(fs::exists(dir_ / "bad_run"));

  const CommandResult policy = Run("run short.yaml --policy teleport --out p");
  EXPECT_EQ(policy.code, 2);
  EXPECT_NE(policy.err.find("--policy: 'teleport' is neither one of go-to-goal, apf, dwa, "
                            "follow, random nor a policy file"),
            std::string::npos)
      << policy.err;
  const CommandResult size = Run("run short.yaml --policy navigation_sac.policy --out p");
  EXPECT_EQ(size.code, 2);
  EXPECT_NE(size.err.find("takes a 6-value observation, the env gives 26"), std::string::npos)
      << size.err;
  EXPECT_EQ(Run("run no_such_scenario").code, 2);
  EXPECT_EQ(Run("run short.yaml --episodes 0 --out p").code, 2);
  EXPECT_FALSE(fs::exists(dir_ / "p"));
}

TEST_F(RunCommandTest, PolicyIsGivenOnceForEveryAgentOrOncePerAgent) {
  // The leader-agent triangle: the leader observes 22 values, the followers 26 each.
  std::string text = "base: ";
  text += (kScenarios / "triangle_leader_agent.yaml").string();
  text += "\nname: short_agents\nconfig: {max_steps: 30}\nevaluation: {episodes: 1, seed: 11}\n";
  WriteFileAtomically(dir_ / "agents.yaml", text);
  const CommandResult one = Run("run agents.yaml --policy leader_sac.policy --out a");
  EXPECT_EQ(one.code, 2);
  EXPECT_NE(one.err.find("--policy: the agents observe different sizes (leader 22, follower_1 26, "
                         "follower_2 26): give one --policy per agent"),
            std::string::npos)
      << one.err;
  const CommandResult two = Run("run agents.yaml --policy default --policy follow --out a");
  EXPECT_EQ(two.code, 2);
  EXPECT_NE(two.err.find("--policy: expected one policy for every agent or one per agent (3: "
                         "leader 22, follower_1 26, follower_2 26), got 2"),
            std::string::npos)
      << two.err;
  EXPECT_FALSE(fs::exists(dir_ / "a"));
  // One per agent: the shipped leader, then the follow controller for both followers; the table
  // names each robot's policy. The scenario after the options is still the positional argument.
  const CommandResult each =
      Run("run --policy leader_sac.policy --policy follow --policy follow agents.yaml --out a");
  ASSERT_EQ(each.code, 0) << each.err;
  EXPECT_NE(each.out.find("policy leader_sac.policy + follow"), std::string::npos) << each.out;
  EXPECT_NE(each.out.find("leader_sac.policy (leader)"), std::string::npos) << each.out;
  EXPECT_NE(each.out.find("follow + shield (follower_2)"), std::string::npos) << each.out;
  // 'default' gives an agent its own default: the same episode as no --policy at all.
  ASSERT_EQ(Run("run agents.yaml --policy default --policy default --policy default --out d").code,
            0);
  ASSERT_EQ(Run("run agents.yaml --out n").code, 0);
  const EpisodeRecord d = ReadEpisodeRecord(dir_ / "d" / "episodes" / "ep000");
  const EpisodeRecord n = ReadEpisodeRecord(dir_ / "n" / "episodes" / "ep000");
  const EpisodeRecord e = ReadEpisodeRecord(dir_ / "a" / "episodes" / "ep000");
  ASSERT_EQ(d.robots.size(), 3u);
  ASSERT_EQ(d.num_steps(), n.num_steps());
  EXPECT_EQ(d.robots[1].samples.back().x, n.robots[1].samples.back().x);
  EXPECT_EQ(d.robots[0].samples.back().x, e.robots[0].samples.back().x)
      << "the leader's policy is the default one in both";
  EXPECT_NE(d.robots[1].samples.back().x, e.robots[1].samples.back().x)
      << "follow drives the follower otherwise than the shipped follower";
}

TEST_F(RunCommandTest, FormationRunsEveryFollowerAndWritesOneMetricsFilePerFollower) {
  std::string text = "base: ";
  text += (kScenarios / "triangle_near_slots.yaml").string();
  text +=
      "\nname: short_triangle\nconfig: {max_steps: 60}\n"
      "evaluation: {episodes: 2, seed: 11}\n";
  WriteFileAtomically(dir_ / "tri.yaml", text);
  const CommandResult run = Run("run tri.yaml --out tri");
  ASSERT_EQ(run.code, 0) << run.err;
  const fs::path out = dir_ / "tri";
  std::vector<EpisodeRecord> records;
  for (int i = 0; i < 2; ++i) {
    records.push_back(ReadEpisodeRecord(out / "episodes" / ("ep00" + std::to_string(i))));
    const EpisodeRecord& r = records.back();
    EXPECT_EQ(r.env, "formation");
    ASSERT_TRUE(r.seed.has_value());
    EXPECT_EQ(*r.seed, 11u + static_cast<unsigned>(i));
    ASSERT_EQ(r.robots.size(), 3u);  // the scripted leader and the two followers of the triangle
    EXPECT_EQ(r.robots[0].role, RobotRole::kLeader);
    EXPECT_FALSE(r.robots[0].agent);
    for (int k = 1; k <= 2; ++k) {
      EXPECT_EQ(r.robots[static_cast<std::size_t>(k)].role, RobotRole::kFollower);
      EXPECT_TRUE(r.robots[static_cast<std::size_t>(k)].agent);
      EXPECT_EQ(r.robots[static_cast<std::size_t>(k)].name, "follower_" + std::to_string(k));
    }
    EXPECT_LE(r.num_steps(), 61);
    // The followers were driven: each moved away from its start.
    for (int k = 1; k <= 2; ++k) {
      const RobotTrack& f = r.robots[static_cast<std::size_t>(k)];
      EXPECT_GT(std::hypot(f.samples.back().x - f.samples.front().x,
                           f.samples.back().y - f.samples.front().y),
                0.05);
    }
  }
  // No single-agent metrics.json; one per follower, equal to its aggregate over the records.
  EXPECT_FALSE(fs::exists(out / "metrics.json"));
  for (int k = 1; k <= 2; ++k) {
    const std::string name = "follower_" + std::to_string(k);
    const AggregateMetrics m = ReadMetricsJson(out / ("metrics_" + name + ".json"));
    EXPECT_EQ(m.episodes, 2);
    double reward = 0.0;
    for (const EpisodeRecord& r : records) {
      for (const RobotSample& s : r.robots[static_cast<std::size_t>(k)].samples)
        reward += s.reward / 2.0;
    }
    EXPECT_NEAR(m.reward_mean, reward, 1e-9 * (1.0 + std::abs(reward))) << name;
  }
  const std::string table = ReadTextFile(out / "metrics.md");
  // Each follower runs its own instance of the shipped formation follower
  // (models/formation_sac.policy, taken before the follower's follower_sac.policy).
  EXPECT_NE(table.find("| formation_sac.policy + shield (follower_1) | 2 |"), std::string::npos)
      << table;
  EXPECT_NE(table.find("| formation_sac.policy + shield (follower_2) | 2 |"), std::string::npos)
      << table;
  EXPECT_NE(table.find("(leader, env-driven) | 2 |"), std::string::npos) << table;
  EXPECT_EQ(render::ReadImage(out / "trajectory.png").width, 1200);

  // --force replaces the per-follower files with the new run's.
  const CommandResult again = Run("run tri.yaml --out tri --episodes 1 --force");
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(ReadMetricsJson(out / "metrics_follower_1.json").episodes, 1);
  EXPECT_FALSE(fs::exists(out / "episodes" / "ep001"));
}

}  // namespace
}  // namespace rlnav
