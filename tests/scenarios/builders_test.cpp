// Build and BuildTrainingEnv (scenarios/src/builders.cpp): a scenario is built once (each model
// file read once, one physics world), a formation trains one follower among partners, and what
// only building shows is reported at the key.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>

#include <sys/inotify.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "error_of.h"
#include "scratch_dir.h"

#include "rlnav/env/one_learner_env.h"
#include "rlnav/env/world.h"
#include "rlnav/io/file_io.h"
#include "rlnav/io/input_error.h"
#include "rlnav/scenarios/build.h"

namespace rlnav {
namespace {

void Write(const std::filesystem::path& path, const std::string& text) {
  WriteFileAtomically(path, text);
}

// Counts the opens of files through inotify: what the kernel saw, not what the code reports.
class OpenCounter {
 public:
  OpenCounter() : fd_(inotify_init1(IN_NONBLOCK | IN_CLOEXEC)) {}
  ~OpenCounter() { close(fd_); }
  OpenCounter(const OpenCounter&) = delete;
  OpenCounter& operator=(const OpenCounter&) = delete;

  void Watch(const std::filesystem::path& file) {
    const int wd = inotify_add_watch(fd_, file.c_str(), IN_OPEN);
    ASSERT_GE(wd, 0) << file;
    watches_[wd] = file.filename().string();
  }
  // Opens of each watched file since the last call.
  std::map<std::string, int> Take() {
    std::map<std::string, int> opens;
    for (const auto& [wd, name] : watches_)
      opens[name] = 0;
    alignas(inotify_event) char buffer[4096];
    for (;;) {
      const ssize_t n = read(fd_, buffer, sizeof buffer);
      if (n <= 0) break;
      for (ssize_t i = 0; i < n;) {
        const auto* event = reinterpret_cast<const inotify_event*>(buffer + i);
        if ((event->mask & IN_OPEN) != 0) ++opens[watches_[event->wd]];
        i += static_cast<ssize_t>(sizeof(inotify_event) + event->len);
      }
    }
    return opens;
  }

 private:
  int fd_;
  std::map<int, std::string> watches_;
};

// The named shipped models copied into the case's own directory, which ModelDirectory() is while
// this lives ($RLNAV_MODEL_DIR): an inotify watch sees the opens of every process, and ctest runs
// other tests, which read the shipped models, beside this one.
class PrivateModels {
 public:
  explicit PrivateModels(std::initializer_list<const char*> names)
      : dir_(test::CaseDirectory("rlnav_models_")) {
    const std::filesystem::path shipped = ModelDirectory();
    for (const char* name : names)
      std::filesystem::copy_file(shipped / name, dir_ / name);
    if (const char* old = std::getenv("RLNAV_MODEL_DIR")) old_ = old;
    setenv("RLNAV_MODEL_DIR", dir_.c_str(), 1);
  }
  ~PrivateModels() {
    if (old_) {
      setenv("RLNAV_MODEL_DIR", old_->c_str(), 1);
    } else {
      unsetenv("RLNAV_MODEL_DIR");
    }
    std::filesystem::remove_all(dir_);
  }
  PrivateModels(const PrivateModels&) = delete;
  PrivateModels& operator=(const PrivateModels&) = delete;

