#include "rlnav/eval/check_env.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "rlnav/env/follower_env.h"
#include "rlnav/env/leader_env.h"
#include "rlnav/env/navigation_env.h"
#include "rlnav/env/nearest_rows_encoder.h"

namespace rlnav {
namespace {

const std::vector<std::string> kAllChecks{"observation_space",
                                          "action_space",
                                          "spec",
                                          "reset_determinism",
                                          "observation_in_space",
                                          "reward_finite",
                                          "reward_equals_terms",
                                          "info_terms",
                                          "info_fields",
                                          "termination_semantics",
                                          "step_determinism",
                                          "action_wrong_size",
                                          "action_non_finite",
                                          "rejected_action_no_effect",
                                          "action_clipping",
                                          "step_after_done",
                                          "clone"};

// One deliberate bug each, for the tiny env below.
struct Defects {
  bool obs_high_too_long = false;      // observation_space: high has an extra element
  bool wide_action_space = false;      // action_space: declares [-2, 2]^2
  bool spec_misnames_term = false;     // spec: reward_terms differ from the Info's term names
  bool spec_two_agents = false;        // spec: a second robot claims to be an agent
  bool ignores_seed = false;           // reset_determinism: Reset(seed) does not reseed
  bool obs_time_out_of_range = false;  // observation_in_space: time fraction scaled by 2
  bool infinite_term = false;          // reward_finite: a term is +inf at step 7
  bool reward_misses_term = false;     // reward_equals_terms: reward leaves out r_time
  bool duplicate_term = false;         // info_terms: "r_pos" twice
  bool empty_term = false;             // info_terms: an unnamed term
  bool step_count_not_reset = false;   // info_fields: info.step counts over the env's life
  bool time_limit_terminates = false;  // termination_semantics: time limit as terminated
  bool noisy_step = false;             // step_determinism: process-wide state leaks into Step
  bool accepts_wrong_size = false;     // action_wrong_size: a wrong size acts as zero
  bool accepts_nan = false;            // action_non_finite: a non-finite action acts as zero
  bool rejection_moves = false;        // rejected_action_no_effect: moves before it throws
  bool no_clip = false;                // action_clipping: uses the raw action
  bool steps_after_done = false;       // step_after_done: keeps stepping a finished episode
  bool clone_forgets_gain = false;     // clone: the clone has the default gain
};

long g_noise = 0;  // the process-wide state `noisy_step` reads

// A point in the plane moved by gain * action; success near the origin, boundary at |x| >= 2,
// truncated after `length` steps. Correct unless a defect is set.
class PointEnv final : public Env {
 public:
  explicit PointEnv(Defects d = {}, double gain = 0.2, int length = 50)
      : d_(d), gain_(gain), length_(length) {
    // Element by element: GCC 12 warns falsely on fixed-size temporaries copied into these.
    spec_.name = "point";
    Box& obs = spec_.observation_space;
    obs = Box::Uniform(d.obs_high_too_long ? 4 : 3, -3.0, 3.0);
    obs.low.conservativeResize(3);
    obs.low[2] = 0.0;
    obs.high[2] = 1.0;
    spec_.action_space =
        Box::Uniform(2, d.wide_action_space ? -2.0 : -1.0, d.wide_action_space ? 2.0 : 1.0);
    names_ = {"r_pos", d.duplicate_term ? "r_pos" : d.empty_term ? "" : "r_time"};
    spec_.robots = {RobotSpec{.name = "point"}};
    if (d.spec_two_agents) spec_.robots.push_back(RobotSpec{.name = "other", .agent = 1});
    spec_.reward_terms = names_;
    if (d.spec_misnames_term) spec_.reward_terms[1] = "r_t";
    spec_.max_steps = length;
  }

  const EnvSpec& spec() const override { return spec_; }

  void ResetInto(std::optional<std::uint64_t> seed, ResetResult* out) override {
    if (seed && !d_.ignores_seed) rng_.seed(*seed);
    std::uniform_real_distribution<double> u(-0.5, 0.5);
    p_.x() = u(rng_);
    p_.y() = u(rng_);
    k_ = 0;
    done_ = false;
    Fill(&out->observation, &out->info);
    out->info.terms.setZero();
  }

