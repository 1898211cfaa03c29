#include "rlnav/env/vector_env.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "allocation_counter.h"
#include "rlnav/env/follower_env.h"
#include "rlnav/env/leader_env.h"
#include "rlnav/env/navigation_env.h"
#include "rlnav/env/nearest_rows_encoder.h"

namespace rlnav {
namespace {

// A tiny env: x moves by the action's first value; the episode is truncated after `length`
// steps; Step number `throw_at` (counted over the env's life) throws std::runtime_error. Reset
// and Step allocate nothing once their results have been used.
class CounterEnv final : public Env {
 public:
  explicit CounterEnv(int length = 3, long throw_at = -1, std::string message = "")
      : length_(length), throw_at_(throw_at), message_(std::move(message)) {}

  const EnvSpec& spec() const override { return spec_; }
  void ResetInto(std::optional<std::uint64_t> seed, ResetResult* out) override {
    if (seed) rng_.seed(*seed);
    x_ = std::uniform_real_distribution<double>(-1.0, 1.0)(rng_);
    k_ = 0;
    done_ = false;
    Fill(&out->observation, &out->info);
  }
  void StepInto(const Eigen::Ref<const Eigen::VectorXd>& action, StepResult* out) override {
    if (action.size() != 2 || !action.allFinite()) throw std::invalid_argument("counter: action");
    if (done_) throw std::logic_error("counter: finished");
    if (life_steps_++ == throw_at_) throw std::runtime_error(message_);
    x_ += action[0];
    ++k_;
    Fill(&out->observation, &out->info);
    out->reward = out->info.terms[0];
    out->truncated = k_ >= length_;
    out->terminated = false;
    out->info.reason = out->truncated ? TerminationReason::kTimeLimit : TerminationReason::kNone;
    done_ = out->truncated;
  }
  std::unique_ptr<Env> Clone() const override {
    return std::make_unique<CounterEnv>(length_, throw_at_, message_);
  }

 private:
  void Fill(Eigen::VectorXd* obs, Info* info) const {
    if (obs->size() != 2) obs->resize(2);
    *obs << x_, static_cast<double>(k_);
    info->term_names = names_;
    if (info->terms.size() != 1) info->terms.resize(1);
    info->terms[0] = -std::abs(x_);
    info->step = k_;
    info->reason = TerminationReason::kNone;
  }

