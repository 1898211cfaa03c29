// What `rlnav run` and `rlnav eval` share beyond the run layer (rlnav/run/runner.h: policies by
// name, the evaluation plan, the follower shield, the episodes): the episode limit and the images
// drawn from the records.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "rlnav/eval/episode_record.h"
#include "rlnav/io/same_file.h"
#include "rlnav/scenarios/scenario.h"

namespace rlnav::tools {

/// The most episodes `rlnav run` and `rlnav eval` run in one command (each writes a record of
/// about 0.1 MB; the thesis evaluates 10 or 20).
inline constexpr int kMaxEpisodes = kMaxEvaluationEpisodes;
/// The images of a run or an evaluation overlay at most this many episodes (the first ones): more
/// cannot be told apart, and the records of every episode would otherwise stay in memory.
inline constexpr int kMaxImageEpisodes = 100;

/// The most legend entries (one per robot of each episode) the images of WriteEpisodeImages
/// hold: two legend columns beside a plot at the default 1200 x 900 px.
inline constexpr std::size_t kMaxLegendEntries = 40;

/// Draws the trajectory plot and the stacked time series of `records` (the episodes overlaid,
/// labelled "episode 1", ...) to `trajectory` and `timeseries` (PNG, written atomically). Only
/// the first kMaxLegendEntries / robots-per-episode episodes are drawn (all of them up to 40
/// one-robot or 13 three-robot episodes); the title then says "(first K of N episodes)".
void WriteEpisodeImages(std::span<const EpisodeRecord> records, const std::string& title,
                        const std::filesystem::path& trajectory,
                        const std::filesystem::path& timeseries);

/// The files a run or an evaluation of `scenario` reads, for CheckDistinctFiles: the scenario
/// file, its encoder and leader policy models, and the file of each policy named in `policies`
/// (controllers and "default" name none).
std::vector<NamedFile> ScenarioInputs(const Scenario& scenario,
                                      std::span<const std::string> policies);

}  // namespace rlnav::tools
