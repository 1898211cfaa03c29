#include "rlnav/eval/check_env.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <initializer_list>
#include <iomanip>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <sstream>
#include <utility>

#include "rlnav/io/text.h"

namespace rlnav {
namespace {

// Tolerance of reward == sum(info.terms): the terms may be summed in another order.
constexpr double kRewardSumTolerance = 1e-9;

std::string Num(double x) {
  std::ostringstream os;
  os << std::setprecision(17) << x;
  return os.str();
}

std::string Vec(const Eigen::Ref<const Eigen::VectorXd>& v) {
  std::ostringstream os;
  os << std::setprecision(17) << "[";
  for (Eigen::Index i = 0; i < v.size(); ++i)
    os << (i ? ", " : "") << v[i];
  os << "]";
  return os.str();
}

bool BitEqual(double a, double b) {
  return std::memcmp(&a, &b, sizeof(double)) == 0;
}

bool BitEqual(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() != b.size()) return false;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    if (!BitEqual(a[i], b[i])) return false;
  }
  return true;
}

// One entry of a recorded rollout: a reset (reward 0, flags false) or a step.
struct Sample {
  bool is_reset = false;
  Eigen::VectorXd observation;
  double reward = 0.0;
  bool terminated = false;
  bool truncated = false;
  Eigen::VectorXd terms;
  TerminationReason reason = TerminationReason::kNone;
};
using Trajectory = std::vector<Sample>;

// "" if equal, else where and how the first difference shows.
std::string CompareTrajectories(const Trajectory& a, const Trajectory& b) {
  const std::size_t n = std::min(a.size(), b.size());
  long steps = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const Sample& x = a[k];
    const Sample& y = b[k];
    std::string what;
    if (x.is_reset != y.is_reset) {
      what = "one run reset, the other stepped";
    } else if (!BitEqual(x.observation, y.observation)) {
      what = "observation " + Vec(x.observation);
      what += " vs ";
      what += Vec(y.observation);
    } else if (!BitEqual(x.reward, y.reward)) {
      what = "reward " + Num(x.reward);
      what += " vs ";
      what += Num(y.reward);
    } else if (x.terminated != y.terminated || x.truncated != y.truncated || x.reason != y.reason) {
      what = "termination flags or reason differ";
    } else if (!BitEqual(x.terms, y.terms)) {
      what = "info.terms " + Vec(x.terms);
      what += " vs ";
      what += Vec(y.terms);
    }
    if (!what.empty()) {
      std::string m = x.is_reset ? "at the reset after step " : "at step ";
      m += std::to_string(x.is_reset ? steps : steps + 1);
      m += ": ";
      m += what;
      return m;
    }
    if (!x.is_reset) ++steps;
  }
  if (a.size() != b.size()) return "the runs have different lengths";
  return "";
}

Eigen::Vector2d RandomAction(std::mt19937_64& rng, double bound) {
  std::uniform_real_distribution<double> u(-bound, bound);
  const double a = u(rng);
  return {a, u(rng)};
}

std::vector<Eigen::Vector2d> RandomActions(std::uint64_t seed, int n, double bound) {
  std::mt19937_64 rng(seed);
  std::vector<Eigen::Vector2d> actions;
  actions.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k)
    actions.push_back(RandomAction(rng, bound));
  return actions;
}

Sample FromReset(const ResetResult& r) {
  Sample s;
  s.is_reset = true;
  s.observation = r.observation;
  s.terms = r.info.terms;
  s.reason = r.info.reason;
  return s;
}

Sample FromStep(const StepResult& r) {
  Sample s;
  s.observation = r.observation;
  s.reward = r.reward;
  s.terminated = r.terminated;
  s.truncated = r.truncated;
  s.terms = r.info.terms;
  s.reason = r.info.reason;
  return s;
}