  inline static const std::vector<std::string> names_{"r_x"};
  int length_;
  long throw_at_;
  std::string message_;
  std::mt19937_64 rng_{1};
  double x_ = 0.0;
  long k_ = 0;
  long life_steps_ = 0;
  bool done_ = true;
  EnvSpec spec_{.name = "counter",
                .observation_space = Box::Uniform(2, -1e9, 1e9),
                .action_space = Box::Uniform(2, -1.0, 1.0),
                .robots = {{.name = "robot"}},
                .reward_terms = names_,
                .max_steps = length_};
};

// The whole batch after one call, for bit-for-bit comparison.
struct Frame {
  Eigen::MatrixXd observations;
  Eigen::VectorXd rewards;
  FlagVector terminated, truncated, autoreset;
  std::vector<long> info_steps;
};

Frame Capture(const VectorEnv& v) {
  Frame f{v.observations(), v.rewards(), v.terminated(), v.truncated(), v.autoreset(), {}};
  for (const Info& info : v.infos())
    f.info_steps.push_back(info.step);
  return f;
}

bool BitEqual(const Frame& a, const Frame& b) {
  return a.observations.size() == b.observations.size() &&
         std::memcmp(a.observations.data(), b.observations.data(),
                     sizeof(double) * static_cast<std::size_t>(a.observations.size())) == 0 &&
         std::memcmp(a.rewards.data(), b.rewards.data(),
                     sizeof(double) * static_cast<std::size_t>(a.rewards.size())) == 0 &&
         (a.terminated == b.terminated).all() && (a.truncated == b.truncated).all() &&
         (a.autoreset == b.autoreset).all() && a.info_steps == b.info_steps;
}

Eigen::MatrixXd RandomActions(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd a(2, n);
  for (Eigen::Index j = 0; j < a.cols(); ++j) {
    a(0, j) = u(rng);
    a(1, j) = u(rng);
  }
  return a;
}

NavigationConfig ShortEpisodes(int max_steps) {
  NavigationConfig c;
  c.max_steps = max_steps;
  return c;
}

// 300 steps of a seeded random batch.
std::vector<Frame> Run300(const Env& prototype, int threads, int spin_rounds) {
  VectorEnv v(prototype, {.num_envs = 6, .num_threads = threads, .spin_rounds = spin_rounds});
  EXPECT_EQ(v.num_threads(), threads);
  std::mt19937_64 rng(99);
  std::vector<Frame> frames;
  v.Reset(1234);
  frames.push_back(Capture(v));
  for (int k = 0; k < 300; ++k) {
    v.Step(RandomActions(rng, 6));
    frames.push_back(Capture(v));
  }
  return frames;
}

TEST(VectorEnv, BatchIsBitIdenticalForOneTwoAndFourThreads) {
  const NavigationEnv prototype(ShortEpisodes(100));
  const std::vector<Frame> one = Run300(prototype, 1, 4000);
  const std::vector<Frame> two = Run300(prototype, 2, 0);  // pure blocking hand-over
  const std::vector<Frame> four = Run300(prototype, 4, 4000);
  ASSERT_EQ(one.size(), 301u);
  long resets = 0;
  for (std::size_t k = 0; k < one.size(); ++k) {
    ASSERT_TRUE(BitEqual(one[k], two[k])) << "step " << k;
    ASSERT_TRUE(BitEqual(one[k], four[k])) << "step " << k;
    resets += one[k].autoreset.count();
  }
  // Every env hits the 100-step limit at least twice, so autoresets are part of the comparison.
  EXPECT_GE(resets, 12);
}

class ConstantPolicy final : public Policy {
 public:
  void Act(const PolicyInput&, Eigen::Ref<Eigen::VectorXd> action) override { action << 0.4, 0.15; }
};

// The obstacle envs share one encoder between the copies (const-thread-safe by contract).
TEST(VectorEnv, LeaderAndFollowerBatchesAreBitIdenticalForOneAndTwoThreads) {
  const auto encoder = std::make_shared<NearestRowsEncoder>(10, 5, 10.0);
  LeaderConfig leader;
  leader.max_steps = 120;
  FollowerConfig follower;
  follower.max_steps = 120;
  const LeaderEnv leader_env(leader, encoder);
  const FollowerEnv follower_env(follower, encoder,
                                 [] { return std::make_unique<ConstantPolicy>(); });
  for (const Env* prototype : std::initializer_list<const Env*>{&leader_env, &follower_env}) {
    const std::vector<Frame> one = Run300(*prototype, 1, 4000);
    const std::vector<Frame> two = Run300(*prototype, 2, 4000);
    ASSERT_EQ(one[0].observations.rows(), prototype->observation_space().size());
    long resets = 0;
    for (std::size_t k = 0; k < one.size(); ++k) {
      ASSERT_TRUE(BitEqual(one[k], two[k])) << prototype->name() << " step " << k;
      resets += one[k].autoreset.count();
    }
    EXPECT_GE(resets, 6) << prototype->name();
  }
}

// Batched against single: each env stepped by hand with the documented next-step autoreset.
TEST(VectorEnv, MatchesSingleEnvsWithNextStepAutoreset) {
  const NavigationConfig config = ShortEpisodes(40);
  constexpr int kN = 3;
  VectorEnv v(NavigationEnv(config), {.num_envs = kN, .num_threads = 2});
  std::vector<std::unique_ptr<NavigationEnv>> singles;
  for (int i = 0; i < kN; ++i)
    singles.push_back(std::make_unique<NavigationEnv>(config));
  std::vector<bool> ended(kN, false);
  v.Reset(50);
  for (int i = 0; i < kN; ++i) {
    const ResetResult r = singles[i]->Reset(50 + i);
    ASSERT_EQ(v.observations().col(i), r.observation);
  }
  std::mt19937_64 rng(3);
  for (int k = 0; k < 130; ++k) {
    const Eigen::MatrixXd a = RandomActions(rng, kN);
    v.Step(a);
    for (int i = 0; i < kN; ++i) {
      if (ended[i]) {
        const ResetResult r = singles[i]->Reset();
        ASSERT_EQ(v.observations().col(i), r.observation) << "env " << i << " step " << k;
        EXPECT_EQ(v.rewards()[i], 0.0);
        EXPECT_FALSE(v.terminated()[i] || v.truncated()[i]);
        EXPECT_TRUE(v.autoreset()[i]);
        EXPECT_EQ(v.infos()[i].step, 0);
        ended[i] = false;
      } else {
        const StepResult s = singles[i]->Step(a.col(i));
        ASSERT_EQ(v.observations().col(i), s.observation) << "env " << i << " step " << k;
        EXPECT_EQ(v.rewards()[i], s.reward);
        EXPECT_EQ(v.terminated()[i], s.terminated);
        EXPECT_EQ(v.truncated()[i], s.truncated);
        EXPECT_FALSE(v.autoreset()[i]);
        EXPECT_EQ(v.infos()[i].reason, s.info.reason);
        EXPECT_EQ(v.infos()[i].terms, s.info.terms);
        ended[i] = s.terminated || s.truncated;
      }
    }
  }
}

// Same-step autoreset: the ending step reports the reward and flags with the reset observation
// and info in the batch, and the ending's observation and info in final_*; no step is skipped.
TEST(VectorEnv, MatchesSingleEnvsWithSameStepAutoreset) {
  const NavigationConfig config = ShortEpisodes(40);
  constexpr int kN = 3;
  VectorEnv v(NavigationEnv(config),
              {.num_envs = kN, .num_threads = 2, .autoreset = AutoresetMode::kSameStep});
  EXPECT_EQ(v.autoreset_mode(), AutoresetMode::kSameStep);
  std::vector<std::unique_ptr<NavigationEnv>> singles;
  for (int i = 0; i < kN; ++i)
    singles.push_back(std::make_unique<NavigationEnv>(config));
  v.Reset(50);
  for (int i = 0; i < kN; ++i)
    singles[i]->Reset(50 + i);
  std::mt19937_64 rng(3);
  int endings = 0;
  for (int k = 0; k < 130; ++k) {
    const Eigen::MatrixXd a = RandomActions(rng, kN);
    v.Step(a);
    for (int i = 0; i < kN; ++i) {
      const StepResult s = singles[i]->Step(a.col(i));
      EXPECT_EQ(v.rewards()[i], s.reward) << "env " << i << " step " << k;
      EXPECT_EQ(v.terminated()[i], s.terminated);
      EXPECT_EQ(v.truncated()[i], s.truncated);
      EXPECT_FALSE(v.autoreset()[i]);
      if (s.terminated || s.truncated) {
        ++endings;
        ASSERT_EQ(v.final_observations().col(i), s.observation) << "env " << i << " step " << k;
        EXPECT_EQ(v.final_infos()[i].reason, s.info.reason);
        EXPECT_EQ(v.final_infos()[i].terms, s.info.terms);
        const ResetResult r = singles[i]->Reset();  // unseeded: the env's RNG continues
        ASSERT_EQ(v.observations().col(i), r.observation) << "env " << i << " step " << k;
        EXPECT_EQ(v.infos()[i].step, 0);
      } else {
        ASSERT_EQ(v.observations().col(i), s.observation) << "env " << i << " step " << k;
        EXPECT_EQ(v.infos()[i].terms, s.info.terms);
      }
    }
  }
  EXPECT_GE(endings, 3 * (130 / 40));  // every env ended at least at each time limit
}

TEST(VectorEnv, EnvDrivenOutOfBoundsReportsItsEndThenResetsAtTheNextStep) {
  VectorEnv v(NavigationEnv(), {.num_envs = 3, .num_threads = 2});
  auto& nav = dynamic_cast<NavigationEnv&>(v.env(1));
  nav.SetNextStart(Pose2{2.4, 0.0, 0.0});  // 0.1 m from the +x bound, facing it
  v.Reset(7);
  EXPECT_DOUBLE_EQ(v.observations()(0, 1), 2.4);
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2, 3);
  a(0, 1) = 1.0;  // full forward
  int end_step = -1;
  for (int k = 0; k < 60 && end_step < 0; ++k) {
    v.Step(a);
    if (v.terminated()[1]) end_step = k;
  }
  ASSERT_GE(end_step, 0) << "env 1 never reached the boundary";
  // The ending step reports the final observation, the boundary reward and the reason.
  EXPECT_GE(v.observations()(0, 1), 2.5);
  EXPECT_FALSE(v.truncated()[1]);
  EXPECT_FALSE(v.autoreset()[1]);
  EXPECT_EQ(v.infos()[1].reason, TerminationReason::kBoundary);
  EXPECT_EQ(v.infos()[1].term("r_c"), -100.0);
  EXPECT_NEAR(v.rewards()[1], v.infos()[1].terms.sum(), 1e-12);
  EXPECT_FALSE(v.terminated()[0] || v.terminated()[2]);

