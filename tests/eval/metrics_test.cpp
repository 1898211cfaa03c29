// Metrics on hand-built records whose every value is worked out by hand in the comments, the
// metrics.json round trip and its located errors, and the markdown table.
#include "rlnav/eval/metrics.h"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "rlnav/io/input_error.h"

namespace rlnav {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
using R = TerminationReason;

struct Row {
  double x, y, reward, d_min, d_goal;
  R reason = R::kNone;
};

// A one-robot record at dt = 0.1 s from rows (x, y, reward, d_min, d_goal, reason).
EpisodeRecord SingleRobot(const std::vector<Row>& rows, R reason, bool success) {
  EpisodeRecord r;
  r.env = "navigation";
  r.reason = reason;
  r.success = success;
  RobotTrack t;
  t.name = "robot";
  for (std::size_t k = 0; k < rows.size(); ++k) {
    r.times.push_back(0.1 * static_cast<double>(k));
    RobotSample s;
    s.x = rows[k].x;
    s.y = rows[k].y;
    s.reward = rows[k].reward;
    s.d_min = rows[k].d_min;
    s.d_goal = rows[k].d_goal;
    s.reason = rows[k].reason;
    s.x_rel = s.y_rel = s.theta_rel = kNaN;
    t.samples.push_back(s);
  }
  r.robots.push_back(t);
  return r;
}

// Success at row 3 (t = 0.3 s): reward 0 + 1.5 + 2.5 - 1 = 3; path 3 + 4 + 0 = 7; clearance 0.5.
EpisodeRecord Successful() {
  return SingleRobot({{0, 0, 0.0, kInf, 1.0},
                      {3, 0, 1.5, 2.0, 0.8},
                      {3, 4, 2.5, 0.5, 0.3},
                      {3, 4, -1.0, 0.75, 0.08, R::kSuccess}},
                     R::kSuccess, true);
}
// Collision at row 2: rows after it are ignored. Reward 0 + 0.5 + 0.5 = 1; path 1 + 2 = 3;
// final distance 0.7; clearance 0.2 (not the 0.01 after the end).
EpisodeRecord Collided() {
  return SingleRobot({{0, 0, 0.0, 1.0, 2.0},
                      {0, 1, 0.5, 0.3, 1.0},
                      {0, 3, 0.5, 0.2, 0.7, R::kCollision},
                      {0, 10, 100.0, 0.01, 5.0, R::kCollision}},
                     R::kCollision, false);
}
// Time limit at row 3: reward -0.5 - 0.25 - 0.25 = -1; path 0; final distance 1.5; no obstacles.
EpisodeRecord TimedOut() {
  return SingleRobot({{1, 1, 0.0, kInf, 1.5},
                      {1, 1, -0.5, kInf, 1.5},
                      {1, 1, -0.25, kInf, 1.5},
                      {1, 1, -0.25, kInf, 1.5, R::kTimeLimit}},
                     R::kTimeLimit, false);
}

TEST(Metrics, PerEpisodeValues) {
  const RobotMetrics s = ComputeEpisodeMetrics(Successful()).robots.at(0);
  EXPECT_TRUE(s.success);
  EXPECT_FALSE(s.collision);
  EXPECT_EQ(s.end_step, 3);
  EXPECT_EQ(s.total_reward, 3.0);
  EXPECT_NEAR(s.settling_time, 0.3, 1e-15);
  EXPECT_EQ(s.final_distance, 0.08);
  EXPECT_EQ(s.path_length, 7.0);
  EXPECT_EQ(s.min_clearance, 0.5);
  EXPECT_FALSE(s.formation_success);
  EXPECT_TRUE(std::isnan(s.formation_time));
  EXPECT_TRUE(std::isnan(s.tracking_error_mean));

  const RobotMetrics c = ComputeEpisodeMetrics(Collided()).robots.at(0);
  EXPECT_FALSE(c.success);
  EXPECT_TRUE(c.collision);
  EXPECT_EQ(c.end_step, 2);
  EXPECT_EQ(c.total_reward, 1.0);
  EXPECT_TRUE(std::isnan(c.settling_time));
  EXPECT_EQ(c.final_distance, 0.7);
  EXPECT_EQ(c.path_length, 3.0);
  EXPECT_EQ(c.min_clearance, 0.2);

  const RobotMetrics t = ComputeEpisodeMetrics(TimedOut()).robots.at(0);
  EXPECT_FALSE(t.success);
  EXPECT_FALSE(t.collision);
  EXPECT_EQ(t.total_reward, -1.0);
  EXPECT_EQ(t.path_length, 0.0);
  EXPECT_EQ(t.min_clearance, kInf);
}

TEST(Metrics, AggregateOverEpisodes) {
  const std::vector<EpisodeMetrics> e{ComputeEpisodeMetrics(Successful()),
                                      ComputeEpisodeMetrics(Collided()),
                                      ComputeEpisodeMetrics(TimedOut())};
  const AggregateMetrics a = Aggregate(e);
  EXPECT_EQ(a.episodes, 3);
  EXPECT_DOUBLE_EQ(a.success_rate, 1.0 / 3.0);
  EXPECT_EQ(a.reward_mean, 1.0);                  // (3 + 1 - 1) / 3
  EXPECT_EQ(a.reward_std, 2.0);                   // sqrt((4 + 0 + 4) / (3 - 1)), the sample std
  EXPECT_NEAR(a.settling_time_mean, 0.3, 1e-15);  // successful episode only
  EXPECT_DOUBLE_EQ(a.final_distance_mean, (0.08 + 0.7 + 1.5) / 3.0);
  EXPECT_DOUBLE_EQ(a.collision_rate, 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(a.path_length_mean, 10.0 / 3.0);
  EXPECT_DOUBLE_EQ(a.min_clearance_mean, 0.35);  // the obstacle-free episode is left out
  EXPECT_TRUE(std::isnan(a.formation_success_rate));
  EXPECT_TRUE(std::isnan(a.formation_time_mean));
  EXPECT_TRUE(std::isnan(a.tracking_error_final_mean));
  EXPECT_TRUE(std::isnan(a.tracking_error_mean));
  EXPECT_TRUE(std::isnan(a.tracking_error_post_mean));

  const AggregateMetrics one = Aggregate(std::span(e).first(1));
  EXPECT_TRUE(std::isnan(one.reward_std));  // undefined for one episode
  EXPECT_TRUE(std::isnan(Aggregate(std::span(e).subspan(1)).settling_time_mean));
  EXPECT_THROW(Aggregate(std::span<const EpisodeMetrics>()), std::invalid_argument);
  EXPECT_THROW(Aggregate(e, "nobody"), std::invalid_argument);
}

// A scripted leader and one follower agent over 5 rows (dt = 0.1 s). Tracking error e =
// hypot(x_rel, y_rel): 5, 0.04, 0.07, 0.05, 0.06; the leader's d_goal: 0.5, 0.3, 0.09, 0.05, 0.05.
EpisodeRecord LeaderFollower(bool converge) {
  EpisodeRecord r;
  r.env = "follower";
  r.reason = converge ? R::kSuccess : R::kTimeLimit;
  r.success = converge;
  RobotTrack leader;
  leader.name = "leader";
  leader.role = RobotRole::kLeader;
  leader.agent = false;
  RobotTrack follower;
  follower.name = "follower";
  follower.role = RobotRole::kFollower;
  const double x_rel[] = {3.0, 0.0, 0.0, 0.0, 0.0};
  const double y_rel[] = {4.0, 0.04, -0.07, 0.05, 0.06};
  const double leader_d[] = {0.5, 0.3, 0.09, 0.05, 0.05};
  for (int k = 0; k < 5; ++k) {
    r.times.push_back(0.1 * k);
    RobotSample l;
    l.x = 0.1 * k;
    l.d_goal = leader_d[k];
    l.d_min = 2.0;
    l.reward = kNaN;
    l.x_rel = l.y_rel = l.theta_rel = kNaN;
    leader.samples.push_back(l);
    RobotSample f;
    f.d_min = 1.0 - 0.1 * k;
    f.reward = 10.0;
    f.x_rel = converge ? x_rel[k] : 1.0;
    f.y_rel = converge ? y_rel[k] : 0.0;
    f.d_goal = std::hypot(f.x_rel, f.y_rel);
    f.reason = k == 4 ? (converge ? R::kSuccess : R::kTimeLimit) : R::kNone;
    follower.samples.push_back(f);
  }
  r.robots = {leader, follower};
  return r;
}

TEST(Metrics, FollowerValues) {
  const EpisodeMetrics e = ComputeEpisodeMetrics(LeaderFollower(true));
  const RobotMetrics& f = e.robots.at(static_cast<std::size_t>(e.FindRobot("follower")));
  EXPECT_TRUE(f.success);
  EXPECT_EQ(f.total_reward, 50.0);
  // Row 1 has e = 0.04 but the leader is 0.3 m out; row 3 has e = 0.05 with the leader at 0.05.
  EXPECT_TRUE(f.formation_success);
  EXPECT_NEAR(f.formation_time, 0.3, 1e-15);
  EXPECT_EQ(f.tracking_error_final, 0.06);
  EXPECT_NEAR(f.tracking_error_mean, (5.0 + 0.04 + 0.07 + 0.05 + 0.06) / 5.0, 1e-15);
  EXPECT_NEAR(f.tracking_error_post_mean, (0.04 + 0.07 + 0.05 + 0.06) / 4.0, 1e-15);
  EXPECT_NEAR(f.min_clearance, 0.6, 1e-15);
  // The leader is not an agent: no reward; its success is the episode's.
  const RobotMetrics& l = e.robots.at(0);
  EXPECT_FALSE(l.agent);
  EXPECT_TRUE(std::isnan(l.total_reward));
  EXPECT_TRUE(l.success);
  EXPECT_NEAR(l.path_length, 0.4, 1e-15);
  EXPECT_TRUE(std::isnan(l.tracking_error_mean));

  // A stricter slot tolerance never forms; a looser post threshold starts at row 0.
  MetricsOptions o;
  o.slot_tolerance = 0.03;
  o.tracking_threshold = 10.0;
  const RobotMetrics g = ComputeEpisodeMetrics(LeaderFollower(true), o).robots.at(1);
  EXPECT_FALSE(g.formation_success);
  EXPECT_TRUE(std::isnan(g.formation_time));
  EXPECT_NEAR(g.tracking_error_post_mean, g.tracking_error_mean, 1e-15);
  // Without a leader in the record the tracking error alone decides: row 1.
  EpisodeRecord alone = LeaderFollower(true);
  alone.robots.erase(alone.robots.begin());
  EXPECT_NEAR(ComputeEpisodeMetrics(alone).robots.at(0).formation_time, 0.1, 1e-15);
}

TEST(Metrics, FollowerAggregate) {
  // Episode 2 holds e = 1 throughout: no formation, no post-convergence mean.
  const std::vector<EpisodeMetrics> e{ComputeEpisodeMetrics(LeaderFollower(true)),
                                      ComputeEpisodeMetrics(LeaderFollower(false))};
  const AggregateMetrics a = Aggregate(e);  // the only agent: the follower
  EXPECT_EQ(a.episodes, 2);
  EXPECT_EQ(a.success_rate, 0.5);
  EXPECT_EQ(a.reward_mean, 50.0);
  EXPECT_EQ(a.reward_std, 0.0);
  EXPECT_EQ(a.formation_success_rate, 0.5);
  EXPECT_NEAR(a.formation_time_mean, 0.3, 1e-15);
  EXPECT_NEAR(a.tracking_error_final_mean, (0.06 + 1.0) / 2.0, 1e-15);
  EXPECT_NEAR(a.tracking_error_mean, (1.044 + 1.0) / 2.0, 1e-15);
  EXPECT_NEAR(a.tracking_error_post_mean, 0.055, 1e-15);
  EXPECT_NEAR(a.final_distance_mean, (0.06 + 1.0) / 2.0, 1e-15);

  const AggregateMetrics l = Aggregate(e, "leader");
  EXPECT_TRUE(std::isnan(l.reward_mean));
  EXPECT_TRUE(std::isnan(l.formation_success_rate));
  EXPECT_EQ(l.success_rate, 0.5);

  // Two agents: the robot must be named.
  EpisodeMetrics two = e[0];
  two.robots.push_back(two.robots[1]);
  two.robots.back().robot = "follower_2";
  try {
    Aggregate(std::span(&two, 1));
    FAIL() << "no throw";
  } catch (const std::invalid_argument& x) {
    EXPECT_NE(std::string(x.what()).find("several agents (follower, follower_2)"),
              std::string::npos)
        << x.what();
  }
  EXPECT_EQ(Aggregate(std::span(&two, 1), "follower_2").reward_mean, 50.0);
}

AggregateMetrics Sample() {
  const std::vector<EpisodeMetrics> e{ComputeEpisodeMetrics(Successful()),
                                      ComputeEpisodeMetrics(Collided()),
                                      ComputeEpisodeMetrics(TimedOut())};
  return Aggregate(e);
}

// A navigation episode and a follower episode give no meaningful row: the aggregate refuses them.
TEST(Metrics, AggregateRefusesEpisodesOfDifferentEnvs) {
  const std::vector<EpisodeMetrics> e{ComputeEpisodeMetrics(Successful()),
                                      ComputeEpisodeMetrics(LeaderFollower(true))};
  try {
    Aggregate(e, "follower");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& error) {
    EXPECT_EQ(std::string(error.what()),
              "Aggregate: episode 1 is of env 'follower', episode 0 of env 'navigation'; aggregate "
              "the episodes of one env kind at a time");
  }
  EXPECT_EQ(Aggregate(std::span(e).first(1)).episodes, 1);
}

TEST(MetricsJson, RoundTripsExactlyWithNullForNaN) {
  const AggregateMetrics a = Sample();
  const std::string json = FormatMetricsJson(a);
  EXPECT_EQ(json.substr(0, 58),
            "{\n  \"episodes\": 3,\n  \"success_rate\": 0.33333333333333331,\n");
  EXPECT_NE(json.find("\n  \"formation_time_mean\": null,\n"), std::string::npos) << json;
  EXPECT_EQ(json.substr(json.size() - 35), "\"tracking_error_post_mean\": null\n}\n");
  const AggregateMetrics b = ParseMetricsJson(json, "metrics.json");
  EXPECT_EQ(b.episodes, 3);
  for (std::string_view name : MetricNames()) {
    const double x = MetricValue(a, name);
    const double y = MetricValue(b, name);
    if (std::isnan(x)) {
      EXPECT_TRUE(std::isnan(y)) << name;
    } else {
      EXPECT_EQ(x, y) << name;
    }
  }
  EXPECT_EQ(MetricNames().size(), 14u);
  EXPECT_EQ(MetricValue(a, "reward_std"), 2.0);
  EXPECT_EQ(MetricValue(a, "episodes"), 3.0);
  EXPECT_THROW(MetricValue(a, "reward"), std::invalid_argument);
}

void ExpectJsonError(const std::string& text, const std::string& message) {
  try {
    ParseMetricsJson(text, "metrics.json");
    FAIL() << "no error for\n" << text;
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), message);
  }
}