// Reset(seed), then one step per action; an ended episode is followed by an unseeded Reset, so
// the run also covers the RNG's continuation.
Trajectory Rollout(Env& env, std::uint64_t seed, const std::vector<Eigen::Vector2d>& actions) {
  Trajectory t;
  t.reserve(actions.size() + 8);
  ResetResult reset;
  StepResult step;
  env.ResetInto(seed, &reset);
  t.push_back(FromReset(reset));
  for (const Eigen::Vector2d& a : actions) {
    env.StepInto(a, &step);
    t.push_back(FromStep(step));
    if (step.terminated || step.truncated) {
      env.ResetInto(std::nullopt, &reset);
      t.push_back(FromReset(reset));
    }
  }
  return t;
}

bool IsTerminal(TerminationReason r) {
  return r == TerminationReason::kSuccess || r == TerminationReason::kCollision ||
         r == TerminationReason::kBoundary;
}
bool IsTruncating(TerminationReason r) {
  return r == TerminationReason::kTimeLimit || r == TerminationReason::kLeaderFailed ||
         r == TerminationReason::kNumerical;
}

// Runs `fn` expecting it to throw E; "" if it did, else what happened instead.
template <typename E>
std::string ExpectThrow(const std::function<void()>& fn, const char* expected) {
  try {
    fn();
  } catch (const E&) {
    return "";
  } catch (const std::exception& e) {
    std::string m = "threw another exception instead of ";
    m += expected;
    m += ": ";
    m += e.what();
    return m;
  } catch (...) {
    std::string m = "threw a non-std exception instead of ";
    m += expected;
    return m;
  }
  std::string m = "did not throw ";
  m += expected;
  return m;
}

// The first violation of each property seen during the random run.
struct RandomRunFindings {
  std::string in_space, reward_finite, reward_sum, info_terms, info_fields, termination;
};

class Checker {
 public:
  Checker(Env& env, const CheckEnvOptions& options) : env_(env), options_(options) {
    report_.env_name = std::string(env.name());
  }

  CheckEnvReport Run() {
    CheckSpaces();
    CheckSpec();
    CheckResets();
    CheckRandomRun();
    CheckStepDeterminism();
    CheckActions();
    CheckStepAfterDone();
    CheckClone();
    return std::move(report_);
  }

 private:
  // Adds check `name`: skipped if one of `requires` did not pass, else failed with the message
  // `fn` returns (or the exception it throws), else passed with `description`.
  void Add(const std::string& name, std::initializer_list<const char*> requires_checks,
           const std::string& description, const std::function<std::string()>& fn) {
    CheckResult r{name, CheckStatus::kPassed, description};
    for (const char* dep : requires_checks) {
      if (Status(dep) != CheckStatus::kPassed) {
        r.status = CheckStatus::kSkipped;
        r.message = "requires ";
        r.message += dep;
        r.message += ", which did not pass";
        report_.checks.push_back(std::move(r));
        return;
      }
    }
    std::string failure;
    try {
      failure = fn();
    } catch (const std::exception& e) {
      failure = "unexpected exception: ";
      failure += e.what();
    } catch (...) {
      failure = "unexpected non-std exception";
    }
    if (!failure.empty()) {
      r.status = CheckStatus::kFailed;
      r.message = std::move(failure);
    }
    report_.checks.push_back(std::move(r));
  }

  CheckStatus Status(std::string_view name) const {
    for (const CheckResult& c : report_.checks) {
      if (c.name == name) return c.status;
    }
    return CheckStatus::kSkipped;
  }

