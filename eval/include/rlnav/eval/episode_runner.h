// The episode runner that `rlnav run` and `rlnav eval` share: one episode of an env run with a
// policy and recorded (docs/records.md), and a record directory written so that it appears whole.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>

#include <Eigen/Core>

#include "rlnav/env/formation_env.h"
#include "rlnav/env/gym.h"
#include "rlnav/eval/episode_record.h"

namespace rlnav {

/// A fixed start: a pose for navigation and leader; the leader's, then the follower's, for
/// follower.
struct EpisodeStart {
  Pose2 first;
  Pose2 second;
};

/// Called after every step with the observation the action was chosen from, the action and the
/// step's result.
using StepObserver = std::function<void(const Eigen::VectorXd& observation,
                                        const Eigen::VectorXd& action, const StepResult& step)>;

/// Runs one episode of `env` (a navigation, leader or follower env) with `policy` until it
/// terminates or truncates: resets with `seed` (from `start` if given), calls policy.Reset(), and
/// records every step. Returns the record.
EpisodeRecord RunEpisode(Env& env, Policy& policy, std::uint64_t seed, const EpisodeStart* start,
                         EpisodeRecorder& recorder, const StepObserver& observer = {});

/// Runs one episode of the formation `env`, follower i driven by policies[i] (one per follower,
/// each Reset() at the start) until every follower is done; resets with `seed`. Robot 0 of the
/// record is the scripted leader (not an agent), robot 1 + i follower i with its slot. The
/// record's success is the env's formation success: at some step every follower sat in its slot
/// with the leader parked.
EpisodeRecord RunFormationEpisode(FormationEnv& env, std::span<Policy* const> policies,
                                  std::uint64_t seed, EpisodeRecorder& recorder);

/// Writes `record` as the record directory `dir` (WriteEpisodeRecord) so that `dir` appears only
/// complete: into a temporary sibling directory first, renamed into place at the end. A failed or
/// killed write leaves no partial record under `dir` (RemoveStaleTemporaries removes a killed
/// one's temporary). `dir` must not exist.
void WriteRecordAtomically(const EpisodeRecord& record, const std::filesystem::path& dir);

}  // namespace rlnav