  void StepInto(const Eigen::Ref<const Eigen::VectorXd>& action, StepResult* out) override {
    Eigen::Vector2d a = Eigen::Vector2d::Zero();
    if (action.size() != 2) {
      if (d_.rejection_moves) p_.x() += 0.01;
      if (!d_.accepts_wrong_size) throw std::invalid_argument("point: action size");
    } else if (!action.allFinite()) {
      if (d_.rejection_moves) p_.x() += 0.01;
      if (!d_.accepts_nan) throw std::invalid_argument("point: non-finite action");
    } else {
      a = action;
      if (!d_.no_clip) a = a.cwiseMax(-1.0).cwiseMin(1.0);
    }
    if (done_ && !d_.steps_after_done) throw std::logic_error("point: episode over");
    p_ += gain_ * a;
    if (d_.noisy_step) p_.x() += 1e-12 * static_cast<double>(++g_noise);
    ++k_;
    ++life_steps_;
    Fill(&out->observation, &out->info);
    Info& info = out->info;
    info.terms[0] = -p_.lpNorm<1>();
    info.terms[1] = (d_.infinite_term && k_ == 7) ? std::numeric_limits<double>::infinity() : -0.01;
    out->reward = d_.reward_misses_term ? info.terms[0] : info.terms.sum();
    const bool success = p_.norm() < 0.02;
    const bool boundary = p_.cwiseAbs().maxCoeff() >= 2.0;
    const bool limit = !success && !boundary && k_ >= length_;
    out->terminated = success || boundary || (limit && d_.time_limit_terminates);
    out->truncated = limit && !d_.time_limit_terminates;
    info.reason = success    ? TerminationReason::kSuccess
                  : boundary ? TerminationReason::kBoundary
                  : limit    ? TerminationReason::kTimeLimit
                             : TerminationReason::kNone;
    done_ = out->terminated || out->truncated;
  }

  std::unique_ptr<Env> Clone() const override {
    return std::make_unique<PointEnv>(d_, d_.clone_forgets_gain ? 0.1 : gain_, length_);
  }

 private:
  void Fill(Eigen::VectorXd* obs, Info* info) const {
    const double t = static_cast<double>(k_) / length_;
    obs->resize(3);
    (*obs)[0] = p_.x();
    (*obs)[1] = p_.y();
    (*obs)[2] = d_.obs_time_out_of_range ? 2.0 * t : t;
    info->term_names = names_;
    info->terms.resize(2);
    info->d_goal = p_.norm();
    info->d_min = std::numeric_limits<double>::infinity();
    info->step = d_.step_count_not_reset ? life_steps_ : k_;
    info->time = 0.1 * static_cast<double>(k_);
    info->reason = TerminationReason::kNone;
  }

  Defects d_;
  double gain_;
  int length_;
  EnvSpec spec_;
  std::vector<std::string> names_;
  std::mt19937_64 rng_{11};
  Eigen::Vector2d p_ = Eigen::Vector2d::Zero();
  long k_ = 0;
  long life_steps_ = 0;
  bool done_ = true;
};

std::set<std::string> WithStatus(const CheckEnvReport& r, CheckStatus status) {
  std::set<std::string> names;
  for (const CheckResult& c : r.checks) {
    if (c.status == status) names.insert(c.name);
  }
  return names;
}

TEST(CheckEnv, RunsEveryCheckInTheDocumentedOrder) {
  PointEnv env;
  const CheckEnvReport r = CheckEnv(env);
  ASSERT_EQ(r.checks.size(), kAllChecks.size());
  for (std::size_t i = 0; i < kAllChecks.size(); ++i)
    EXPECT_EQ(r.checks[i].name, kAllChecks[i]);
  EXPECT_TRUE(r.passed()) << r.Summary();
  EXPECT_EQ(r.env_name, "point");
  EXPECT_THROW((void)r.check("no_such_check"), std::invalid_argument);
  EXPECT_NO_THROW(CheckEnvOrThrow(env));
}

TEST(CheckEnv, NavigationEnvPasses) {
  NavigationEnv env;
  const CheckEnvReport r = CheckEnv(env);
  EXPECT_TRUE(r.passed()) << r.Summary();
  EXPECT_EQ(r.env_name, "navigation");
  EXPECT_EQ(WithStatus(r, CheckStatus::kPassed).size(), kAllChecks.size());
}

TEST(CheckEnv, NavigationEnvWithShortEpisodesPasses) {
  // Many time-limit endings and unseeded resets inside the compared trajectories.
  NavigationConfig c;
  c.max_steps = 20;
  NavigationEnv env(c);
  const CheckEnvReport r = CheckEnv(env, {.seed = 7, .random_steps = 500, .trajectory_steps = 90});
  EXPECT_TRUE(r.passed()) << r.Summary();
}

// A scripted leader for the follower env: constant forward force and turn.
class ConstantPolicy final : public Policy {
 public:
  ConstantPolicy(double force, double torque) : force_(force), torque_(torque) {}
  void Act(const PolicyInput&, Eigen::Ref<Eigen::VectorXd> action) override {
    action << force_, torque_;
  }