  void CheckSpaces() {
    Add("observation_space", {}, "low and high of equal size >= 1, not NaN, low <= high", [&] {
      const Box& b = env_.observation_space();
      if (b.low.size() < 1) return std::string("the space has no elements");
      if (b.low.size() != b.high.size()) {
        std::string m = "low has ";
        m += std::to_string(b.low.size());
        m += " elements, high ";
        m += std::to_string(b.high.size());
        return m;
      }
      for (Eigen::Index i = 0; i < b.low.size(); ++i) {
        if (std::isnan(b.low[i]) || std::isnan(b.high[i]) || b.low[i] > b.high[i]) {
          std::string m = "element ";
          m += std::to_string(i);
          m += ": low = " + Num(b.low[i]);
          m += ", high = " + Num(b.high[i]);
          return m;
        }
      }
      return std::string();
    });
    Add("action_space", {}, "[-1, 1]^2", [&] {
      const Box& b = env_.action_space();
      const Eigen::VectorXd low = Eigen::VectorXd::Constant(2, -1.0);
      const Eigen::VectorXd high = Eigen::VectorXd::Constant(2, 1.0);
      if (!BitEqual(b.low, low) || !BitEqual(b.high, high)) {
        std::string m = "expected low [-1, -1], high [1, 1], got low " + Vec(b.low);
        m += ", high " + Vec(b.high);
        return m;
      }
      return std::string();
    });
  }

  void CheckSpec() {
    Add("spec", {},
        "one agent, robots consistent, reward_terms as the Info's term names, max_steps >= 1, "
        "control_period > 0",
        [&]() -> std::string {
          const EnvSpec& spec = env_.spec();
          if (spec.name.empty()) return "the name is empty";
          if (spec.num_agents() != 1) {
            return "expected 1 agent (robots with agent >= 0), got " +
                   std::to_string(spec.num_agents());
          }
          for (std::size_t i = 0; i < spec.robots.size(); ++i) {
            const RobotSpec& r = spec.robots[i];
            const std::string where = "robots[" + std::to_string(i) + "]";
            if (r.agent < -1 || r.agent > 0) {
              return where + ".agent: expected -1 or 0, got " + std::to_string(r.agent);
            }
            const int n = static_cast<int>(spec.robots.size());
            if (r.role == RobotRole::kFollower &&
                (r.leader < 0 || r.leader >= n || r.leader == static_cast<int>(i))) {
              return where + ".leader: expected the index of another robot, got " +
                     std::to_string(r.leader);
            }
          }
          if (spec.max_steps < 1) {
            return "max_steps: expected >= 1, got " + std::to_string(spec.max_steps);
          }
          if (!(spec.control_period > 0.0) || !std::isfinite(spec.control_period)) {
            return "control_period: expected a finite value > 0, got " + Num(spec.control_period);
          }
          const ResetResult r = env_.Reset(options_.seed);
          const std::vector<std::string> names(r.info.term_names.begin(), r.info.term_names.end());
          if (names != spec.reward_terms) {
            std::string m = "reward_terms has " + std::to_string(spec.reward_terms.size());
            m += " names, the reset Info " + std::to_string(names.size());
            for (std::size_t j = 0; j < names.size() && j < spec.reward_terms.size(); ++j) {
              if (names[j] != spec.reward_terms[j]) {
                m += "; term " + std::to_string(j) + " is '" + spec.reward_terms[j] +
                     "' in the spec, '" + names[j] + "' in the Info";
                break;
              }
            }
            return m;
          }
          return std::string();
        });
  }

  void CheckResets() {
    Add("reset_determinism", {},
        "same seed -> bit-equal observation, different seed -> different, unseeded resets "
        "continue the RNG reproducibly",
        [&] {
          const std::uint64_t s = options_.seed;
          const Eigen::VectorXd a = env_.Reset(s).observation;
          const Eigen::VectorXd b = env_.Reset(s).observation;
          if (!BitEqual(a, b)) {
            std::string m = "Reset(seed) twice gave " + Vec(a);
            m += " and " + Vec(b);
            return m;
          }
          const Eigen::VectorXd c = env_.Reset(s + 1).observation;
          if (BitEqual(a, c)) return "Reset(seed) and Reset(seed + 1) gave the same " + Vec(a);
          env_.Reset(s);
          const Eigen::VectorXd u1 = env_.Reset().observation;
          const Eigen::VectorXd u2 = env_.Reset().observation;
          env_.Reset(s);
          const Eigen::VectorXd v1 = env_.Reset().observation;
          if (!BitEqual(u1, v1)) {
            std::string m = "Reset() after Reset(seed) is not reproducible: " + Vec(u1);
            m += " vs " + Vec(v1);
            return m;
          }
          if (BitEqual(u1, u2)) return "two unseeded Reset() gave the same " + Vec(u1);
          return std::string();
        });
  }

