// Every env (single- or multi-agent) and the native vector env, as the Python layer
// (rlnav/env.py, rlnav/parallel.py, rlnav/vector.py) sees them: written against rlnav::EnvBase and
// its EnvSpec alone.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include <pybind11/pybind11.h>

#include "convert.h"
#include "rlnav/env/gym.h"
#include "rlnav/eval/episode_record.h"
#include "rlnav/scenarios/scenario.h"

namespace rlnav::python {

/// A scenario's env with its results preallocated and, when recording, an EpisodeRecorder
/// following it.
class PyEnv {
 public:
  explicit PyEnv(const Scenario& scenario);

  const Scenario& scenario() const { return scenario_; }
  const EnvBase& env() const { return *env_; }
  const EnvSpec& spec() const { return env_->spec(); }
  /// The env as a single-agent Env (what VectorEnv copies); throws std::invalid_argument naming
  /// the env and its agent count if it has several agents.
  const Env& single() const;

  /// Single-agent form: (observation, info); the observation is a fresh array. `seed` is None or
  /// an int in [0, 2^64) (SeedArg); `poses` (one [x, y, theta] per world robot), if given, is
  /// checked (CheckStartPoses) after the seed and used by this reset only.
  py::tuple Reset(const py::object& seed, const py::object& poses = py::none());
  /// Single-agent form: (observation, reward, terminated, truncated, info).
  py::tuple Step(const DoubleArray& action);
  /// Every agent: ([observation], [info]); `seed` and `poses` as Reset.
  py::tuple ResetAgents(const py::object& seed, const py::object& poses = py::none());
  /// Every agent, `actions` (agents x action size), row i for agent i: ([observation], [reward],
  /// [terminated], [truncated], [info]). A done agent reports its last results with reward 0.
  py::tuple StepAgents(const DoubleArray& actions);
  /// The next reset starts the robots at `poses`, one [x, y, theta] per world robot, each
  /// finite, inside the workspace and clear of the obstacles (CheckStartPoses, as the CLI).
  void SetNextStart(const std::vector<std::vector<double>>& poses);
  /// Held by every method that uses the env (ExclusiveUse): a second thread gets a clear error.
  ExclusiveUse& use() const { return use_; }

  /// Records every following episode (true) or not; takes effect at the next reset.
  void set_recording(bool on) { recording_ = on; }
  bool recording() const { return recording_; }
  /// The episode recorded so far; throws std::logic_error if nothing was recorded.
  const EpisodeRecord& record() const;

 private:
  void ResetInto(const py::object& seed, const py::object& poses);
  void StepInto(const Eigen::Ref<const Eigen::MatrixXd>& actions);
  /// Agent `agent`'s info keys (agents of one env may have different reward terms).
  const InfoKeys& Keys(std::size_t agent, const Info& info);

  Scenario scenario_;
  std::unique_ptr<EnvBase> env_;
  Env* single_ = nullptr;  // env_ when the scenario builds a single-agent env
  std::vector<ResetResult> resets_;
  std::vector<StepResult> steps_;
  std::vector<std::unique_ptr<InfoKeys>> keys_;  // one per agent, made at its first info
  EpisodeRecorder recorder_;
  bool recording_ = false;
  bool recorded_ = false;  // the recorder holds the current episode
  mutable ExclusiveUse use_;
};

void BindEnvs(py::module_& m);

}  // namespace rlnav::python