 private:
  std::filesystem::path dir_;
  std::optional<std::string> old_;
};

TEST(BuildTest, AFollowerScenarioReadsEachModelOnceAndBuildsOneWorld) {
  const std::filesystem::path dir = test::CaseDirectory("rlnav_builders_");
  std::filesystem::copy_file(ModelDirectory() / "encoder.rlnn", dir / "enc.rlnn");
  std::filesystem::copy_file(ModelDirectory() / "leader_sac.policy", dir / "leader.policy");
  Write(dir / "f.yaml",
        "env: follower\nencoder: {kind: lstm, model: enc.rlnn}\n"
        "leader_policy: {kind: model, model: leader.policy}\n");
  OpenCounter counter;
  counter.Watch(dir / "enc.rlnn");
  counter.Watch(dir / "leader.policy");
  counter.Watch(dir / "f.yaml");

  const Scenario s = LoadScenario(dir / "f.yaml");
  // Loading reads the scenario and finds the models, but reads neither.
  EXPECT_EQ(counter.Take(),
            (std::map<std::string, int>{{"enc.rlnn", 0}, {"f.yaml", 1}, {"leader.policy", 0}}));
  const long worlds = World::constructed_count();
  BuiltScenario built = Build(s);
  ASSERT_NE(built.env, nullptr);
  ASSERT_NE(built.env->single_agent(), nullptr);
  const std::unique_ptr<Env> env = built.TakeSingleAgentEnv();
  // Before Build, MakeEnv read the encoder twice and the policy four times and built three
  // worlds (a leader env and a follower env to validate, then the follower env returned).
  EXPECT_EQ(counter.Take(),
            (std::map<std::string, int>{{"enc.rlnn", 1}, {"f.yaml", 0}, {"leader.policy", 1}}));
  EXPECT_EQ(World::constructed_count() - worlds, 1);
  EXPECT_EQ(built.encoder->latent_dim(), 16);
  EXPECT_EQ(env->observation_space().size(), 10 + 16);

  // A copy of the env is one more world and reads no file: the leader network is copied.
  const std::unique_ptr<Env> clone = env->Clone();
  EXPECT_EQ(World::constructed_count() - worlds, 2);
  EXPECT_EQ(counter.Take()["leader.policy"], 0);
  // ... and drives its leader exactly as the original does.
  const auto leader = [](const Env& env) { return env.world()->robot_state(0); };
  env->Reset(3);
  clone->Reset(3);
  const RobotState start = leader(*env);
  for (int i = 0; i < 30; ++i) {
    env->Step(Eigen::Vector2d(0.3, -0.1));
    clone->Step(Eigen::Vector2d(0.3, -0.1));
  }
  const RobotState a = leader(*env);
  const RobotState b = leader(*clone);
  EXPECT_GT(std::hypot(a.x - start.x, a.y - start.y), 0.1);  // the trained leader drove
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.theta, b.theta);
}

TEST(BuildTest, AFormationScenarioBuildsOneWorldAndReadsEachModelOnce) {
  const PrivateModels models({"encoder.rlnn", "leader_sac.policy"});
  OpenCounter counter;
  counter.Watch(ModelDirectory() / "encoder.rlnn");
  counter.Watch(ModelDirectory() / "leader_sac.policy");
  const Scenario s = BuiltinScenario("triangle_thesis");
  counter.Take();
  const long worlds = World::constructed_count();
  BuiltScenario built = Build(s);
  EXPECT_EQ(counter.Take(),
            (std::map<std::string, int>{{"encoder.rlnn", 1}, {"leader_sac.policy", 1}}));
  EXPECT_EQ(World::constructed_count() - worlds, 1);
  ASSERT_NE(built.env, nullptr);
  EXPECT_EQ(built.env->single_agent(), nullptr);
  EXPECT_EQ(built.env->num_agents(), 2);
  // A copy is one more world and reads no file (the leader network is copied).
  const std::unique_ptr<EnvBase> copy = built.env->Clone();
  EXPECT_EQ(World::constructed_count() - worlds, 2);
  EXPECT_EQ(copy->num_agents(), 2);
  ASSERT_TRUE(built.leader_policy);
  EXPECT_NE(built.leader_policy(), nullptr);  // a copy of the loaded network
  EXPECT_EQ(counter.Take()["leader_sac.policy"], 0);
}

// `rlnav train` on a formation trains one follower among partners: a one-agent OneLearnerEnv
// over the formation, its partner policy read once; the other kinds train their own env.
TEST(BuildTest, TheTrainingEnvOfAFormationIsOneLearnerAmongPartners) {
  const PrivateModels models({"encoder.rlnn", "leader_sac.policy", "follower_sac.policy"});
  OpenCounter counter;
  counter.Watch(ModelDirectory() / "encoder.rlnn");
  counter.Watch(ModelDirectory() / "leader_sac.policy");
  counter.Watch(ModelDirectory() / "follower_sac.policy");
  Scenario s = BuiltinScenario("triangle_thesis");
  s.training.partner_policy = ModelDirectory() / "follower_sac.policy";
  counter.Take();
  const long worlds = World::constructed_count();
  const std::unique_ptr<Env> env = BuildTrainingEnv(s);
  EXPECT_EQ(counter.Take(),
            (std::map<std::string, int>{
                {"encoder.rlnn", 1}, {"leader_sac.policy", 1}, {"follower_sac.policy", 1}}));
  EXPECT_EQ(World::constructed_count() - worlds, 1);
  auto* view = dynamic_cast<OneLearnerEnv*>(env.get());
  ASSERT_NE(view, nullptr);
  EXPECT_EQ(env->name(), "formation");
  EXPECT_EQ(env->num_agents(), 1);
  EXPECT_EQ(view->inner().num_agents(), 2);
  EXPECT_EQ(env->observation_space().size(), 26);
  env->Reset(3);
  EXPECT_EQ(view->learner(), 1);
  // The partner (the shipped follower) drives follower 1: it moves while the learner idles.
  const RobotState before = env->world()->robot_state(1);
  for (int k = 0; k < 5; ++k)
    env->Step(Eigen::Vector2d(0.0, 0.0));
  const RobotState after = env->world()->robot_state(1);
  EXPECT_NE(std::hypot(after.x - before.x, after.y - before.y), 0.0);
  EXPECT_EQ(env->world()->robot_state(2).v, 0.0);  // the idle learner, zero force

  // The other kinds: the env Build makes.
  EXPECT_EQ(BuildTrainingEnv(BuiltinScenario("leader_train"))->name(), "leader");
  // A formation without a partner, or with one for another observation, is refused at the key
  // (set in code here, so the message points at the scenario file, not at a line of the key).
  Scenario none = BuiltinScenario("triangle_thesis");
  try {
    BuildTrainingEnv(none);
    FAIL() << "a formation without a partner policy was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("training.partner_policy: expected the policy file that "
                                         "drives the followers not being trained"),
              std::string::npos)
        << e.what();
  }
  none.training.partner_policy = ModelDirectory() / "leader_sac.policy";
  try {
    BuildTrainingEnv(none);
    FAIL() << "a leader policy was accepted as a partner";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("training.partner_policy: expected a policy for the "
                                         "26-value follower observation (Eq. 3.6 with this "
                                         "encoder), got one for 22"),
              std::string::npos)
        << e.what();
  }
}