  // One long random run feeds six checks; an exception during it fails all six.
  void CheckRandomRun() {
    RandomRunFindings f;
    std::string crash;
    try {
      RandomRun(&f);
    } catch (const std::exception& e) {
      crash = "unexpected exception during the random run: ";
      crash += e.what();
    }
    auto result = [&crash](const std::string& finding) {
      return [&crash, &finding] { return crash.empty() ? finding : crash; };
    };
    const std::string n = std::to_string(options_.random_steps);
    Add("observation_in_space", {"observation_space"},
        "the observation after every reset and each of " + n + " random steps", result(f.in_space));
    Add("reward_finite", {}, "every reward of " + n + " random steps", result(f.reward_finite));
    Add("reward_equals_terms", {}, "reward == sum(info.terms) within 1e-9 at every step",
        result(f.reward_sum));
    Add("info_terms", {},
        "at least one term; names non-empty, unique and fixed; one value per name",
        result(f.info_terms));
    Add("info_fields", {},
        "info.step counts steps since reset; time >= 0 and non-decreasing; d_goal finite >= 0; "
        "d_min not NaN",
        result(f.info_fields));
    Add("termination_semantics", {},
        "success/collision/boundary => terminated only; time_limit/leader_failed/numerical => "
        "truncated only; none => neither",
        result(f.termination));
  }

