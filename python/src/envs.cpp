#include "envs.h"

#include <stdexcept>
#include <vector>

#include <pybind11/stl.h>

#include "rlnav/env/follower_env.h"
#include "rlnav/env/leader_env.h"
#include "rlnav/env/navigation_env.h"

namespace rlnav::python {

EnvView ViewOf(const Env& env) {
  EnvView view;
  if (const auto* nav = dynamic_cast<const NavigationEnv*>(&env)) {
    view.world = &nav->world();
    view.max_steps = nav->config().max_steps;
    view.control_dt = nav->config().world.physics.control_dt;
    view.robots = {{RobotRole::kRobot, 0, -1, Eigen::Vector2d::Zero()}};
  } else if (const auto* leader = dynamic_cast<const LeaderEnv*>(&env)) {
    view.world = &leader->world();
    view.max_steps = leader->config().max_steps;
    view.control_dt = leader->config().world.physics.control_dt;
    view.robots = {{RobotRole::kLeader, 0, -1, Eigen::Vector2d::Zero()}};
  } else if (const auto* follower = dynamic_cast<const FollowerEnv*>(&env)) {
    view.world = &follower->world();
    view.max_steps = follower->config().max_steps;
    view.control_dt = follower->config().leader.world.physics.control_dt;
    // Robot 0 is the scripted leader (not an agent), robot 1 the follower holding its slot.
    view.robots = {{RobotRole::kLeader, -1, -1, Eigen::Vector2d::Zero()},
                   {RobotRole::kFollower, 0, 0, follower->config().slot}};
  } else {
    throw std::invalid_argument("env '" + std::string(env.name()) +
                                "': expected a navigation, leader or follower env");
  }
  return view;
}

PyEnv::PyEnv(const Scenario& scenario)
    : scenario_(scenario), env_(MakeEnv(scenario_)), view_(ViewOf(*env_)) {
  clipped_.resize(env_->action_space().size());
}

PyEnv::PyEnv(const PyEnv& other)
    : scenario_(other.scenario_), env_(other.env_->Clone()), view_(ViewOf(*env_)) {
  clipped_.resize(env_->action_space().size());
  recording_ = other.recording_;
}

py::tuple PyEnv::Reset(std::optional<std::uint64_t> seed) {
  {
    py::gil_scoped_release release;
    env_->ResetInto(seed, &reset_);
    recorded_ = false;
    if (recording_) {
      recorder_.Reserve(view_.max_steps);
      const Info infos[] = {reset_.info};
      recorder_.Begin(*view_.world, view_.robots, infos, env_->name(), seed);
      recorded_ = true;
    }
  }
  seed_ = seed;
  if (!keys_ || !keys_->Matches(reset_.info.term_names))
    keys_ = std::make_unique<InfoKeys>(reset_.info.term_names);
  return py::make_tuple(CopyVector(reset_.observation), keys_->Dict(reset_.info));
}

py::tuple PyEnv::Step(const DoubleArray& action) {
  const Eigen::Map<const Eigen::VectorXd> a = ActionView(action, env_->action_space().size());
  {
    py::gil_scoped_release release;
    env_->StepInto(a, &step_);
    if (recorded_) {
      const Box& space = env_->action_space();
      clipped_ = a.cwiseMax(space.low).cwiseMin(space.high);
      recorder_.Append(*view_.world, step_.info, clipped_);
    }
  }
  if (!keys_) keys_ = std::make_unique<InfoKeys>(step_.info.term_names);
  return py::make_tuple(CopyVector(step_.observation), py::float_(step_.reward),
                        py::bool_(step_.terminated), py::bool_(step_.truncated),
                        keys_->Dict(step_.info));
}

void PyEnv::SetNextStart(const Pose2& pose, std::optional<Pose2> follower) {
  if (auto* nav = dynamic_cast<NavigationEnv*>(env_.get())) {
    if (follower) throw std::invalid_argument("set_next_start: navigation has no follower pose");
    nav->SetNextStart(pose);
  } else if (auto* leader = dynamic_cast<LeaderEnv*>(env_.get())) {
    if (follower) throw std::invalid_argument("set_next_start: leader has no follower pose");
    leader->SetNextStart(pose);
  } else if (auto* f = dynamic_cast<FollowerEnv*>(env_.get())) {
    if (!follower) {
      throw std::invalid_argument(
          "set_next_start: follower: expected the leader's and the follower's pose");
    }
    f->SetNextStart(pose, *follower);
  }
}

const EpisodeRecord& PyEnv::record() const {
  if (!recorded_) {
    throw std::logic_error(
        "no episode recorded: turn recording on (render_mode='rgb_array' or record=True) and "
        "reset");
  }
  return recorder_.record();
}

namespace {

Pose2 PoseFrom(const std::vector<double>& p, const char* what) {
  if (p.size() != 3) {
    throw std::invalid_argument(std::string(what) + ": expected [x, y, theta], got " +
                                std::to_string(p.size()) + " values");
  }
  return {p[0], p[1], p[2]};
}

/// Gymnasium's vector env over rlnav::VectorEnv: the batch is copied out into fresh arrays.
class PyVectorEnv {
 public:
  PyVectorEnv(const PyEnv& prototype, const VectorEnvConfig& config)
      : vector_(prototype.env(), config), actions_(2, config.num_envs) {}

