// The formation env (multi-agent) for rlnav/formation.py's PettingZoo ParallelEnv.
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "convert.h"
#include "rlnav/env/episode_record.h"
#include "rlnav/env/formation_env.h"
#include "rlnav/scenarios/scenario.h"

namespace rlnav::python {
namespace {

class PyFormationEnv {
 public:
  explicit PyFormationEnv(const Scenario& scenario)
      : scenario_(scenario), env_(MakeFormationEnv(scenario_)) {
    actions_ = Eigen::MatrixXd::Zero(2, env_->num_agents());
    bindings_.push_back({RobotRole::kLeader, -1, -1, Eigen::Vector2d::Zero()});
    for (int i = 0; i < env_->num_agents(); ++i) {
      bindings_.push_back(
          {RobotRole::kFollower, i, 0, env_->config().slots[static_cast<std::size_t>(i)]});
    }
  }

  const FormationEnv& env() const { return *env_; }
  const Scenario& scenario() const { return scenario_; }

  /// ([observation per follower], [info per follower]).
  py::tuple Reset(std::optional<std::uint64_t> seed) {
    {
      py::gil_scoped_release release;
      env_->ResetInto(seed, &reset_);
      recorded_ = false;
      if (recording_) {
        recorder_.Reserve(env_->config().max_steps);
        recorder_.Begin(env_->world(), bindings_, reset_.infos, "formation", seed);
        recorded_ = true;
      }
    }
    Keys(reset_.infos);
    py::list observations, infos;
    for (std::size_t i = 0; i < reset_.observations.size(); ++i) {
      observations.append(CopyVector(reset_.observations[i]));
      infos.append(keys_->Dict(reset_.infos[i]));
    }
    return py::make_tuple(observations, infos);
  }

  /// `actions` (num_agents x 2), row i for follower i (ignored once it is done). Returns
  /// ([obs], [reward], [terminated], [truncated], [info], all_done, formation_success).
  py::tuple Step(const DoubleArray& actions) {
    const int k = env_->num_agents();
    if (actions.ndim() != 2 || actions.shape(0) != k || actions.shape(1) != 2) {
      throw std::invalid_argument("actions: expected shape (" + std::to_string(k) + ", 2), got " +
                                  ShapeString(actions));
    }
    const Eigen::Map<const Eigen::MatrixXd> batch(actions.data(), 2, k);
    {
      py::gil_scoped_release release;
      // A follower that was done before this step no longer acts: recorded with a zero action.
      for (int i = 0; i < k; ++i) {
        if (env_->done(i)) {
          actions_.col(i).setZero();
        } else {
          actions_.col(i) = batch.col(i).cwiseMax(-1.0).cwiseMin(1.0);
        }
      }
      env_->StepInto(batch, &step_);
      if (recorded_) recorder_.Append(env_->world(), step_.infos, actions_);
    }
    Keys(step_.infos);
    py::list observations, rewards, terminated, truncated, infos;
    for (std::size_t i = 0; i < step_.observations.size(); ++i) {
      observations.append(CopyVector(step_.observations[i]));
      rewards.append(py::float_(step_.rewards[i]));
      terminated.append(py::bool_(step_.terminated[i] != 0));
      truncated.append(py::bool_(step_.truncated[i] != 0));
      infos.append(keys_->Dict(step_.infos[i]));
    }
    return py::make_tuple(observations, rewards, terminated, truncated, infos,
                          py::bool_(step_.all_done), py::bool_(step_.formation_success));
  }

  void set_recording(bool on) { recording_ = on; }
  bool recording() const { return recording_; }
  const EpisodeRecord& record() const {
    if (!recorded_) {
      throw std::logic_error("no episode recorded: turn recording on (record=True) and reset");
    }
    return recorder_.record();
  }

 private:
  void Keys(const std::vector<Info>& infos) {
    if (!infos.empty() && (!keys_ || !keys_->Matches(infos[0].term_names)))
      keys_ = std::make_unique<InfoKeys>(infos[0].term_names);
  }

  Scenario scenario_;
  std::unique_ptr<FormationEnv> env_;
  MultiResetResult reset_;
  MultiStepResult step_;
  Eigen::MatrixXd actions_;
  std::vector<RobotBinding> bindings_;
  std::unique_ptr<InfoKeys> keys_;
  EpisodeRecorder recorder_;
  bool recording_ = false;
  bool recorded_ = false;
};

}  // namespace

void BindFormation(py::module_& m) {
  py::class_<PyFormationEnv>(m, "FormationEnv",
                             "The formation env: a policy-driven leader and K learned followers.")
      .def(py::init([](const std::string& scenario) {
             return std::make_unique<PyFormationEnv>(LoadScenarioByName(scenario));
           }),
           py::arg("scenario"))
      .def_property_readonly("num_agents",
                             [](const PyFormationEnv& e) { return e.env().num_agents(); })
      .def_property_readonly("scenario_name",
                             [](const PyFormationEnv& e) { return e.scenario().name; })
      .def_property_readonly(
          "observation_low",
          [](const PyFormationEnv& e) { return CopyVector(e.env().observation_space().low); })
      .def_property_readonly(
          "observation_high",
          [](const PyFormationEnv& e) { return CopyVector(e.env().observation_space().high); })
      .def_property_readonly(
          "action_low",
          [](const PyFormationEnv& e) { return CopyVector(e.env().action_space().low); })
      .def_property_readonly(
          "action_high",
          [](const PyFormationEnv& e) { return CopyVector(e.env().action_space().high); })
      .def_property_readonly("max_steps",
                             [](const PyFormationEnv& e) { return e.env().config().max_steps; })
      .def_property_readonly("control_dt",
                             [](const PyFormationEnv& e) {
                               return e.env().config().follower.leader.world.physics.control_dt;
                             })
      .def_property_readonly("evaluation_seeds",
                             [](const PyFormationEnv& e) {
                               const EvaluationSpec& ev = e.scenario().evaluation;
                               std::vector<std::uint64_t> seeds;
                               for (int i = 0; i < ev.episodes; ++i)
                                 seeds.push_back(ev.SeedOf(i));
                               return seeds;
                             })
      .def("reset", &PyFormationEnv::Reset, py::arg("seed") = py::none())
      .def("step", &PyFormationEnv::Step, py::arg("actions"))
      .def("done", [](const PyFormationEnv& e, int agent) { return e.env().done(agent); })
      .def_property("recording", &PyFormationEnv::recording, &PyFormationEnv::set_recording)
      .def("record", &PyFormationEnv::record, py::return_value_policy::copy);
}

}  // namespace rlnav::python