  void RandomRun(RandomRunFindings* f) {
    std::mt19937_64 rng(options_.seed ^ 0x9e3779b97f4a7c15ULL);
    ResetResult reset;
    StepResult step;
    const Box& space = env_.observation_space();
    std::vector<std::string> names;
    long episode = 0;
    long k = 0;  // step within the episode
    double last_time = 0.0;
    auto where = [&](bool after_reset) {
      std::string w = after_reset ? "after reset " : "at step ";
      w += std::to_string(after_reset ? episode : k);
      if (!after_reset) w += " of episode " + std::to_string(episode);
      w += ": ";
      return w;
    };
    auto note = [](std::string* slot, std::string msg) {
      if (slot->empty()) *slot = std::move(msg);
    };
    auto inspect = [&](const Eigen::VectorXd& obs, const Info& info, bool after_reset) {
      if (f->in_space.empty()) {
        if (obs.size() != space.low.size() || obs.size() > space.high.size()) {
          note(&f->in_space, where(after_reset) + "observation size " + std::to_string(obs.size()) +
                                 ", space size " + std::to_string(space.low.size()));
        } else {
          for (Eigen::Index i = 0; i < obs.size(); ++i) {
            if (!(obs[i] >= space.low[i] && obs[i] <= space.high[i])) {
              std::string m = where(after_reset) + "observation[" + std::to_string(i);
              m += "] = " + Num(obs[i]);
              m += " outside [" + Num(space.low[i]);
              m += ", " + Num(space.high[i]);
              m += "]";
              note(&f->in_space, std::move(m));
              break;
            }
          }
        }
      }
      // Terms: non-empty, unique, fixed names with one value each.
      std::vector<std::string> now(info.term_names.begin(), info.term_names.end());
      if (now.empty()) note(&f->info_terms, where(after_reset) + "no reward terms");
      if (info.terms.size() != static_cast<Eigen::Index>(now.size())) {
        note(&f->info_terms, where(after_reset) + std::to_string(now.size()) + " names but " +
                                 std::to_string(info.terms.size()) + " values");
      }
      for (std::size_t i = 0; i < now.size(); ++i) {
        if (now[i].empty())
          note(&f->info_terms,
               where(after_reset) + "term " + std::to_string(i) + " has an empty name");
        for (std::size_t j = 0; j < i; ++j) {
          if (now[i] == now[j]) {
            note(&f->info_terms, where(after_reset) + "term name '" + now[i] + "' repeats");
          }
        }
      }
      if (names.empty()) {
        names = now;
      } else if (names != now) {
        note(&f->info_terms, where(after_reset) + "the term names changed");
      }
      // Fields.
      if (info.step != (after_reset ? 0 : k)) {
        note(&f->info_fields, where(after_reset) + "info.step = " + std::to_string(info.step) +
                                  ", expected " + std::to_string(after_reset ? 0 : k));
      }
      if (!std::isfinite(info.time) || info.time < 0.0 || (!after_reset && info.time < last_time)) {
        note(&f->info_fields, where(after_reset) + "info.time = " + Num(info.time) + " (previous " +
                                  Num(last_time) + ")");
      }
      last_time = info.time;
      if (!std::isfinite(info.d_goal) || info.d_goal < 0.0) {
        note(&f->info_fields, where(after_reset) + "info.d_goal = " + Num(info.d_goal));
      }
      if (std::isnan(info.d_min)) note(&f->info_fields, where(after_reset) + "info.d_min is NaN");
      if (after_reset && info.reason != TerminationReason::kNone) {
        note(&f->termination, where(true) + "info.reason = " + std::string(ToString(info.reason)) +
                                  ", expected none");
      }
    };

    env_.ResetInto(options_.seed, &reset);
    inspect(reset.observation, reset.info, true);
    for (int n = 0; n < options_.random_steps; ++n) {
      env_.StepInto(RandomAction(rng, 1.0), &step);
      ++k;
      inspect(step.observation, step.info, false);
      if (!std::isfinite(step.reward)) {
        note(&f->reward_finite, where(false) + "reward = " + Num(step.reward));
      }
      const double sum = step.info.terms.sum();
      if (!(step.reward == sum || std::abs(step.reward - sum) <= kRewardSumTolerance)) {
        note(&f->reward_sum, where(false) + "reward = " + Num(step.reward) +
                                 ", sum of terms = " + Num(sum) + " " + Vec(step.info.terms));
      }
      const TerminationReason r = step.info.reason;
      const bool ok = IsTerminal(r)     ? step.terminated && !step.truncated
                      : IsTruncating(r) ? step.truncated && !step.terminated
                                        : !step.terminated && !step.truncated;
      if (!ok) {
        std::string m = where(false) + "reason " + std::string(ToString(r));
        m += " with terminated = ";
        m += step.terminated ? "true" : "false";
        m += ", truncated = ";
        m += step.truncated ? "true" : "false";
        note(&f->termination, std::move(m));
      }
      if (step.terminated || step.truncated) {
        ++episode;
        k = 0;
        env_.ResetInto(std::nullopt, &reset);
        inspect(reset.observation, reset.info, true);
      }
    }
  }

  void CheckStepDeterminism() {
    actions_ = RandomActions(options_.seed + 1, options_.trajectory_steps, 1.0);
    Add("step_determinism", {"reset_determinism"},
        "two runs of " + std::to_string(options_.trajectory_steps) +
            " steps from Reset(seed) with the same actions are bit-equal",
        [&] {
          reference_ = Rollout(env_, options_.seed, actions_);
          const std::string d =
              CompareTrajectories(reference_, Rollout(env_, options_.seed, actions_));
          return d.empty() ? d : "second run differs " + d;
        });
  }

