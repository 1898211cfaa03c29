// Soak: every env kind for many steps with random and extreme actions and frequent resets
// (issue 14; figures in docs/reliability.md). Meant for a sanitizer build (the fuzz or asan
// preset): every step's observation, reward and reward terms must be finite, a non-finite action
// must be refused with std::invalid_argument and a finite one accepted, nothing else may throw,
// and the memory in use at the end must be that of the start (after the first 5 % of steps): the
// live heap bytes (the sanitizer's count, which leaves out its quarantine of freed blocks; malloc's
// without a sanitizer) within 1 MiB, and the resident set size is reported beside them.
//
//   rlnav_soak [--steps N] [--kinds navigation,leader,follower,formation] [--seed S]
//
// Exit 0 if every check held, 1 otherwise (the first failures are printed).
#include <malloc.h>
#include <unistd.h>

#include <cstddef>

#if defined(__SANITIZE_ADDRESS__)
#define RLNAV_SOAK_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define RLNAV_SOAK_ASAN 1
#endif
#endif
#ifdef RLNAV_SOAK_ASAN
// The sanitizer runtime's count of live heap bytes. Declared here: clang ships it in
// <sanitizer/allocator_interface.h>, gcc 12 has no such header but libasan exports the function.
extern "C" std::size_t __sanitizer_get_current_allocated_bytes();
#endif

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "rlnav/env/gym.h"
#include "rlnav/scenarios/build.h"

namespace {

// Resident set size in MiB, from /proc/self/statm.
double ResidentMiB() {
  std::ifstream statm("/proc/self/statm");
  long total = 0, resident = 0;
  statm >> total >> resident;
  return static_cast<double>(resident) * static_cast<double>(::sysconf(_SC_PAGESIZE)) / 1048576.0;
}

// Heap bytes allocated and not freed, in MiB.
double LiveHeapMiB() {
#ifdef RLNAV_SOAK_ASAN
  return static_cast<double>(__sanitizer_get_current_allocated_bytes()) / 1048576.0;
#else
  return static_cast<double>(mallinfo2().uordblks) / 1048576.0;
#endif
}

constexpr double kInf = std::numeric_limits<double>::infinity();
// Finite values at and beyond the edges of the action space [-1, 1] (clipped by the envs).
constexpr double kFiniteExtremes[] = {1.0,
                                      -1.0,
                                      0.0,
                                      -0.0,
                                      1.0 + 1e-12,
                                      -1.0 - 1e-12,
                                      3.0,
                                      -3.0,
                                      1e300,
                                      -1e300,
                                      std::numeric_limits<double>::max(),
                                      std::numeric_limits<double>::lowest(),
                                      std::numeric_limits<double>::denorm_min(),
                                      -std::numeric_limits<double>::min()};
constexpr double kNonFinite[] = {std::numeric_limits<double>::quiet_NaN(), kInf, -kInf};

struct Counts {
  long steps = 0;            // accepted steps
  long episodes = 0;         // episodes that ended (terminated or truncated)
  long forced_resets = 0;    // resets in the middle of an episode
  long refused = 0;          // non-finite actions refused as they must be
  long extreme = 0;          // accepted steps with a finite extreme action
  long numerical = 0;        // episodes truncated for numerical failure
  long failures = 0;         // broken checks
  double max_abs_obs = 0.0;  // largest |observation| element seen
  double rss_start = 0.0;    // MiB resident after the warm-up
  double rss_end = 0.0;      // MiB resident at the end
  double heap_start = 0.0;   // MiB of live heap after the warm-up
  double heap_end = 0.0;     // MiB of live heap at the end
  double seconds = 0.0;      // wall time of the loop
};

class ActionSource {
 public:
  explicit ActionSource(std::uint64_t seed) : rng_(seed) {}
  // Fills `a`; returns false if it holds a non-finite value. `*extreme` is set if a finite
  // extreme value was used.
  bool Fill(Eigen::Ref<Eigen::VectorXd> a, bool* extreme) {
    const double u = uniform_(rng_);
    *extreme = false;
    for (Eigen::Index i = 0; i < a.size(); ++i)
      a[i] = 2.0 * uniform_(rng_) - 1.0;
    if (u < 0.10) {  // 10 %: finite extremes in some components
      for (Eigen::Index i = 0; i < a.size(); ++i) {
        if (uniform_(rng_) < 0.7) a[i] = Pick(kFiniteExtremes);
      }
      *extreme = true;
    } else if (u < 0.13) {  // 3 %: a NaN or an infinity in one component
      a[static_cast<Eigen::Index>(rng_() % static_cast<std::uint64_t>(a.size()))] =
          Pick(kNonFinite);
      return false;
    } else if (u < 0.20) {  // 7 %: bang-bang, the corners of the action space
      for (Eigen::Index i = 0; i < a.size(); ++i)
        a[i] = uniform_(rng_) < 0.5 ? -1.0 : 1.0;
    }
    return true;
  }
  // A reset seed, or none (the env's own RNG continues) one time in four.
  std::optional<std::uint64_t> Seed() {
    if (rng_() % 4 == 0) return std::nullopt;
    return rng_();
  }
  // True with probability p.
  bool Chance(double p) { return uniform_(rng_) < p; }