  // Next step: env 1's action is ignored (a NaN is not even validated) and it is reset from its
  // continuing RNG, exactly as a single env seeded 7 + 1 would be after the same episode.
  NavigationEnv single;
  single.SetNextStart(Pose2{2.4, 0.0, 0.0});
  single.Reset(8);
  for (int k = 0; k <= end_step; ++k)
    single.Step(Eigen::Vector2d(1.0, 0.0));
  const ResetResult expected = single.Reset();
  a(0, 1) = std::numeric_limits<double>::quiet_NaN();
  const Eigen::MatrixXd before = v.observations();
  v.Step(a);
  EXPECT_EQ(v.observations().col(1), expected.observation);
  EXPECT_LE(v.observations().col(1).head<2>().norm(), 2.0);  // inside the start disc
  EXPECT_EQ(v.rewards()[1], 0.0);
  EXPECT_FALSE(v.terminated()[1] || v.truncated()[1]);
  EXPECT_TRUE(v.autoreset()[1]);
  EXPECT_EQ(v.infos()[1].step, 0);
  EXPECT_EQ(v.infos()[1].reason, TerminationReason::kNone);
  EXPECT_FALSE(v.autoreset()[0] || v.autoreset()[2]);
  EXPECT_EQ(v.infos()[0].step, end_step + 2);         // the others kept stepping
  EXPECT_EQ(v.observations().col(0), before.col(0));  // zero action from rest: no motion
  // The step after that is an ordinary step again (a NaN is now rejected).
  EXPECT_THROW(v.Step(a), std::invalid_argument);
  a(0, 1) = 0.0;
  v.Step(a);
  EXPECT_FALSE(v.autoreset()[1]);
  EXPECT_EQ(v.infos()[1].step, 1);
}

TEST(VectorEnv, TimeLimitTruncatesEveryEnvThenAllReset) {
  VectorEnv v(NavigationEnv(ShortEpisodes(5)), {.num_envs = 4, .num_threads = 2});
  v.Reset(1);
  const Eigen::MatrixXd zero = Eigen::MatrixXd::Zero(2, 4);
  for (int k = 0; k < 5; ++k)
    v.Step(zero);
  EXPECT_TRUE(v.truncated().all());
  EXPECT_FALSE(v.terminated().any());
  for (const Info& info : v.infos()) {
    EXPECT_EQ(info.reason, TerminationReason::kTimeLimit);
    EXPECT_EQ(info.step, 5);
  }
  v.Step(zero);
  EXPECT_TRUE(v.autoreset().all());
  EXPECT_FALSE(v.truncated().any());
  EXPECT_TRUE((v.rewards().array() == 0.0).all());
}

TEST(VectorEnv, ResetSeedsEnvIWithSeedPlusIAndUnseededResetContinues) {
  VectorEnv v(NavigationEnv(), {.num_envs = 4, .num_threads = 2});
  v.Reset(100);
  const Eigen::MatrixXd first = v.observations();
  std::vector<std::unique_ptr<NavigationEnv>> singles;
  for (int i = 0; i < 4; ++i) {
    singles.push_back(std::make_unique<NavigationEnv>());
    EXPECT_EQ(first.col(i), singles[i]->Reset(100 + i).observation) << "env " << i;
  }
  EXPECT_NE(first.col(0), first.col(1));
  v.Reset();
  for (int i = 0; i < 4; ++i)
    EXPECT_EQ(v.observations().col(i), singles[i]->Reset().observation) << "env " << i;
  v.Reset(100);
  EXPECT_EQ(v.observations(), first);
  v.Reset(101);
  EXPECT_EQ(v.observations().col(0), first.col(1));  // env 0 now has seed 101
  EXPECT_FALSE(v.autoreset().any());
  EXPECT_TRUE((v.rewards().array() == 0.0).all());
}

TEST(VectorEnv, ResetWithOneSeedPerEnvSeedsEachAndAnEmptyEntryContinuesItsRng) {
  VectorEnv v(NavigationEnv(), {.num_envs = 3, .num_threads = 2});
  std::vector<std::unique_ptr<NavigationEnv>> singles;
  for (int i = 0; i < 3; ++i)
    singles.push_back(std::make_unique<NavigationEnv>());
  v.Reset(50);
  for (int i = 0; i < 3; ++i)
    singles[i]->Reset(50 + i);
  const std::vector<std::optional<std::uint64_t>> seeds = {9, std::nullopt, 3};
  v.Reset(seeds);
  EXPECT_EQ(v.observations().col(0), singles[0]->Reset(9).observation);
  EXPECT_EQ(v.observations().col(1), singles[1]->Reset().observation);  // continues seed 51's RNG
  EXPECT_EQ(v.observations().col(2), singles[2]->Reset(3).observation);
  EXPECT_NE(v.observations().col(0), v.observations().col(2));
  // A later seed-less or single-seed Reset no longer sees the list.
  v.Reset(50);
  EXPECT_EQ(v.observations().col(1), singles[1]->Reset(51).observation);
  const std::vector<std::optional<std::uint64_t>> two = {1, 2};
  EXPECT_THROW(
      {
        try {
          v.Reset(two);
        } catch (const std::invalid_argument& e) {
          EXPECT_STREQ(e.what(), "vector env: seeds: expected 3 seeds (one per env), got 2");
          throw;
        }
      },
      std::invalid_argument);
}

TEST(VectorEnv, RejectsBadActionsBeforeAnyEnvMoves) {
  VectorEnv v(NavigationEnv(), {.num_envs = 4, .num_threads = 2});
  EXPECT_THROW(v.Step(Eigen::MatrixXd::Zero(2, 4)), std::logic_error);  // before Reset
  v.Reset(5);
  const Eigen::MatrixXd start = v.observations();
  EXPECT_THROW(v.Step(Eigen::MatrixXd::Zero(3, 4)), std::invalid_argument);
  EXPECT_THROW(v.Step(Eigen::MatrixXd::Zero(2, 3)), std::invalid_argument);
  Eigen::MatrixXd a = Eigen::MatrixXd::Constant(2, 4, 0.5);
  a(1, 2) = std::numeric_limits<double>::infinity();
  try {
    v.Step(a);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("env 2"), std::string::npos) << e.what();
  }
  EXPECT_EQ(v.observations(), start);
  for (const Info& info : v.infos())
    EXPECT_EQ(info.step, 0);
  // The rejected call moved nothing: the next valid step equals a fresh batch's first step.
  a(1, 2) = 0.5;
  v.Step(a);
  VectorEnv fresh(NavigationEnv(), {.num_envs = 4, .num_threads = 1});
  fresh.Reset(5);
  fresh.Step(a);
  EXPECT_EQ(v.observations(), fresh.observations());
  EXPECT_EQ(v.rewards(), fresh.rewards());
}