TEST(MetricsJson, ErrorsAreLocated) {
  std::string json = FormatMetricsJson(Sample());
  std::string bad = json;
  bad.replace(bad.find("2,\n"), 1, "x");  // reward_std on line 5
  ExpectJsonError(bad, "metrics.json:5:17: reward_std: expected a number or null, got 'x'");
  bad = json;
  bad.replace(bad.find("reward_std"), 10, "reward_sd");
  ExpectJsonError(bad, "metrics.json:5:3: reward_sd: unknown key");
  bad = json;
  bad.replace(bad.find("  \"reward_std\": 2,\n"), 19, "");
  ExpectJsonError(bad, "metrics.json:15:1: reward_std: missing key");
  bad = json;
  bad.replace(bad.find("\"episodes\": 3"), 13, "\"episodes\": 2.5");
  ExpectJsonError(bad, "metrics.json:2:15: episodes: expected a whole number >= 0, got 2.5");
  ExpectJsonError("", "metrics.json:1:1: expected '{', got the end of the file");
  ExpectJsonError(json + "x", "metrics.json:17:1: expected the end of the file after '}'");
}

TEST(MetricsMarkdown, ThesisColumnOrderWithoutAllNaNColumns) {
  const AggregateMetrics a = Sample();
  AggregateMetrics b = a;
  b.success_rate = 1.0;
  b.settling_time_mean = kNaN;
  const std::vector<LabeledMetrics> rows{{"DDPG", a}, {"SAC", b}};
  EXPECT_EQ(MetricsMarkdownTable(rows),
            "| | Episodes | Success Rate (%) | Avg. Reward | Reward Std. Dev. | Avg. Settling Time "
            "(s) | Avg. Final Distance (m) | Collision Rate (%) | Avg. Path Length (m) | Avg. Min. "
            "Clearance (m) |\n"
            "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n"
            "| DDPG | 3 | 33.33 | 1.00 | 2.00 | 0.30 | 0.7600 | 33.33 | 3.3333 | 0.3500 |\n"
            "| SAC | 3 | 100.00 | 1.00 | 2.00 | - | 0.7600 | 33.33 | 3.3333 | 0.3500 |\n");
}

}  // namespace
}  // namespace rlnav
