#include "rlnav/run/episode_plan.h"

#include <limits>
#include <stdexcept>
#include <string>

namespace rlnav {
namespace {

void RequireEpisodes(long count, const std::string& field) {
  if (count < 1 || count > kMaxEvaluationEpisodes) {
    throw std::invalid_argument(field + ": expected 1 to " +
                                std::to_string(kMaxEvaluationEpisodes) + ", got " +
                                std::to_string(count));
  }
}

}  // namespace

EpisodePlan MakeEpisodePlan(const Scenario& scenario, const PlanRequest& request) {
  const EvaluationSpec& e = scenario.evaluation;
  const int given =
      !request.starts.empty() + !request.seeds.empty() + request.first_seed.has_value();
  if (given > 1) {
    throw std::invalid_argument(
        "episodes: give at most one of starts, seeds and a first seed, got " +
        std::to_string(given));
  }
  if (request.episodes != 0) RequireEpisodes(request.episodes, "episodes");
  EpisodePlan plan;
  const auto no_start = [&plan] { plan.starts.emplace_back(); };
  if (!request.starts.empty() || !request.seeds.empty()) {
    const bool starts = !request.starts.empty();
    const long count = static_cast<long>(starts ? request.starts.size() : request.seeds.size());
    const std::string field = starts ? "starts" : "seeds";
    RequireEpisodes(count, field);
    if (request.episodes != 0 && request.episodes != count) {
      throw std::invalid_argument("episodes: " + std::to_string(request.episodes) + " given with " +
                                  std::to_string(count) + " " + field);
    }
    for (long i = 0; i < count; ++i) {
      const auto k = static_cast<std::size_t>(i);
      if (starts) {
        plan.seeds.push_back(e.SeedOf(static_cast<int>(i)));
        plan.starts.push_back(request.starts[k]);
      } else {
        plan.seeds.push_back(request.seeds[k]);
        no_start();
      }
    }
    return plan;
  }
  if (request.first_seed) {
    if (request.episodes == 0) {
      throw std::invalid_argument("seeds: a first seed needs a number of episodes");
    }
    const std::uint64_t first = *request.first_seed;
    const auto last = static_cast<std::uint64_t>(request.episodes - 1);
    if (first > std::numeric_limits<std::uint64_t>::max() - last) {
      throw std::invalid_argument("seeds: the first seed " + std::to_string(first) + " + " +
                                  std::to_string(last) + " passes 2^64 - 1");
    }
    for (int i = 0; i < request.episodes; ++i) {
      plan.seeds.push_back(first + static_cast<std::uint64_t>(i));
      no_start();
    }
    return plan;
  }
  // The scenario's protocol: its starts (where it has them) and seeds.
  const int count = request.episodes != 0 ? request.episodes : e.episodes;
  const bool scenario_starts = request.episodes == 0 || !request.drawn_starts;
  for (int i = 0; i < count; ++i) {
    plan.seeds.push_back(e.SeedOf(i));
    if (scenario_starts && static_cast<std::size_t>(i) < e.starts.size()) {
      plan.starts.push_back({e.starts[static_cast<std::size_t>(i)]});
    } else {
      no_start();
    }
  }
  return plan;
}

}  // namespace rlnav