TEST(BuildTest, ErrorsOnlyBuildingShowsAreReportedAtTheKey) {
  const std::filesystem::path dir = test::CaseDirectory("rlnav_builders_");
  Write(dir / "base.yaml",
        "env: follower\n"
        "leader_policy:\n"
        "  kind: model\n"
        "  model: navigation_sac.policy\n");
  Write(dir / "derived.yaml", "base: base.yaml\nevaluation: {episodes: 2}\n");
  const Scenario s = LoadScenario(dir / "derived.yaml");  // loads: the file exists
  try {
    Build(s);
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("base.yaml:4:10: leader_policy.model: expected a policy "
                                         "for the 21-value leader observation"),
              std::string::npos)
        << e.what();
  }
  // A scenario made in code has no file: the message names the key alone.
  Scenario code;
  code.name = "code";
  code.config = FollowerConfig{};
  code.leader_policy.kind = LeaderPolicySpec::Kind::kModel;
  code.leader_policy.model = ModelDirectory() / "navigation_sac.policy";
  try {
    Build(code);
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    FAIL() << "not from a file: " << e.what();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).find("leader_policy.model: expected a policy for the 21-value"),
              0u)
        << e.what();
  }
}

// Issue 29: a name that is not UTF-8 (a file's stem, or set in code; a YAML file's own is refused
// as it is read) was written raw into metrics.md.
TEST(ValidateTest, TheNameAndDescriptionAreUtf8Text) {
  Scenario s;
  s.name = "caf\xc3\xa9";
  s.config = NavigationConfig{};
  EXPECT_NO_THROW(Validate(s));
  s.name = "bad\xff";
  EXPECT_EQ(test::ErrorOf<std::invalid_argument>([&] { Validate(s); }),
            "name: expected UTF-8 text, got 'bad\\xff'");
  s.name = "good";
  s.description = std::string("nul \0 and \xc3", 11);
  EXPECT_EQ(test::ErrorOf<std::invalid_argument>([&] { Validate(s); }),
            "description: expected UTF-8 text, got 'nul \\x00 and \\xc3'");
}

