// The single-agent envs and the native vector env, as the Python layer (rlnav/env.py,
// rlnav/vector.py) sees them.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include <pybind11/pybind11.h>

#include "convert.h"
#include "rlnav/env/episode_record.h"
#include "rlnav/env/gym.h"
#include "rlnav/env/vector_env.h"
#include "rlnav/env/world.h"
#include "rlnav/scenarios/scenario.h"

namespace rlnav::python {

/// What the bindings need of an env beyond rlnav::Env: its world (records, render), step limit,
/// control period and how its robots are recorded. Read from the concrete env type until the env
/// interface describes itself (issue 11's EnvSpec).
struct EnvView {
  const World* world = nullptr;
  int max_steps = 0;
  double control_dt = 0.0;
  std::vector<RobotBinding> robots;  ///< one per world robot
};
EnvView ViewOf(const Env& env);

/// A single-agent env built from a scenario, with its reset/step results preallocated and,
/// when recording, an EpisodeRecorder following it.
class PyEnv {
 public:
  explicit PyEnv(const Scenario& scenario);
  /// A copy in the state after construction (what the vector env and pickling rebuild).
  PyEnv(const PyEnv& other);

  const Scenario& scenario() const { return scenario_; }
  Env& env() { return *env_; }
  const Env& env() const { return *env_; }
  const EnvView& view() const { return view_; }

  /// (observation, info); the observation is a fresh array.
  py::tuple Reset(std::optional<std::uint64_t> seed);
  /// (observation, reward, terminated, truncated, info).
  py::tuple Step(const DoubleArray& action);
  /// Starts the next episode from `pose` ([x, y, theta]; follower env: the leader's, and
  /// `follower` the follower's).
  void SetNextStart(const Pose2& pose, std::optional<Pose2> follower);

  /// Records every following episode (true) or not; takes effect at the next reset.
  void set_recording(bool on) { recording_ = on; }
  bool recording() const { return recording_; }
  /// The episode recorded so far; throws std::logic_error if nothing was recorded.
  const EpisodeRecord& record() const;

  const InfoKeys& keys() const { return *keys_; }

 private:
  Scenario scenario_;
  std::unique_ptr<Env> env_;
  EnvView view_;
  ResetResult reset_;
  StepResult step_;
  Eigen::VectorXd clipped_;
  std::unique_ptr<InfoKeys> keys_;
  EpisodeRecorder recorder_;
  bool recording_ = false;
  bool recorded_ = false;  // the recorder holds an episode
  std::optional<std::uint64_t> seed_;
};

void BindEnvs(py::module_& m);

}  // namespace rlnav::python