 private:
  double force_, torque_;
};

TEST(CheckEnv, LeaderEnvPasses) {
  LeaderEnv env(LeaderConfig{}, std::make_shared<NearestRowsEncoder>(10, 5, 10.0));
  const CheckEnvReport r = CheckEnv(env);
  EXPECT_TRUE(r.passed()) << r.Summary();
  EXPECT_EQ(r.env_name, "leader");
}

TEST(CheckEnv, FollowerEnvPasses) {
  // The leader drives a slow arc, so episodes also end by leader failure.
  FollowerEnv env(FollowerConfig{}, std::make_shared<NearestRowsEncoder>(10, 5, 10.0),
                  [] { return std::make_unique<ConstantPolicy>(0.4, 0.15); });
  const CheckEnvReport r = CheckEnv(env);
  EXPECT_TRUE(r.passed()) << r.Summary();
  EXPECT_EQ(r.env_name, "follower");
}

struct BrokenCase {
  const char* label;
  Defects defects;
  std::string fails;
  std::set<std::string> skipped;  // the checks that rely on the failed one
};

class CheckEnvOnABrokenEnv : public testing::TestWithParam<BrokenCase> {};

TEST_P(CheckEnvOnABrokenEnv, FailsExactlyTheCheckForTheDefect) {
  const BrokenCase& c = GetParam();
  PointEnv env(c.defects);
  const CheckEnvReport r = CheckEnv(env);
  EXPECT_EQ(WithStatus(r, CheckStatus::kFailed), std::set<std::string>{c.fails}) << r.Summary();
  EXPECT_EQ(WithStatus(r, CheckStatus::kSkipped), c.skipped) << r.Summary();
  EXPECT_FALSE(r.passed());
  EXPECT_FALSE(r.check(c.fails).message.empty());
  try {
    CheckEnvOrThrow(env);
    FAIL() << "no exception";
  } catch (const CheckEnvError& e) {
    EXPECT_NE(std::string(e.what()).find("[failed] " + c.fails), std::string::npos) << e.what();
    EXPECT_EQ(e.report().failed(), std::vector<std::string>{c.fails});
  }
}

const std::set<std::string> kNeedStepDeterminism{"rejected_action_no_effect", "action_clipping",
                                                 "clone"};
std::set<std::string> NeedResetDeterminism() {
  std::set<std::string> s = kNeedStepDeterminism;
  s.insert("step_determinism");
  return s;
}

INSTANTIATE_TEST_SUITE_P(
    Defects, CheckEnvOnABrokenEnv,
    testing::Values(
        BrokenCase{"obs_high_too_long",
                   {.obs_high_too_long = true},
                   "observation_space",
                   {"observation_in_space"}},
        BrokenCase{"wide_action_space", {.wide_action_space = true}, "action_space", {}},
        BrokenCase{"spec_misnames_term", {.spec_misnames_term = true}, "spec", {}},
        BrokenCase{"spec_two_agents", {.spec_two_agents = true}, "spec", {}},
        BrokenCase{
            "ignores_seed", {.ignores_seed = true}, "reset_determinism", NeedResetDeterminism()},
        BrokenCase{
            "obs_time_out_of_range", {.obs_time_out_of_range = true}, "observation_in_space", {}},
        BrokenCase{"infinite_term", {.infinite_term = true}, "reward_finite", {}},
        BrokenCase{"reward_misses_term", {.reward_misses_term = true}, "reward_equals_terms", {}},
        BrokenCase{"duplicate_term", {.duplicate_term = true}, "info_terms", {}},
        BrokenCase{"empty_term", {.empty_term = true}, "info_terms", {}},
        BrokenCase{"step_count_not_reset", {.step_count_not_reset = true}, "info_fields", {}},
        BrokenCase{
            "time_limit_terminates", {.time_limit_terminates = true}, "termination_semantics", {}},
        BrokenCase{"noisy_step", {.noisy_step = true}, "step_determinism", kNeedStepDeterminism},
        BrokenCase{"accepts_wrong_size",
                   {.accepts_wrong_size = true},
                   "action_wrong_size",
                   {"rejected_action_no_effect"}},
        BrokenCase{"accepts_nan",
                   {.accepts_nan = true},
                   "action_non_finite",
                   {"rejected_action_no_effect"}},
        BrokenCase{"rejection_moves", {.rejection_moves = true}, "rejected_action_no_effect", {}},
        BrokenCase{"no_clip", {.no_clip = true}, "action_clipping", {}},
        BrokenCase{"steps_after_done", {.steps_after_done = true}, "step_after_done", {}},
        BrokenCase{"clone_forgets_gain", {.clone_forgets_gain = true}, "clone", {}}),
    [](const testing::TestParamInfo<BrokenCase>& info) { return std::string(info.param.label); });

TEST(CheckEnv, MessagesLocateTheViolation) {
  PointEnv misnamed({.spec_misnames_term = true});
  const std::string t = CheckEnv(misnamed).check("spec").message;
  EXPECT_NE(t.find("term 1 is 'r_t' in the spec, 'r_time' in the Info"), std::string::npos) << t;
  PointEnv outside({.obs_time_out_of_range = true});
  const std::string m = CheckEnv(outside).check("observation_in_space").message;
  // The time fraction 2 k / 50 first exceeds 1 at step 26 of the first episode.
  EXPECT_NE(m.find("at step 26 of episode 0: observation[2] = 1.04"), std::string::npos) << m;
  PointEnv sum({.reward_misses_term = true});
  const std::string s = CheckEnv(sum).check("reward_equals_terms").message;
  EXPECT_NE(s.find("at step 1 of episode 0"), std::string::npos) << s;
  PointEnv clone({.clone_forgets_gain = true});
  const std::string c = CheckEnv(clone).check("clone").message;
  EXPECT_NE(c.find("the clone's run differs at step 1: observation"), std::string::npos) << c;
}

// An env that throws where the contract does not allow it fails the running checks, and the
// checker itself does not throw.
class ThrowsOnStepEnv final : public Env {
 public:
  ThrowsOnStepEnv() { spec_.name = "throws"; }
  const EnvSpec& spec() const override { return spec_; }
  void ResetInto(std::optional<std::uint64_t> seed, ResetResult* out) override {
    inner_.ResetInto(seed, out);
  }
  void StepInto(const Eigen::Ref<const Eigen::VectorXd>&, StepResult*) override {
    throw std::runtime_error("boom");
  }
  std::unique_ptr<Env> Clone() const override { return std::make_unique<ThrowsOnStepEnv>(); }

