#include "rlnav/eval/episode_runner.h"

#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "rlnav/env/world.h"
#include "rlnav/io/file_io.h"

namespace rlnav {

namespace fs = std::filesystem;

EpisodeRecord RunEpisode(EnvBase& env, std::span<Policy* const> policies, std::uint64_t seed,
                         std::span<const Pose2> start, EpisodeRecorder& recorder,
                         const StepObserver& observer) {
  const EnvSpec& spec = env.spec();
  const int agents = spec.num_agents();
  if (static_cast<int>(policies.size()) != agents) {
    throw std::invalid_argument("RunEpisode: env '" + spec.name + "': expected " +
                                std::to_string(agents) + " policies (one per agent), got " +
                                std::to_string(policies.size()));
  }
  if (env.world() == nullptr) {
    throw std::invalid_argument("RunEpisode: env '" + spec.name + "' has no world to record");
  }
  if (!start.empty()) env.SetNextStart(start);
  recorder.Reserve(spec.max_steps);
  std::vector<ResetResult> resets;
  env.ResetAgentsInto(seed, &resets);
  for (Policy* policy : policies)
    policy->Reset();
  recorder.Begin(env, resets, seed);
  const auto n = static_cast<std::size_t>(agents);
  std::vector<Eigen::VectorXd> observations(n);
  std::vector<Eigen::VectorXd> agent_actions(n, Eigen::VectorXd(spec.action_space.size()));
  std::vector<bool> done(n, false);
  for (std::size_t i = 0; i < n; ++i)
    observations[i] = resets[i].observation;
  Eigen::MatrixXd actions = Eigen::MatrixXd::Zero(spec.action_space.size(), agents);
  std::vector<StepResult> steps;
  while (true) {
    for (int i = 0; i < agents; ++i) {
      const auto u = static_cast<std::size_t>(i);
      if (done[u]) {
        actions.col(i).setZero();  // an agent that is done no longer acts
        continue;
      }
      policies[u]->Act(PolicyInput{observations[u], env.edges(i)}, agent_actions[u]);
      actions.col(i) = agent_actions[u];
    }
    env.StepAgentsInto(actions, &steps);
    recorder.Append(env, steps, actions);
    bool all_done = true;
    for (std::size_t i = 0; i < n; ++i) {
      if (done[i]) continue;
      if (observer) observer(static_cast<int>(i), observations[i], agent_actions[i], steps[i]);
      observations[i] = steps[i].observation;
      done[i] = steps[i].terminated || steps[i].truncated;
      all_done = all_done && done[i];
    }
    if (all_done) break;
  }
  return recorder.record();
}

EpisodeRecord RunEpisode(EnvBase& env, Policy& policy, std::uint64_t seed,
                         std::span<const Pose2> start, EpisodeRecorder& recorder,
                         const StepObserver& observer) {
  Policy* const policies[] = {&policy};
  return RunEpisode(env, policies, seed, start, recorder, observer);
}

void WriteRecordAtomically(const EpisodeRecord& record, const fs::path& dir,
                           std::span<const RecordFile> extra_files) {
  for (std::size_t i = 0; i < extra_files.size(); ++i) {
    const RecordFile& file = extra_files[i];
    for (std::size_t j = 0; j < i; ++j) {
      if (extra_files[j].name == file.name) {
        throw std::invalid_argument("WriteRecordAtomically: extra file '" + file.name +
                                    "' given twice");
      }
    }
    const fs::path name(file.name);
    if (name.empty() || name != name.filename() || file.name == "." || file.name == ".." ||
        name == kEpisodeCsv || name == kRobotsCsv || name == kObstaclesCsv) {
      throw std::invalid_argument("WriteRecordAtomically: extra file '" + file.name +
                                  "' is not a plain file name beside the record's own files");
    }
  }
  const fs::path temp = TemporarySibling(dir);
  std::error_code ec;
  try {
    WriteEpisodeRecord(record, temp);
    for (const RecordFile& file : extra_files)
      WriteFileAtomically(temp / file.name, file.contents);
    fs::rename(temp, dir);
  } catch (...) {
    fs::remove_all(temp, ec);
    throw;
  }
}

}  // namespace rlnav