  void CheckActions() {
    Add("action_wrong_size", {}, "actions of 0, 1 and 3 values throw std::invalid_argument", [&] {
      // Views into a longer buffer: an env that reads past the end reads our zeros.
      Eigen::VectorXd buffer = Eigen::VectorXd::Zero(8);
      StepResult out;
      for (int n : {0, 1, 3}) {
        env_.Reset(options_.seed);
        const std::string e = ExpectThrow<std::invalid_argument>(
            [&] { env_.StepInto(buffer.head(n), &out); }, "std::invalid_argument");
        if (!e.empty()) return "an action of " + std::to_string(n) + " values " + e;
      }
      return std::string();
    });
    const double inf = std::numeric_limits<double>::infinity();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const std::vector<Eigen::Vector2d> bad{{nan, 0.0}, {0.0, nan}, {inf, 0.0}, {0.0, -inf}};
    Add("action_non_finite", {}, "actions with a NaN or an infinity throw std::invalid_argument",
        [&] {
          StepResult out;
          for (const Eigen::Vector2d& a : bad) {
            env_.Reset(options_.seed);
            const std::string e = ExpectThrow<std::invalid_argument>(
                [&] { env_.StepInto(a, &out); }, "std::invalid_argument");
            if (!e.empty()) return "the action " + Vec(a) + " " + e;
          }
          return std::string();
        });
    Add("rejected_action_no_effect", {"step_determinism", "action_wrong_size", "action_non_finite"},
        "a rejected action leaves the env as it was: the run continues bit-equal", [&] {
          Trajectory t;
          ResetResult reset;
          StepResult step;
          Eigen::VectorXd wrong = Eigen::VectorXd::Zero(3);
          env_.ResetInto(options_.seed, &reset);
          t.push_back(FromReset(reset));
          for (std::size_t k = 0; k < actions_.size(); ++k) {
            if (k < 8) {
              try {
                if (k % 2 == 0) {
                  env_.StepInto(bad[k / 2], &step);
                } else {
                  env_.StepInto(wrong, &step);
                }
              } catch (const std::invalid_argument&) {
              }
            }
            env_.StepInto(actions_[k], &step);
            t.push_back(FromStep(step));
            if (step.terminated || step.truncated) {
              env_.ResetInto(std::nullopt, &reset);
              t.push_back(FromReset(reset));
            }
          }
          const std::string d = CompareTrajectories(reference_, t);
          return d.empty() ? d : "the run with rejected actions differs " + d;
        });
    Add("action_clipping", {"step_determinism"},
        "actions in [-3, 3]^2 give the same run as the same actions clipped to [-1, 1]", [&] {
          const std::vector<Eigen::Vector2d> raw =
              RandomActions(options_.seed + 2, options_.trajectory_steps, 3.0);
          std::vector<Eigen::Vector2d> clipped = raw;
          for (Eigen::Vector2d& a : clipped)
            a = a.cwiseMax(-1.0).cwiseMin(1.0);
          const std::string d = CompareTrajectories(Rollout(env_, options_.seed, clipped),
                                                    Rollout(env_, options_.seed, raw));
          return d.empty() ? d : "the unclipped run differs " + d;
        });
  }

  void CheckStepAfterDone() {
    Add("step_after_done", {},
        "Step after the episode ended throws std::logic_error; Reset makes the env usable again",
        [&] {
          std::mt19937_64 rng(options_.seed + 3);
          StepResult step;
          env_.Reset(options_.seed);
          bool done = false;
          for (int k = 0; k < options_.max_episode_steps && !done; ++k) {
            env_.StepInto(RandomAction(rng, 1.0), &step);
            done = step.terminated || step.truncated;
          }
          if (!done) {
            return "no episode ended within " + std::to_string(options_.max_episode_steps) +
                   " random steps";
          }
          const std::string e = ExpectThrow<std::logic_error>(
              [&] { env_.StepInto(Eigen::Vector2d::Zero(), &step); }, "std::logic_error");
          if (!e.empty()) return "Step after the end " + e;
          env_.Reset();
          env_.StepInto(Eigen::Vector2d::Zero(), &step);
          return std::string();
        });
  }

