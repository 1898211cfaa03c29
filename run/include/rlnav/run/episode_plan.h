// The evaluation plan: which reset seed and which start episode i of a scenario gets, the one
// rule behind `rlnav run`, `rlnav eval`, `rlnav.evaluate`, `rlnav.run_episodes` and
// `rlnav.distributed.evaluate`.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "rlnav/env/gym.h"
#include "rlnav/scenarios/scenario.h"

namespace rlnav {

/// Episode i is reset with seeds[i], from starts[i] (one pose per world robot) or, where that is
/// empty, from a start the env draws from the seed.
struct EpisodePlan {
  std::vector<std::uint64_t> seeds;
  std::vector<std::vector<Pose2>> starts;

  std::size_t size() const { return seeds.size(); }
};

/// What a door asks for. Left as it is: the scenario's protocol (its evaluation block: starts and
/// seeds; `rlnav eval SCENARIO`). At most one of `starts`, `seeds` and `first_seed` is given.
struct PlanRequest {
  /// 0: the scenario's evaluation.episodes; else 1..kMaxEvaluationEpisodes episodes.
  int episodes = 0;
  /// With `episodes`: true, every episode from a drawn start (`rlnav eval --episodes N`); false,
  /// the scenario's starts for the episodes it has them (`rlnav run --episodes N`).
  bool drawn_starts = false;
  /// One start per episode (a starts file, `rlnav eval --seeds`), reset with the scenario's seed
  /// i; `episodes` must be 0 or their count.
  std::vector<std::vector<Pose2>> starts;
  /// One reset seed per episode, each from a drawn start; `episodes` must be 0 or their count.
  std::vector<std::uint64_t> seeds;
  /// Episode i reset with first_seed + i from a drawn start; needs `episodes`.
  std::optional<std::uint64_t> first_seed;
};

/// The plan of `scenario` for `request`. Throws std::invalid_argument naming the field
/// ("episodes: expected 1 to 10000, got 0", "seeds: ...") for a request out of range or at odds
/// with itself.
EpisodePlan MakeEpisodePlan(const Scenario& scenario, const PlanRequest& request = {});

}  // namespace rlnav