TEST(VectorEnv, AnEnvThatThrowsIsReportedTruncatedAndTheLowestIndexErrorIsRethrown) {
  // Envs 1 and 3 throw on their third step; the others run on.
  const EnvFactory factory = [](int i) -> std::unique_ptr<Env> {
    if (i % 2 == 1) return std::make_unique<CounterEnv>(100, 2, "env " + std::to_string(i));
    return std::make_unique<CounterEnv>(100);
  };
  VectorEnv v(factory, {.num_envs = 4, .num_threads = 2});
  v.Reset(9);
  const Eigen::MatrixXd a = Eigen::MatrixXd::Constant(2, 4, 0.25);
  v.Step(a);
  v.Step(a);
  const Eigen::MatrixXd before = v.observations();
  try {
    v.Step(a);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "env 1");  // the lowest index, whichever thread finished first
  }
  for (int i : {0, 2}) {
    EXPECT_NEAR(v.observations()(0, i), before(0, i) + 0.25, 1e-15);
    EXPECT_EQ(v.infos()[i].step, 3);
    EXPECT_FALSE(v.truncated()[i]);
  }
  for (int i : {1, 3}) {
    EXPECT_EQ(v.observations().col(i), before.col(i));
    EXPECT_TRUE(v.truncated()[i]);
    EXPECT_FALSE(v.terminated()[i]);
    EXPECT_EQ(v.rewards()[i], 0.0);
    EXPECT_EQ(v.infos()[i].reason, TerminationReason::kNumerical);
  }
  v.Step(a);  // no error now: the failed envs are reset, the others step
  EXPECT_TRUE(v.autoreset()[1] && v.autoreset()[3]);
  EXPECT_FALSE(v.autoreset()[0] || v.autoreset()[2]);
  EXPECT_EQ(v.observations()(1, 1), 0.0);
  EXPECT_EQ(v.infos()[0].step, 4);
}