  void CheckClone() {
    Add("clone", {"step_determinism"},
        "Clone() has the same name and spaces and reproduces the seeded run; stepping it leaves "
        "the original's run unchanged",
        [&] {
          const std::unique_ptr<Env> copy = env_.Clone();
          if (!copy) return std::string("Clone() returned null");
          if (copy->name() != env_.name()) {
            return "the clone's name is '" + std::string(copy->name()) + "'";
          }
          if (!BitEqual(copy->observation_space().low, env_.observation_space().low) ||
              !BitEqual(copy->observation_space().high, env_.observation_space().high) ||
              !BitEqual(copy->action_space().low, env_.action_space().low) ||
              !BitEqual(copy->action_space().high, env_.action_space().high)) {
            return std::string("the clone's spaces differ");
          }
          std::string d = CompareTrajectories(reference_, Rollout(*copy, options_.seed, actions_));
          if (!d.empty()) return "the clone's run differs " + d;
          d = CompareTrajectories(reference_, Rollout(env_, options_.seed, actions_));
          if (!d.empty()) return "after the clone ran, the original's run differs " + d;
          return std::string();
        });
  }

  Env& env_;
  CheckEnvOptions options_;
  CheckEnvReport report_;
  std::vector<Eigen::Vector2d> actions_;  // the seeded action sequence of the trajectories
  Trajectory reference_;                  // the original's first seeded run
};

}  // namespace

std::string_view ToString(CheckStatus status) {
  static constexpr EnumNames<CheckStatus, 3> kNames{{{
      {CheckStatus::kPassed, "passed"},
      {CheckStatus::kFailed, "failed"},
      {CheckStatus::kSkipped, "skipped"},
  }}};
  return kNames.Name(status);
}

bool CheckEnvReport::passed() const {
  return std::all_of(checks.begin(), checks.end(),
                     [](const CheckResult& c) { return c.status == CheckStatus::kPassed; });
}

const CheckResult& CheckEnvReport::check(std::string_view name) const {
  for (const CheckResult& c : checks) {
    if (c.name == name) return c;
  }
  throw std::invalid_argument("CheckEnv report: no check '" + std::string(name) + "'");
}

std::vector<std::string> CheckEnvReport::failed() const {
  std::vector<std::string> names;
  for (const CheckResult& c : checks) {
    if (c.status == CheckStatus::kFailed) names.push_back(c.name);
  }
  return names;
}

std::string CheckEnvReport::Summary() const {
  std::string s;
  for (const CheckResult& c : checks) {
    s += "[";
    s += ToString(c.status);
    s += "] ";
    s += c.name;
    s += ": ";
    s += c.message;
    s += "\n";
  }
  return s;
}

namespace {

std::string ErrorMessage(const CheckEnvReport& report) {
  std::string m = "CheckEnv(";
  m += report.env_name;
  m += "): the env breaks the gym contract:\n";
  for (const CheckResult& c : report.checks) {
    if (c.status == CheckStatus::kPassed) continue;
    m += "[";
    m += ToString(c.status);
    m += "] ";
    m += c.name;
    m += ": ";
    m += c.message;
    m += "\n";
  }
  return m;
}

}  // namespace

CheckEnvError::CheckEnvError(CheckEnvReport report)
    : std::runtime_error(ErrorMessage(report)), report_(std::move(report)) {}

CheckEnvReport CheckEnv(Env& env, const CheckEnvOptions& options) {
  if (options.random_steps < 1 || options.trajectory_steps < 1 || options.max_episode_steps < 1) {
    throw std::invalid_argument(
        "CheckEnv: options: random_steps, trajectory_steps and max_episode_steps must be >= 1");
  }
  return Checker(env, options).Run();
}

void CheckEnvOrThrow(Env& env, const CheckEnvOptions& options) {
  CheckEnvReport report = CheckEnv(env, options);
  if (!report.passed()) throw CheckEnvError(std::move(report));
}

}  // namespace rlnav
