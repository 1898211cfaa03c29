// Learning apart from stepping, for rlnav/distributed/apex.py: a scenario's SAC learner
// (rlnav::agents::ReplayLearner) and its experience collector (rlnav::agents::Collector). Weights
// cross as policy bytes and transitions as numpy arrays, so nothing native is pickled.
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "convert.h"
#include "rlnav/agents/collector.h"
#include "rlnav/agents/sac.h"
#include "rlnav/io/training_log.h"
#include "rlnav/scenarios/build.h"

namespace rlnav::python {
namespace {

using FlagArray = py::array_t<bool, py::array::c_style | py::array::forcecast>;

/// (n x rows) C-contiguous `a` as the column-major (rows x n) matrix, copied; throws
/// std::invalid_argument naming `what` for another shape.
Eigen::MatrixXd Columns(const DoubleArray& a, Eigen::Index rows, Eigen::Index n, const char* what) {
  if (a.ndim() != 2 || a.shape(0) != n || a.shape(1) != rows) {
    throw std::invalid_argument(std::string(what) + ": expected shape (" + std::to_string(n) +
                                ", " + std::to_string(rows) + "), got " + ShapeString(a));
  }
  return Eigen::Map<const Eigen::MatrixXd>(a.data(), rows, n);
}

py::array_t<bool> Flags(const FlagVector& f) {
  return CopyFlags(f);
}

class PyLearner {
 public:
  PyLearner(const std::string& scenario, std::uint64_t seed, std::optional<int> batch_size,
            std::optional<std::int64_t> replay_capacity, int update_threads)
      : scenario_(LoadScenarioByName(scenario)) {
    config_ = TrainerConfigFor(scenario_, "sac");
    config_.seed = seed;
    if (batch_size) config_.batch_size = *batch_size;
    if (replay_capacity) config_.replay_capacity = *replay_capacity;
    config_.update_threads = update_threads;
    env_ = BuildTrainingEnv(scenario_);
    // The network initialisation has its own stream, as in `rlnav train`.
    std::mt19937_64 init_rng(agents::SplitMix64(seed ^ 0x5EEDu));
    agent_ = std::make_unique<agents::SacAgent>(env_->observation_space().size(),
                                                env_->action_space().size(),
                                                scenario_.agent.configs.sac, init_rng);
    learner_ = std::make_unique<agents::ReplayLearner>(*agent_, config_);
  }

  void Add(const DoubleArray& observations, const DoubleArray& actions, const DoubleArray& rewards,
           const DoubleArray& next_observations, const FlagArray& terminated) {
    if (rewards.ndim() != 1) {
      throw std::invalid_argument("rewards: expected a 1-d array, got shape " +
                                  ShapeString(rewards));
    }
    const Eigen::Index n = rewards.shape(0);
    if (terminated.ndim() != 1 || terminated.shape(0) != n) {
      throw std::invalid_argument("terminated: expected shape (" + std::to_string(n) + ",), got " +
                                  ShapeString(terminated));
    }
    agents::Transitions t;
    t.observations = Columns(observations, agent_->observation_dim(), n, "observations");
    t.actions = Columns(actions, agent_->action_dim(), n, "actions");
    t.next_observations =
        Columns(next_observations, agent_->observation_dim(), n, "next_observations");
    t.rewards = Eigen::Map<const Eigen::VectorXd>(rewards.data(), n);
    t.terminated = Eigen::Map<const FlagVector>(terminated.data(), n);
    py::gil_scoped_release release;
    learner_->Add(t);
  }

  py::dict Update(int updates) {
    agents::LearnerStats s;
    {
      py::gil_scoped_release release;
      s = learner_->Update(updates);
    }
    py::dict d;
    d["updates"] = s.updates;
    d["critic_loss"] = s.critic_loss;
    d["actor_loss"] = s.actor_loss;
    d["alpha"] = s.alpha;
    return d;
  }

  py::bytes PolicyBytes() const {
    std::string bytes;
    {
      py::gil_scoped_release release;
      bytes = agent_->PolicyBytes();
    }
    return py::bytes(bytes);
  }

  double Evaluate() {
    py::gil_scoped_release release;
    return agents::EvaluatePolicy(*env_, *agent_, config_.eval_episodes, config_.eval_seed);
  }

  py::array_t<double> QValues(const DoubleArray& observations, const DoubleArray& actions) {
    if (observations.ndim() != 2) {
      throw std::invalid_argument("observations: expected shape (n, " +
                                  std::to_string(agent_->observation_dim()) + "), got " +
                                  ShapeString(observations));
    }
    const Eigen::Index n = observations.shape(0);
    const Eigen::MatrixXd s = Columns(observations, agent_->observation_dim(), n, "observations");
    const Eigen::MatrixXd a = Columns(actions, agent_->action_dim(), n, "actions");
    Eigen::VectorXd q(n);
    {
      py::gil_scoped_release release;
      for (Eigen::Index j = 0; j < n; ++j)
        q[j] = agent_->QValue(s.col(j), a.col(j));
    }
    return CopyVector(q);
  }