TEST(VectorEnv, StepsWithoutAllocatingAfterTheFirstEpisode) {
  if (test::CountsMalloc()) {
    // The counter sees Eigen's allocations too.
    const test::AllocationCounter probe_counter;
    Eigen::VectorXd probe(7);
    const long probe_allocations = probe_counter.count();
    probe.setZero();
    EXPECT_EQ(probe.sum(), 0.0);
    ASSERT_EQ(probe_allocations, 1);
  }
  // Plain steps of navigation envs, on two threads.
  {
    VectorEnv v(NavigationEnv(), {.num_envs = 4, .num_threads = 2});
    v.Reset(3);
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2, 4);
    a.row(1).setConstant(0.1);  // turn on the spot: no env reaches the boundary
    v.Step(a);
    const test::AllocationCounter counter;
    for (int k = 0; k < 150; ++k)
      v.Step(a);
    const long allocations = counter.count();
    EXPECT_FALSE(v.terminated().any() || v.truncated().any());
    EXPECT_EQ(allocations, 0);
  }
  // Autoresets: the VectorEnv machinery adds nothing to what the env's own Reset allocates
  // (CounterEnv's: nothing).
  {
    VectorEnv v(CounterEnv(3), {.num_envs = 5, .num_threads = 3});
    v.Reset(3);
    const Eigen::MatrixXd a = Eigen::MatrixXd::Constant(2, 5, 0.1);
    for (int k = 0; k < 8; ++k)
      v.Step(a);
    const test::AllocationCounter counter;
    long resets = 0;
    for (int k = 0; k < 200; ++k) {
      v.Step(a);
      resets += v.autoreset().count();
    }
    const long allocations = counter.count();
    EXPECT_EQ(resets, 5 * 50);
    EXPECT_EQ(allocations, 0);
  }
}