 private:
  NavigationEnv inner_;
  EnvSpec spec_ = inner_.spec();
};

TEST(CheckEnv, UnexpectedExceptionsFailChecksWithTheirMessage) {
  ThrowsOnStepEnv env;
  CheckEnvReport r;
  ASSERT_NO_THROW(r = CheckEnv(env));
  const std::set<std::string> failed = WithStatus(r, CheckStatus::kFailed);
  for (const char* name : {"observation_in_space", "reward_finite", "termination_semantics",
                           "step_determinism", "action_wrong_size", "step_after_done"}) {
    EXPECT_TRUE(failed.count(name)) << name << "\n" << r.Summary();
  }
  EXPECT_NE(r.check("reward_finite").message.find("boom"), std::string::npos);
  EXPECT_NE(r.check("action_wrong_size").message.find("instead of std::invalid_argument: boom"),
            std::string::npos)
      << r.check("action_wrong_size").message;
  // Spaces and resets are fine.
  EXPECT_EQ(r.check("observation_space").status, CheckStatus::kPassed);
  EXPECT_EQ(r.check("reset_determinism").status, CheckStatus::kPassed);
  EXPECT_THROW(CheckEnv(env, {.random_steps = 0}), std::invalid_argument);
}

}  // namespace
}  // namespace rlnav