  void SavePolicy(const std::filesystem::path& path) const {
    py::gil_scoped_release release;
    agent_->SavePolicy(path);
  }
  void SaveCheckpoint(const std::filesystem::path& path, const py::dict& extras) const {
    agents::ReplayLearner::CheckpointExtras entries;
    for (const auto& [name, bytes] : extras)
      entries[py::cast<std::string>(name)] = py::cast<std::string>(bytes);
    py::gil_scoped_release release;
    learner_->SaveCheckpoint(path, entries);
  }
  py::dict LoadCheckpoint(const std::filesystem::path& path) {
    agents::ReplayLearner::CheckpointExtras entries;
    {
      py::gil_scoped_release release;
      entries = learner_->LoadCheckpoint(path);
    }
    py::dict d;
    for (const auto& [name, bytes] : entries)
      d[py::str(name)] = py::bytes(bytes);
    return d;
  }

  py::dict Settings() const {
    const agents::SacConfig& sac = scenario_.agent.configs.sac;
    py::dict d;
    d["scenario"] = scenario_.name;
    d["env"] = std::string(env_->name());
    d["seed"] = config_.seed;
    d["max_episodes"] = config_.max_episodes;
    d["batch_size"] = config_.batch_size;
    d["replay_capacity"] = config_.replay_capacity;
    d["warmup_actions"] = config_.warmup_actions;
    d["eval_every"] = config_.eval_every;
    d["eval_episodes"] = config_.eval_episodes;
    d["eval_seed"] = config_.eval_seed;
    d["stop_score"] = config_.stop_score;
    d["average_window"] = config_.average_window;
    d["checkpoint_every"] = config_.checkpoint_every;
    d["update_threads"] = config_.update_threads;
    d["log_std_min"] = sac.log_std_min;
    d["log_std_max"] = sac.log_std_max;
    return d;
  }

  std::int64_t replay_size() const { return learner_->replay().size(); }
  long updates() const { return learner_->updates(); }
  int observation_dim() const { return agent_->observation_dim(); }
  int action_dim() const { return agent_->action_dim(); }

 private:
  Scenario scenario_;
  agents::TrainerConfig config_;
  std::unique_ptr<Env> env_;  // evaluation
  std::unique_ptr<agents::SacAgent> agent_;
  std::unique_ptr<agents::ReplayLearner> learner_;
};

class PyCollector {
 public:
  PyCollector(const std::string& scenario, std::uint64_t seed, int num_envs,
              std::int64_t random_actions, int num_threads) {
    const Scenario s = LoadScenarioByName(scenario);
    const std::unique_ptr<Env> env = BuildTrainingEnv(s);
    collector_ = std::make_unique<agents::Collector>(
        *env, agents::CollectorConfig{.num_envs = num_envs,
                                      .num_threads = num_threads,
                                      .seed = seed,
                                      .random_actions = random_actions,
                                      .log_std_min = s.agent.configs.sac.log_std_min,
                                      .log_std_max = s.agent.configs.sac.log_std_max});
  }

  void SetPolicy(const py::bytes& bytes) {
    const std::string data = bytes;
    py::gil_scoped_release release;
    collector_->SetPolicy(data);
  }

  py::dict Collect(int steps) {
    {
      py::gil_scoped_release release;
      collector_->Collect(steps, &out_);
    }
    py::dict d;
    d["observations"] = CopyColumnsAsRows(out_.observations);
    d["actions"] = CopyColumnsAsRows(out_.actions);
    d["rewards"] = CopyVector(out_.rewards);
    d["next_observations"] = CopyColumnsAsRows(out_.next_observations);
    d["terminated"] = Flags(out_.terminated);
    d["truncated"] = Flags(out_.truncated);
    d["episode_returns"] = CopyVector(Eigen::Map<const Eigen::VectorXd>(
        out_.episode_returns.data(), static_cast<Eigen::Index>(out_.episode_returns.size())));
    py::array_t<std::int64_t> lengths(static_cast<py::ssize_t>(out_.episode_lengths.size()));
    for (std::size_t k = 0; k < out_.episode_lengths.size(); ++k)
      lengths.mutable_data()[k] = out_.episode_lengths[k];
    d["episode_lengths"] = lengths;
    d["episode_first_observations"] = CopyColumnsAsRows(out_.episode_first_observations);
    d["episode_first_actions"] = CopyColumnsAsRows(out_.episode_first_actions);
    return d;
  }

  int num_envs() const { return collector_->num_envs(); }
  int observation_dim() const { return collector_->observation_dim(); }
  std::int64_t total_steps() const { return collector_->total_steps(); }