TEST(VectorEnv, ValidatesItsConfigurationAndFactory) {
  const auto make = [](const VectorEnvConfig& c) { VectorEnv v(NavigationEnv(), c); };
  EXPECT_THROW(make({.num_envs = 0}), std::invalid_argument);
  EXPECT_THROW(make({.num_envs = 2, .num_threads = 0}), std::invalid_argument);
  EXPECT_THROW(make({.num_envs = 2, .spin_rounds = -1}), std::invalid_argument);
  const VectorEnv clamped(NavigationEnv(), {.num_envs = 2, .num_threads = 8});
  EXPECT_EQ(clamped.num_threads(), 2);
  EXPECT_EQ(clamped.num_envs(), 2);
  EXPECT_EQ(clamped.observations().rows(), 6);
  EXPECT_EQ(clamped.single_action_space().size(), 2);
  EXPECT_THROW((void)clamped.env(2), std::out_of_range);
  const auto from = [](const EnvFactory& factory, int n) { VectorEnv v(factory, {.num_envs = n}); };
  try {
    from(
        [](int i) -> std::unique_ptr<Env> {
          if (i == 2) return std::make_unique<CounterEnv>();  // 2 observations, not 6
          return std::make_unique<NavigationEnv>();
        },
        3);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("env 2: observation size: expected 6"), std::string::npos)
        << e.what();
  }
  const EnvFactory null_at_1 = [](int i) -> std::unique_ptr<Env> {
    return i == 1 ? nullptr : std::make_unique<NavigationEnv>();
  };
  EXPECT_THROW(from(null_at_1, 2), std::invalid_argument);
}

// Wraps an env and counts its steps in a shared counter (read by a test while the batch runs).
class TallyEnv final : public Env {
 public:
  TallyEnv(std::unique_ptr<Env> inner, std::atomic<int>* steps)
      : inner_(std::move(inner)), steps_(steps) {}
  const EnvSpec& spec() const override { return inner_->spec(); }
  void ResetInto(std::optional<std::uint64_t> seed, ResetResult* out) override {
    inner_->ResetInto(seed, out);
  }
  void StepInto(const Eigen::Ref<const Eigen::VectorXd>& action, StepResult* out) override {
    inner_->StepInto(action, out);
    steps_->fetch_add(1, std::memory_order_relaxed);
  }
  std::unique_ptr<Env> Clone() const override {
    return std::make_unique<TallyEnv>(inner_->Clone(), steps_);
  }

