// The run layer (rlnav/run/runner.h) for rlnav.run_episodes, rlnav.evaluate and each actor of
// rlnav.distributed.evaluate: the same runner, plan, policy names and follower shield as `rlnav
// run` and `rlnav eval`, so that every door gives the same episodes.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "convert.h"
#include "rlnav/run/episode_plan.h"
#include "rlnav/run/policies.h"
#include "rlnav/run/run_directory.h"
#include "rlnav/run/runner.h"
#include "rlnav/scenarios/build.h"

namespace rlnav::python {
namespace {

/// A Python object with act(observation) -> action behind the Policy interface: the GIL is taken
/// for the call, the action checked for shape and finite values.
class ObjectPolicy final : public Policy {
 public:
  ObjectPolicy(py::object act, int action_dim) : act_(std::move(act)), action_dim_(action_dim) {}
  ~ObjectPolicy() override {
    py::gil_scoped_acquire gil;
    act_ = py::object();
  }

  void Act(const PolicyInput& input, Eigen::Ref<Eigen::VectorXd> action) override {
    py::gil_scoped_acquire gil;
    const py::object result = act_(CopyVector(input.observation));
    const DoubleArray a = DoubleArray::ensure(result);
    if (!a || a.ndim() != 1 || a.shape(0) != action_dim_) {
      throw std::invalid_argument("policy: act(observation) must return " +
                                  std::to_string(action_dim_) + " numbers, got " +
                                  std::string(py::repr(result)));
    }
    for (int i = 0; i < action_dim_; ++i) {
      if (!std::isfinite(a.data()[i])) {
        throw std::invalid_argument("policy: act(observation) returned a non-finite action " +
                                    std::string(py::repr(result)));
      }
      action[i] = a.data()[i];
    }
  }