  int num_envs() const { return vector_.num_envs(); }
  int num_threads() const { return vector_.num_threads(); }

  py::tuple Reset(const py::object& seed) {
    if (seed.is_none()) {
      py::gil_scoped_release release;
      vector_.Reset();
    } else if (py::isinstance<py::int_>(seed)) {
      const auto s = seed.cast<std::uint64_t>();
      py::gil_scoped_release release;
      vector_.Reset(s);
    } else {
      seeds_ = seed.cast<std::vector<std::optional<std::uint64_t>>>();
      py::gil_scoped_release release;
      vector_.Reset(seeds_);
    }
    Keys();
    return py::make_tuple(CopyColumnsAsRows(vector_.observations()),
                          keys_->VectorDict(vector_.infos()));
  }

  py::tuple Step(const DoubleArray& actions) {
    const int dim = vector_.single_action_space().size();
    if (actions.ndim() != 2 || actions.shape(0) != vector_.num_envs() || actions.shape(1) != dim) {
      throw std::invalid_argument("actions: expected shape (" + std::to_string(num_envs()) + ", " +
                                  std::to_string(dim) + "), got " + ShapeString(actions));
    }
    // A C-contiguous (N x dim) array is the column-major (dim x N) matrix the batch takes.
    const Eigen::Map<const Eigen::MatrixXd> batch(actions.data(), dim, vector_.num_envs());
    {
      py::gil_scoped_release release;
      vector_.Step(batch);
    }
    Keys();
    return py::make_tuple(CopyColumnsAsRows(vector_.observations()), CopyVector(vector_.rewards()),
                          CopyFlags(vector_.terminated()), CopyFlags(vector_.truncated()),
                          keys_->VectorDict(vector_.infos()));
  }

  py::array_t<bool> autoreset() const { return CopyFlags(vector_.autoreset()); }

 private:
  void Keys() {
    const Info& info = vector_.infos()[0];
    if (!keys_ || !keys_->Matches(info.term_names))
      keys_ = std::make_unique<InfoKeys>(info.term_names);
  }