 private:
  std::unique_ptr<Env> inner_;
  std::atomic<int>* steps_;
};

TEST(VectorEnv, StepAlongsideRunsOnceOnTheCallerAndLeavesTheBatchAsAPlainStep) {
  for (int threads : {1, 2, 3}) {
    VectorEnv plain(NavigationEnv(ShortEpisodes(7)), {.num_envs = 5, .num_threads = threads});
    VectorEnv hooked(NavigationEnv(ShortEpisodes(7)), {.num_envs = 5, .num_threads = threads});
    plain.Reset(31);
    hooked.Reset(31);
    std::mt19937_64 rng(5);
    int calls = 0;
    const std::thread::id caller = std::this_thread::get_id();
    for (int k = 0; k < 20; ++k) {  // through two autoresets
      const Eigen::MatrixXd a = RandomActions(rng, 5);
      plain.Step(a);
      hooked.Step(a, [&] {
        ++calls;
        EXPECT_EQ(std::this_thread::get_id(), caller);
      });
      ASSERT_TRUE(BitEqual(Capture(plain), Capture(hooked))) << "threads " << threads << " k " << k;
    }
    EXPECT_EQ(calls, 20) << "threads " << threads;
  }
}

TEST(VectorEnv, WorkersTakeTheCallersEnvsWhileAlongsideRuns) {
  // With 2 threads the caller owns envs 0-3; while `alongside` waits, the worker steps all 8.
  std::atomic<int> steps{0};
  const EnvFactory factory = [&steps](int) {
    return std::make_unique<TallyEnv>(std::make_unique<CounterEnv>(100), &steps);
  };
  VectorEnv v(factory, {.num_envs = 8, .num_threads = 2, .spin_rounds = 0});
  v.Reset(3);
  int seen = -1;
  v.Step(Eigen::MatrixXd::Constant(2, 8, 0.5), [&] {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (steps.load() < 8 && std::chrono::steady_clock::now() < deadline)
      std::this_thread::yield();
    seen = steps.load();
  });
  EXPECT_EQ(seen, 8);  // every env, the caller's 4 included, was stepped before it returned
  for (int i = 0; i < 8; ++i)
    EXPECT_EQ(v.infos()[i].step, 1) << i;
}

TEST(VectorEnv, AnAlongsideThatThrowsStillCompletesTheStep) {
  VectorEnv plain(CounterEnv(100), {.num_envs = 4, .num_threads = 2});
  VectorEnv hooked(CounterEnv(100), {.num_envs = 4, .num_threads = 2});
  plain.Reset(8);
  hooked.Reset(8);
  const Eigen::MatrixXd a = Eigen::MatrixXd::Constant(2, 4, 0.125);
  plain.Step(a);
  try {
    hooked.Step(a, [] { throw std::runtime_error("alongside failed"); });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "alongside failed");
  }
  EXPECT_TRUE(BitEqual(Capture(plain), Capture(hooked)));
  plain.Step(a);
  hooked.Step(a, [] {});
  EXPECT_TRUE(BitEqual(Capture(plain), Capture(hooked)));
  // A rejected action is thrown before alongside would run.
  int calls = 0;
  Eigen::MatrixXd bad = a;
  bad(0, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(hooked.Step(bad, [&] { ++calls; }), std::invalid_argument);
  EXPECT_EQ(calls, 0);
}

TEST(VectorEnv, ConstructsAndJoinsRepeatedly) {
  // Workers that never ran, and workers stopped right after a step, both join.
  for (int k = 0; k < 40; ++k) {
    VectorEnv v(CounterEnv(3), {.num_envs = 4, .num_threads = 4, .spin_rounds = k % 2 ? 0 : 100});
    if (k % 3 == 0) continue;
    v.Reset(static_cast<std::uint64_t>(k));
    v.Step(Eigen::MatrixXd::Zero(2, 4));
    EXPECT_EQ(v.infos()[3].step, 1);
  }
}

}  // namespace
}  // namespace rlnav