 private:
  py::object act_;
  int action_dim_;
};

ShieldChoice Shield(const std::optional<bool>& shield) {
  if (!shield) return ShieldChoice::kScenario;
  return *shield ? ShieldChoice::kRequired : ShieldChoice::kOff;
}

/// One policy as Python gives it: a name (a controller, a file, a shipped model, "default"), a
/// (name, bytes or None) source as policy_source() returns it, an rlnav.Policy (its file), or
/// None: nothing that makes the Policy from Python (see Runner::Make).
std::optional<PolicySource> SourceOf(const py::handle& p, const py::handle& policy_type) {
  if (py::isinstance<py::str>(p)) {
    const std::string name = p.cast<std::string>();
    if (name == "default") return PolicySource{name, std::nullopt};
    return ResolvePolicySource(name, "policy");
  }
  if (py::hasattr(p, "__fspath__")) {
    return ResolvePolicySource(py::str(py::module_::import("os").attr("fspath")(p)), "policy");
  }
  if (py::isinstance<py::tuple>(p) && py::len(p) == 2) {
    const py::tuple t = py::reinterpret_borrow<py::tuple>(p);
    PolicySource source{t[0].cast<std::string>(), std::nullopt};
    if (!t[1].is_none()) source.bytes = t[1].cast<std::string>();
    return source;
  }
  if (py::isinstance(p, policy_type)) {
    return ResolvePolicySource(py::str(p.attr("path")), "policy");
  }
  if (!py::hasattr(p, "act")) {
    throw py::type_error(
        "policy: expected a policy name or file, an rlnav.Policy, or an object with "
        "act(observation) -> action, got " +
        std::string(py::str(py::type::of(p).attr("__name__"))));
  }
  return std::nullopt;
}

std::uint64_t Seed(const py::handle& s) {
  const py::object index = AsInteger(s);  // an int, or a numpy integer
  if (!index) throw py::type_error("seeds: expected ints, got " + std::string(py::repr(s)));
  const py::int_ value = py::reinterpret_borrow<py::int_>(index);
  if (value < py::int_(0) ||
      value >= py::int_(py::module_::import("builtins").attr("pow")(2, 64))) {
    throw std::invalid_argument("seeds: expected values in [0, 2^64), got " +
                                std::string(py::repr(s)));
  }
  return value.cast<std::uint64_t>();
}

/// The plan of `scenario` (MakeEpisodePlan) for Python arguments: episodes an int or None, seeds
/// an int (the first seed), a sequence of ints or None. (seed, start or None) per episode.
py::list PlanList(const Scenario& scenario, const py::object& episodes, const py::object& seeds,
                  bool drawn_starts) {
  PlanRequest request;
  if (!episodes.is_none()) {
    const py::object index = AsInteger(episodes);  // an int, or a numpy integer
    if (!index) {
      throw py::type_error("episodes: expected an int, got " + std::string(py::repr(episodes)));
    }
    const py::int_ n = py::reinterpret_borrow<py::int_>(index);
    if (n < py::int_(1) || n > py::int_(kMaxEvaluationEpisodes)) {
      throw std::invalid_argument("episodes: expected 1 to " +
                                  std::to_string(kMaxEvaluationEpisodes) + ", got " +
                                  std::string(py::str(n)));
    }
    request.episodes = n.cast<int>();
    request.drawn_starts = drawn_starts;
  }
  if (!seeds.is_none()) {
    if (AsInteger(seeds)) {
      request.first_seed = Seed(seeds);
    } else if (py::isinstance<py::str>(seeds) || py::isinstance<py::bytes>(seeds) ||
               !py::isinstance<py::sequence>(seeds)) {
      throw py::type_error("seeds: expected an int or a sequence of ints, got " +
                           std::string(py::repr(seeds)));
    } else {
      const py::sequence list = py::reinterpret_borrow<py::sequence>(seeds);
      if (py::len(list) > static_cast<std::size_t>(kMaxEvaluationEpisodes)) {
        throw std::invalid_argument("seeds: expected 1 to " +
                                    std::to_string(kMaxEvaluationEpisodes) + " seeds, got " +
                                    std::to_string(py::len(list)));
      }
      for (const py::handle& s : list)
        request.seeds.push_back(Seed(s));
      if (request.seeds.empty()) throw std::invalid_argument("seeds: expected at least one seed");
    }
  }
  const EpisodePlan plan = MakeEpisodePlan(scenario, request);
  py::list out;
  for (std::size_t i = 0; i < plan.size(); ++i) {
    py::object start = py::none();
    if (!plan.starts[i].empty()) {
      py::list poses;
      for (const Pose2& p : plan.starts[i])
        poses.append(py::make_tuple(p.x, p.y, p.theta));
      start = poses;
    }
    out.append(py::make_tuple(plan.seeds[i], start));
  }
  return out;
}

class PyRunner {
 public:
  PyRunner(const std::string& scenario, const py::list& policies, std::optional<bool> shield,
           const py::handle& policy_type) {
    Scenario s = LoadScenarioByName(scenario);
    std::vector<std::optional<PolicySource>> sources;
    bool objects = false;
    for (const py::handle& p : policies) {
      sources.push_back(SourceOf(p, policy_type));
      objects |= !sources.back().has_value();
    }
    if (!objects) {
      std::vector<PolicySource> names;
      for (auto& source : sources)
        names.push_back(std::move(*source));
      runner_ = std::make_unique<ScenarioRunner>(std::move(s), names, Shield(shield), "policy");
      return;
    }
    // Python objects: one policy per agent, made against the env's spaces.
    const std::unique_ptr<EnvBase> probe = Build(s).TakeEnv();
    if (sources.size() != static_cast<std::size_t>(probe->num_agents())) {
      throw std::invalid_argument("policy: a Python policy object needs one policy per agent (" +
                                  std::to_string(probe->num_agents()) + "), got " +
                                  std::to_string(sources.size()));
    }
    std::vector<NamedPolicy> made;
    for (std::size_t i = 0; i < sources.size(); ++i) {
      const int agent = static_cast<int>(i);
      if (sources[i] && sources[i]->name == "default") {
        made.push_back(BestAvailablePolicy(*probe, agent));
      } else if (sources[i]) {
        made.push_back(
            MakeNamedPolicy(*sources[i], probe->spec().ObservationSpaceOf(agent).size(), "policy"));
      } else {
        const py::handle p = policies[i];
        made.push_back(
            {std::make_unique<ObjectPolicy>(py::reinterpret_borrow<py::object>(p.attr("act")),
                                            probe->spec().action_space.size()),
             std::string(py::str(py::type::of(p).attr("__name__")))});
      }
    }
    runner_ = std::make_unique<ScenarioRunner>(std::move(s), std::move(made), Shield(shield));
  }