 private:
  template <std::size_t N>
  double Pick(const double (&values)[N]) {
    return values[rng_() % N];
  }
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
};

// A line on stderr every 100,000 steps, so that a long soak shows where it is.
void Progress(const Counts& c, const std::string& kind, std::chrono::steady_clock::time_point t0) {
  if (c.steps % 100'000 != 0) return;
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::fprintf(stderr, "soak %s: %ld steps, %.0f s, heap %.2f MiB, rss %.1f MiB\n", kind.c_str(),
               c.steps, s, LiveHeapMiB(), ResidentMiB());
}

void Fail(Counts& c, const std::string& kind, const std::string& what) {
  if (c.failures < 10)
    std::fprintf(stderr, "soak %s: step %ld: %s\n", kind.c_str(), c.steps, what.c_str());
  ++c.failures;
}

void Observe(Counts& c, const std::string& kind, const Eigen::VectorXd& obs, double reward,
             const rlnav::Info& info) {
  if (!obs.allFinite()) Fail(c, kind, "non-finite observation");
  if (!std::isfinite(reward)) Fail(c, kind, "non-finite reward");
  if (!info.terms.allFinite()) Fail(c, kind, "non-finite reward term");
  if (std::isnan(info.d_min) || !std::isfinite(info.d_goal)) Fail(c, kind, "non-finite info");
  if (obs.allFinite() && obs.size() > 0)
    c.max_abs_obs = std::max(c.max_abs_obs, obs.cwiseAbs().maxCoeff());
}

// Probability of a reset in the middle of an episode, per step: about one every 60 steps.
constexpr double kForcedReset = 1.0 / 60.0;

// Soaks any env through its EnvBase interface, one action column per agent. An agent that is done
// keeps its column ignored until the episode ends (every agent done), so only the columns of
// agents still acting decide whether a step must be refused.
Counts Soak(rlnav::EnvBase& env, const std::string& kind, long steps, std::uint64_t seed) {
  Counts c;
  ActionSource source(seed);
  std::vector<rlnav::ResetResult> reset;
  std::vector<rlnav::StepResult> step;
  const int agents = env.num_agents();
  std::vector<bool> done(static_cast<std::size_t>(agents), false);
  const auto start = [&] {
    env.ResetAgentsInto(source.Seed(), &reset);
    for (const rlnav::ResetResult& r : reset) {
      if (!r.observation.allFinite()) Fail(c, kind, "non-finite reset observation");
    }
    std::fill(done.begin(), done.end(), false);
  };
  start();
  Eigen::MatrixXd actions(env.action_space().size(), agents);
  const long warmup = steps / 20;
  const auto t0 = std::chrono::steady_clock::now();
  while (c.steps < steps) {
    if (c.steps == warmup && c.rss_start == 0.0) {
      c.rss_start = ResidentMiB();
      c.heap_start = LiveHeapMiB();
    }
    bool finite = true, extreme = false;
    for (int a = 0; a < agents; ++a) {
      bool e = false;
      finite = (source.Fill(actions.col(a), &e) || done[static_cast<std::size_t>(a)]) && finite;
      extreme = extreme || e;
    }
    try {
      env.StepAgentsInto(actions, &step);
    } catch (const std::invalid_argument& e) {
      if (finite) Fail(c, kind, std::string("a finite action was refused: ") + e.what());
      ++c.refused;
      continue;
    }
    if (!finite) Fail(c, kind, "a non-finite action was accepted");
    ++c.steps;
    Progress(c, kind, t0);
    if (extreme) ++c.extreme;
    if (step.size() != done.size()) Fail(c, kind, "expected a step result per agent");
    bool all_done = true;
    for (std::size_t a = 0; a < step.size() && a < done.size(); ++a) {
      Observe(c, kind, step[a].observation, step[a].reward, step[a].info);
      // An agent's numerical truncation is counted on the step that ends its episode.
      if (!done[a] && step[a].truncated &&
          step[a].info.reason == rlnav::TerminationReason::kNumerical) {
        ++c.numerical;
      }
      done[a] = step[a].terminated || step[a].truncated;
      all_done = all_done && done[a];
    }
    if (all_done) ++c.episodes;
    const bool forced = !all_done && source.Chance(kForcedReset);
    if (forced) ++c.forced_resets;
    if (all_done || forced) start();
  }
  c.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  c.rss_end = ResidentMiB();
  c.heap_end = LiveHeapMiB();
  return c;
}

// The live heap may grow by this much between the end of the warm-up and the end (MiB). The envs
// do not allocate in Step; a reset may allocate and free (Bullet bodies), which nets to zero.
constexpr double kHeapSlackMiB = 1.0;

int Usage(const char* argv0) {
  std::fprintf(stderr,
               "usage: %s [--steps N] [--kinds navigation,leader,follower,formation] [--seed S]\n",
               argv0);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  long steps = 1'000'000;
  std::string kinds = "navigation,leader,follower,formation";
  std::uint64_t seed = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (i + 1 >= argc) return Usage(argv[0]);
    const std::string value = argv[++i];
    char* end = nullptr;
    if (arg == "--steps") {
      steps = std::strtol(value.c_str(), &end, 10);
      if (*end != '\0' || steps < 100) return Usage(argv[0]);
    } else if (arg == "--seed") {
      seed = std::strtoull(value.c_str(), &end, 10);
      if (*end != '\0') return Usage(argv[0]);
    } else if (arg == "--kinds") {
      kinds = value;
    } else {
      return Usage(argv[0]);
    }
  }
  // The env kind -> the shipped scenario it is soaked in.
  const std::vector<std::pair<std::string, std::string>> all = {{"navigation", "navigation"},
                                                                {"leader", "leader_deploy"},
                                                                {"follower", "follower_deploy"},
                                                                {"formation", "triangle_thesis"}};
  std::printf("%-10s %-16s %8s %8s %7s %8s %8s %5s %8s %8s %8s %8s %8s %7s %5s\n", "kind",
              "scenario", "steps", "episodes", "resets", "refused", "extreme", "numer", "max|obs|",
              "heap0", "heap1", "rss0", "rss1", "steps/s", "fail");
  long failures = 0;
  int ran = 0;
  std::stringstream list(kinds);
  for (std::string kind; std::getline(list, kind, ',');) {
    std::string scenario;
    for (const auto& [k, s] : all) {
      if (k == kind) scenario = s;
    }
    if (scenario.empty()) return Usage(argv[0]);
    Counts c;
    try {
      const std::unique_ptr<rlnav::EnvBase> env =
          rlnav::Build(rlnav::BuiltinScenario(scenario)).TakeEnv();
      c = Soak(*env, kind, steps, seed);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "soak %s: exception: %s\n", kind.c_str(), e.what());
      c.failures += 1;
    }
    if (c.heap_end > c.heap_start + kHeapSlackMiB) {
      std::fprintf(stderr, "soak %s: the live heap grew from %.2f to %.2f MiB\n", kind.c_str(),
                   c.heap_start, c.heap_end);
      c.failures += 1;
    }
    std::printf(
        "%-10s %-16s %8ld %8ld %7ld %8ld %8ld %5ld %8.3g %8.2f %8.2f %8.1f %8.1f %7.0f %5ld\n",
        kind.c_str(), scenario.c_str(), c.steps, c.episodes, c.forced_resets, c.refused, c.extreme,
        c.numerical, c.max_abs_obs, c.heap_start, c.heap_end, c.rss_start, c.rss_end,
        c.seconds > 0 ? static_cast<double>(c.steps) / c.seconds : 0.0, c.failures);
    std::fflush(stdout);
    failures += c.failures;
    ++ran;
  }
  if (ran == 0) return Usage(argv[0]);
  std::printf("%s\n", failures == 0 ? "soak: every check held" : "soak: FAILED");
  return failures == 0 ? 0 : 1;
}