// Validate checks what it can without building: the nearest-rows encoder against the sensor.
TEST(ValidateTest, TheNearestRowsEncoderIsCheckedAgainstTheSensorWithoutBuilding) {
  Scenario s;
  s.name = "v";
  s.config = LeaderConfig{};
  const int max_rows = s.world().sensor.max_rows;
  s.encoder.rows = max_rows;
  EXPECT_NO_THROW(Validate(s));
  const auto message = [&] {
    try {
      Validate(s);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(valid)");
  };
  s.encoder.rows = max_rows + 1;
  EXPECT_EQ(message(), "encoder.rows: expected 1 <= rows <= input_rows (world.sensor.max_rows = " +
                           std::to_string(max_rows) + "), got " + std::to_string(max_rows + 1));
  s.encoder.rows = 0;
  EXPECT_NE(message().find("encoder.rows: expected 1 <= rows"), std::string::npos);
  s.encoder.rows = 3;
  s.encoder.scale = 0.0;
  EXPECT_EQ(message(), "encoder.scale: expected a finite value > 0, got 0");
  s.encoder.scale = std::numeric_limits<double>::infinity();
  EXPECT_EQ(message(), "encoder.scale: expected a finite value > 0, got inf");
  // An LSTM encoder's rows are its model's, checked when it is loaded (Build); navigation has none.
  s.encoder.kind = EncoderSpec::Kind::kLstm;
  EXPECT_NO_THROW(Validate(s));
  s.encoder.kind = EncoderSpec::Kind::kNearestRows;
  s.config = NavigationConfig{};
  EXPECT_NO_THROW(Validate(s));
}

// --- start poses and model paths ---

TEST(CheckStartPoseTest, RefusesPosesOutsideTheWorkspaceOrOnAnObstacleNamingWhich) {
  WorldConfig world;
  world.workspace.half_extent = {5.0, 4.0};
  ObstacleConfig disc;
  disc.center = {2.0, 0.0};
  disc.radius = 0.5;
  ObstacleConfig box;
  box.shape = ObstacleShape::kBox;
  box.center = {-2.0, 1.0};
  box.size = {2.0, 0.4};
  box.yaw = std::numbers::pi / 2;  // 0.4 wide along x, 2.0 long along y
  world.obstacles = {disc, box};
  const double r = 0.1;
  EXPECT_NO_THROW(CheckStartPose(world, r, Pose2{0.0, 0.0, 1.0}));
  EXPECT_NO_THROW(CheckStartPose(world, r, Pose2{2.61, 0.0, 0.0}));   // 0.11 m from the disc
  EXPECT_NO_THROW(CheckStartPose(world, r, Pose2{-2.0, 2.11, 0.0}));  // beyond the box's end
  const auto message = [&](const Pose2& p) -> std::string {
    try {
      CheckStartPose(world, r, p);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "(accepted)";
  };
  EXPECT_EQ(message(Pose2{2.59, 0.0, 0.0}),
            "expected a start clear of the obstacles, got [2.59, 0, 0], which overlaps "
            "obstacles[0] at t = 0 (robot radius 0.1 m)");
  // Rotated by 90 degrees the box reaches y = 1 +- 1 at x = -2 +- 0.2: (-2.25, 1.9) is 0.05 m off.
  EXPECT_NE(message(Pose2{-2.25, 1.9, 0.0}).find(", which overlaps obstacles[1] at t = 0"),
            std::string::npos);
  EXPECT_EQ(message(Pose2{-2.35, 1.9, 0.0}), "(accepted)");  // 0.15 m off
  EXPECT_EQ(message(Pose2{5.0, 0.0, 0.0}),
            "expected a finite pose inside the workspace (|x| < 5, |y| < 4), got [5, 0, 0]");
  EXPECT_NE(message(Pose2{0.0, 0.0, std::nan("")}), "(accepted)");
  EXPECT_NE(message(Pose2{0.0, -4.0, 0.0}), "(accepted)");
}

TEST(ResolveModelPathTest, TheScenariosDirectoryFirstThenTheShippedModels) {
  const std::filesystem::path dir = test::CaseDirectory("rlnav_builders_");
  Write(dir / "encoder.rlnn", "a local file of the shipped model's name");
  std::filesystem::create_directories(dir / "sub");
  Write(dir / "sub" / "own.policy", "x");
  // A local file wins over the shipped one of the same name; a bare name falls back to models/.
  EXPECT_EQ(ResolveModelPath("encoder.rlnn", dir), dir / "encoder.rlnn");
  EXPECT_EQ(ResolveModelPath("leader_sac.policy", dir), ModelDirectory() / "leader_sac.policy");
  EXPECT_EQ(ResolveModelPath("sub/../sub/own.policy", dir), dir / "sub" / "own.policy");
  EXPECT_EQ(ResolveModelPath((dir / "sub" / "own.policy").string(), "/nowhere"),
            dir / "sub" / "own.policy");
  // A path with a directory is not looked up among the shipped models.
  try {
    ResolveModelPath("sub/leader_sac.policy", dir);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "no model file 'sub/leader_sac.policy': looked for '" +
                  (dir / "sub" / "leader_sac.policy").string() +
                  "' (relative to the scenario's directory); a path with a directory is not "
                  "looked up among the shipped models");
  }
  try {
    ResolveModelPath("none.policy", "");
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "no model file 'none.policy': looked for 'none.policy' (relative to the scenario's "
              "directory) and '" +
                  (ModelDirectory() / "none.policy").string() + "' (the shipped models)");
  }
  EXPECT_THROW(ResolveModelPath("/nowhere/x.policy", dir), std::invalid_argument);
}

TEST(ResolveModelPathTest, RlnavModelDirOverridesTheShippedDirectory) {
  const std::filesystem::path dir = test::CaseDirectory("rlnav_builders_");
  Write(dir / "leader_sac.policy", "x");
  const std::filesystem::path shipped = ModelDirectory();
  setenv("RLNAV_MODEL_DIR", dir.c_str(), 1);
  const std::filesystem::path overridden = ModelDirectory();
  const std::filesystem::path resolved = ResolveModelPath("leader_sac.policy", "/nowhere");
  unsetenv("RLNAV_MODEL_DIR");
  EXPECT_EQ(overridden, dir);
  EXPECT_EQ(resolved, dir / "leader_sac.policy");
  EXPECT_EQ(ModelDirectory(), shipped);
}

}  // namespace
}  // namespace rlnav