  ~PyRunner() {
    // Python policy objects are released with the GIL held (ObjectPolicy's destructor takes it).
    py::gil_scoped_release release;
    runner_.reset();
  }

  EpisodeRecord Run(std::uint64_t seed,
                    const std::optional<std::vector<std::vector<double>>>& start) {
    std::vector<Pose2> poses;
    if (start) {
      for (const std::vector<double>& p : *start) {
        if (p.size() != 3) {
          throw std::invalid_argument("start: expected [x, y, theta] per robot, got " +
                                      std::to_string(p.size()) + " values");
        }
        poses.push_back(Pose2{p[0], p[1], p[2]});
      }
    }
    const ExclusiveUse::Scope scope(&use_, "ScenarioRunner.run");
    py::gil_scoped_release release;
    return runner_->Run(seed, poses);
  }

  py::list Plan(const py::object& episodes, const py::object& seeds, bool drawn_starts) const {
    return PlanList(runner_->scenario(), episodes, seeds, drawn_starts);
  }

  std::string label() const { return runner_->label(); }
  // Under the guard: the shields' counters change while another thread is inside run().
  long interventions() const {
    const ExclusiveUse::Scope scope(&use_, "ScenarioRunner.interventions");
    return runner_->interventions();
  }
  bool shielded() const { return !runner_->shields().empty(); }
  int num_agents() const { return runner_->env().num_agents(); }

 private:
  std::unique_ptr<ScenarioRunner> runner_;
  mutable ExclusiveUse use_;
};

}  // namespace

namespace {

// A run directory held open by Python (the context manager of rlnav.distributed's writers): the
// lock lasts until close() or the end of the `with`.
class PyRunDirectory {
 public:
  PyRunDirectory(const std::filesystem::path& path, const std::string& existing,
                 const std::vector<std::string>& outputs, const std::vector<std::string>& subdirs,
                 const std::string& option, const std::string& replace_hint) {
    RunDirectory::Existing mode = RunDirectory::Existing::kRefuse;
    if (existing == "replace") {
      mode = RunDirectory::Existing::kReplace;
    } else if (existing == "reuse") {
      mode = RunDirectory::Existing::kReuse;
    } else if (existing != "refuse") {
      throw std::invalid_argument("existing: expected one of: refuse, replace, reuse, got '" +
                                  existing + "'");
    }
    dir_.emplace(path, option, mode, outputs, subdirs, replace_hint);
  }
  std::filesystem::path path() const { return Held().path(); }
  void Keep() { Held().Keep(); }
  void Close() { dir_.reset(); }
  bool open() const { return dir_.has_value(); }