 private:
  std::unique_ptr<agents::Collector> collector_;
  agents::Transitions out_;
};

}  // namespace

void BindLearn(py::module_& m) {
  py::class_<PyLearner>(m, "SacLearner",
                        "A scenario's SAC agent and replay buffer, fed transitions from outside "
                        "(rlnav::agents::ReplayLearner).")
      .def(py::init<const std::string&, std::uint64_t, std::optional<int>,
                    std::optional<std::int64_t>, int>(),
           py::arg("scenario"), py::arg("seed") = 1, py::arg("batch_size") = py::none(),
           py::arg("replay_capacity") = py::none(), py::arg("update_threads") = 1)
      .def("add", &PyLearner::Add, py::arg("observations"), py::arg("actions"), py::arg("rewards"),
           py::arg("next_observations"), py::arg("terminated"),
           "Stores (n) transitions: (n, obs) observations, (n, act) actions, (n) rewards, (n, obs) "
           "next observations, (n) terminated flags.")
      .def("update", &PyLearner::Update, py::arg("updates"),
           "Runs `updates` SAC updates (none while the buffer holds less than a batch): "
           "{'updates', 'critic_loss', 'actor_loss', 'alpha'}.")
      .def("policy_bytes", &PyLearner::PolicyBytes, "The actor as the bytes of a .policy file.")
      .def("evaluate", &PyLearner::Evaluate,
           "The training evaluation (training.eval_episodes deterministic episodes, seeds "
           "eval_seed + i): the mean total reward, as `rlnav train` logs it.")
      .def("q_values", &PyLearner::QValues, py::arg("observations"), py::arg("actions"),
           "Q_1(s, a) of (n, obs) observations and (n, act) actions.")
      .def("save_policy", &PyLearner::SavePolicy, py::arg("path"))
      .def("save_checkpoint", &PyLearner::SaveCheckpoint, py::arg("path"),
           py::arg("extras") = py::dict(),
           "Writes the agent, the replay buffer, the RNG and the update count, and `extras` "
           "({name: bytes}, kept beside them), atomically.")
      .def("load_checkpoint", &PyLearner::LoadCheckpoint, py::arg("path"),
           "Restores what save_checkpoint wrote (the next updates are the saving learner's, bit "
           "for bit) and returns its extras; a file of another kind or for other sizes is a "
           "RuntimeError naming the file and what differs.")
      .def_property_readonly("settings", &PyLearner::Settings)
      .def_property_readonly("replay_size", &PyLearner::replay_size)
      .def_property_readonly("updates", &PyLearner::updates)
      .def_property_readonly("observation_dim", &PyLearner::observation_dim)
      .def_property_readonly("action_dim", &PyLearner::action_dim);

  py::class_<PyCollector>(m, "SacCollector",
                          "A scenario's vector env stepped with SAC exploration actions "
                          "(rlnav::agents::Collector).")
      .def(py::init<const std::string&, std::uint64_t, int, std::int64_t, int>(),
           py::arg("scenario"), py::arg("seed"), py::arg("num_envs") = 4,
           py::arg("random_actions") = 512, py::arg("num_threads") = 1)
      .def("set_policy", &PyCollector::SetPolicy, py::arg("policy_bytes"))
      .def("collect", &PyCollector::Collect, py::arg("steps"),
           "Steps every env `steps` times: a dict of numpy arrays, row t * num_envs + i env i's "
           "step t.")
      .def_property_readonly("num_envs", &PyCollector::num_envs)
      .def_property_readonly("observation_dim", &PyCollector::observation_dim)
      .def_property_readonly("total_steps", &PyCollector::total_steps);

  m.def(
      "write_training_log",
      [](const std::vector<std::vector<double>>& rows, const std::filesystem::path& path) {
        std::vector<TrainingLogRow> log;
        std::vector<double> flat;
        for (const std::vector<double>& r : rows)
          flat.insert(flat.end(), r.begin(), r.end());
        log = UnflattenTrainingLog(flat);
        py::gil_scoped_release release;
        SaveTrainingLogCsv(log, path);
      },
      py::arg("rows"), py::arg("path"),
      "Writes train_log.csv atomically from rows of the 10 columns (episode, steps, reward, "
      "running_average, eval_score, q0, critic_loss, actor_loss, alpha, wall_time).");
  m.def(
      "read_training_log",
      [](const std::filesystem::path& path) {
        std::vector<double> flat;
        {
          py::gil_scoped_release release;
          flat = FlattenTrainingLog(LoadTrainingLogCsv(path));
        }
        const std::size_t width = kTrainingLogColumns.size();
        std::vector<std::vector<double>> rows;
        for (std::size_t i = 0; i + width <= flat.size(); i += width)
          rows.emplace_back(flat.begin() + static_cast<std::ptrdiff_t>(i),
                            flat.begin() + static_cast<std::ptrdiff_t>(i + width));
        return rows;
      },
      py::arg("path"),
      "The rows of a train_log.csv as lists of the 10 columns of write_training_log (NaN for an "
      "empty cell).");
  m.def("collector_seed", &agents::CollectorSeed, py::arg("seed"), py::arg("index"),
        py::arg("resume") = 0, py::arg("restart") = 0,
        "The seed of collector `index` of an Ape-X run (agents::CollectorSeed).");
}

}  // namespace rlnav::python
