// The episode runner that `rlnav run` and `rlnav eval` share: one episode of any env (single- or
// multi-agent) run with one policy per agent and recorded (docs/records.md), written against the
// EnvBase interface alone; and a record directory written so that it appears whole.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <string>

#include <Eigen/Core>

#include "rlnav/env/gym.h"
#include "rlnav/eval/episode_record.h"

namespace rlnav {

/// Called after every step for every agent that acted in it, with the observation its action was
/// chosen from, the action as the policy gave it (before clipping) and its step result.
using StepObserver = std::function<void(int agent, const Eigen::VectorXd& observation,
                                        const Eigen::VectorXd& action, const StepResult& step)>;

/// Runs one episode of `env` until every agent is done, agent i driven by policies[i] (one per
/// agent, each Reset() after the env's reset), and records every step: resets with `seed`, from
/// `start` (one pose per world robot, env.spec().robots order) unless it is empty. Each policy
/// sees its agent's observation and edge reading (env.edges(i)); an agent that is done no longer
/// acts (its action column is zero). The recorder is reserved for env.spec().max_steps steps.
/// Returns the record, whose success is every agent's episode ending with success (for
/// `formation`, the formation's success). Throws std::invalid_argument for a policy count other
/// than env.num_agents() and for an env without a world.
EpisodeRecord RunEpisode(EnvBase& env, std::span<Policy* const> policies, std::uint64_t seed,
                         std::span<const Pose2> start, EpisodeRecorder& recorder,
                         const StepObserver& observer = {});

/// The same with one policy for an env of one agent.
EpisodeRecord RunEpisode(EnvBase& env, Policy& policy, std::uint64_t seed,
                         std::span<const Pose2> start, EpisodeRecorder& recorder,
                         const StepObserver& observer = {});

/// Writes `record` as the record directory `dir` (WriteEpisodeRecord) so that `dir` appears only
/// complete: into a temporary sibling directory first, renamed into place at the end. A failed or
/// killed write leaves no partial record under `dir` (RemoveStaleTemporaries removes a killed
/// one's temporary). `dir` must not exist. Each of `extra_files` (a file name, its contents) is
/// written into the directory before the rename, so it appears with the record or not at all
/// (`rlnav eval --observations`: observations.csv); the record's readers ignore such files.
struct RecordFile {
  std::string name;
  std::string contents;
};
void WriteRecordAtomically(const EpisodeRecord& record, const std::filesystem::path& dir,
                           std::span<const RecordFile> extra_files = {});

}  // namespace rlnav