 private:
  const RunDirectory& Held() const {
    if (!dir_) throw std::runtime_error("RunDirectory: closed");
    return *dir_;
  }
  RunDirectory& Held() {
    if (!dir_) throw std::runtime_error("RunDirectory: closed");
    return *dir_;
  }
  std::optional<RunDirectory> dir_;
};

}  // namespace

void BindRun(py::module_& m) {
  py::register_exception<ExistingRunError>(m, "ExistingRunError", PyExc_FileExistsError);
  py::class_<PyRunDirectory>(
      m, "RunDirectory",
      "A run's output directory while it writes into it (rlnav/run/run_directory.h, the rule of "
      "`rlnav run`, `eval` and `train`): refused if it holds files (ExistingRunError, a "
      "FileExistsError) unless `existing` is "
      "'replace' (the run's `outputs` are removed; a name ending in '*' is a prefix, one "
      "starting with '*' a suffix) or 'reuse' (a resumed run); locked against another process; "
      "the temporaries of killed writers removed; removed again on close() if nothing was "
      "written and keep() was not called. A context manager.")
      .def(py::init<const std::filesystem::path&, const std::string&,
                    const std::vector<std::string>&, const std::vector<std::string>&,
                    const std::string&, const std::string&>(),
           py::arg("path"), py::arg("existing") = "refuse",
           py::arg("outputs") = std::vector<std::string>{},
           py::arg("subdirs") = std::vector<std::string>{}, py::arg("option") = "out",
           py::arg("replace_hint") = "pass force=True to replace the run in it")
      .def_property_readonly("path", &PyRunDirectory::path)
      .def_property_readonly("open", &PyRunDirectory::open)
      .def("keep", &PyRunDirectory::Keep, "Marks the directory as holding results.")
      .def("close", &PyRunDirectory::Close,
           "Releases the lock (and removes what it made if "
           "nothing was written and keep() was not called).")
      .def(
          "__enter__", [](PyRunDirectory& d) -> PyRunDirectory& { return d; },
          py::return_value_policy::reference)
      .def("__exit__", [](PyRunDirectory& d, py::args) { d.Close(); });

  const py::object policy_type = m.attr("Policy");
  py::class_<PyRunner>(m, "ScenarioRunner",
                       "The run layer: a scenario's env with one policy per agent inside the "
                       "scenario's follower shield (rlnav/run/runner.h), as `rlnav run` and "
                       "`rlnav eval` run it.")
      .def(py::init([policy_type](const std::string& scenario, const py::list& policies,
                                  std::optional<bool> shield) {
             return std::make_unique<PyRunner>(scenario, policies, shield, policy_type);
           }),
           py::arg("scenario"), py::arg("policies"), py::arg("shield") = py::none())
      .def("run", &PyRunner::Run, py::arg("seed"), py::arg("start") = py::none(),
           "One recorded episode reset with `seed`, from `start` ([x, y, theta] per robot) or a "
           "drawn one.")
      .def("plan", &PyRunner::Plan, py::arg("episodes") = py::none(), py::arg("seeds") = py::none(),
           py::arg("drawn_starts") = true,
           "(seed, start or None) of every episode, as `rlnav eval` plans them.")
      .def_property_readonly("label", &PyRunner::label)
      .def_property_readonly("interventions", &PyRunner::interventions)
      .def_property_readonly("shielded", &PyRunner::shielded)
      .def_property_readonly("num_agents", &PyRunner::num_agents);

  m.def(
      "policy_source",
      [](const std::string& name) -> py::tuple {
        const PolicySource s = ResolvePolicySource(name, "policy");
        if (!s.bytes) return py::make_tuple(s.name, py::none());
        return py::make_tuple(s.name, py::bytes(*s.bytes));
      },
      py::arg("name"),
      "(name, bytes of the policy file or None for a controller): a policy made portable, "
      "resolved as --policy resolves it.");
  m.def(
      "episode_plan",
      [](const std::string& scenario, const py::object& episodes, const py::object& seeds,
         bool drawn_starts) {
        return PlanList(LoadScenarioByName(scenario), episodes, seeds, drawn_starts);
      },
      py::arg("scenario"), py::arg("episodes") = py::none(), py::arg("seeds") = py::none(),
      py::arg("drawn_starts") = true,
      "(seed, start or None) of every episode of the scenario, as `rlnav eval` plans them.");
  m.def("controller_names", [] { return std::string(kControllerNames); });
}

}  // namespace rlnav::python