  VectorEnv vector_;
  Eigen::MatrixXd actions_;
  std::vector<std::optional<std::uint64_t>> seeds_;
  std::unique_ptr<InfoKeys> keys_;
};

py::array_t<double> BoxBound(const Eigen::VectorXd& v) {
  return CopyVector(v);
}

}  // namespace

void BindEnvs(py::module_& m) {
  py::class_<PyEnv>(m, "Env", "A single-agent rlnav env (navigation, leader, follower).")
      .def(py::init([](const std::string& scenario) {
             return std::make_unique<PyEnv>(LoadScenarioByName(scenario));
           }),
           py::arg("scenario"),
           "The env of a scenario: a built-in name (rlnav.scenario_names()) or a YAML file.")
      .def_static(
          "from_yaml",
          [](const std::string& text, const std::string& file) {
            return std::make_unique<PyEnv>(ParseScenario(text, file));
          },
          py::arg("text"), py::arg("file") = "<string>", "The env of a scenario given as text.")
      .def("clone", [](const PyEnv& env) { return std::make_unique<PyEnv>(env); })
      .def_property_readonly("name", [](const PyEnv& e) { return std::string(e.env().name()); })
      .def_property_readonly("scenario_name", [](const PyEnv& e) { return e.scenario().name; })
      .def_property_readonly("scenario_yaml",
                             [](const PyEnv& e) { return EmitScenario(e.scenario()); })
      .def_property_readonly(
          "observation_low",
          [](const PyEnv& e) { return BoxBound(e.env().observation_space().low); })
      .def_property_readonly(
          "observation_high",
          [](const PyEnv& e) { return BoxBound(e.env().observation_space().high); })
      .def_property_readonly("action_low",
                             [](const PyEnv& e) { return BoxBound(e.env().action_space().low); })
      .def_property_readonly("action_high",
                             [](const PyEnv& e) { return BoxBound(e.env().action_space().high); })
      .def_property_readonly("max_steps", [](const PyEnv& e) { return e.view().max_steps; })
      .def_property_readonly("control_dt", [](const PyEnv& e) { return e.view().control_dt; })
      .def_property_readonly("evaluation_seeds",
                             [](const PyEnv& e) {
                               const EvaluationSpec& ev = e.scenario().evaluation;
                               std::vector<std::uint64_t> seeds;
                               for (int i = 0; i < ev.episodes; ++i)
                                 seeds.push_back(ev.SeedOf(i));
                               return seeds;
                             })
      .def_property_readonly("evaluation_starts",
                             [](const PyEnv& e) {
                               std::vector<std::vector<double>> starts;
                               for (const Pose2& p : e.scenario().evaluation.starts)
                                 starts.push_back({p.x, p.y, p.theta});
                               return starts;
                             })
      .def("reset", &PyEnv::Reset, py::arg("seed") = py::none())
      .def("step", &PyEnv::Step, py::arg("action"))
      .def(
          "set_next_start",
          [](PyEnv& e, const std::vector<double>& pose,
             const std::optional<std::vector<double>>& follower) {
            std::optional<Pose2> f;
            if (follower) f = PoseFrom(*follower, "follower");
            e.SetNextStart(PoseFrom(pose, "pose"), f);
          },
          py::arg("pose"), py::arg("follower") = py::none())
      .def_property("recording", &PyEnv::recording, &PyEnv::set_recording)
      .def("record", &PyEnv::record, py::return_value_policy::copy,
           "A copy of the episode recorded so far (an EpisodeRecord).");

  py::class_<PyVectorEnv>(m, "VectorEnv", "rlnav::VectorEnv: N copies of an env on C++ threads.")
      .def(py::init([](const PyEnv& prototype, int num_envs, int num_threads, int spin_rounds) {
             return std::make_unique<PyVectorEnv>(
                 prototype,
                 VectorEnvConfig{
                     .num_envs = num_envs, .num_threads = num_threads, .spin_rounds = spin_rounds});
           }),
           py::arg("prototype"), py::arg("num_envs"), py::arg("num_threads") = 1,
           py::arg("spin_rounds") = 1000)
      .def_property_readonly("num_envs", &PyVectorEnv::num_envs)
      .def_property_readonly("num_threads", &PyVectorEnv::num_threads)
      .def("reset", &PyVectorEnv::Reset, py::arg("seed") = py::none())
      .def("step", &PyVectorEnv::Step, py::arg("actions"))
      .def_property_readonly("autoreset", &PyVectorEnv::autoreset);
}

}  // namespace rlnav::python
