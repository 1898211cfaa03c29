// What `rlnav run` and `rlnav eval` share (tools/episodes.cpp): policies by name, the best
// shipped policy of an env, the evaluation plan, and the images drawn from records.
#include "episodes.h"

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "scratch_dir.h"

#include "commands.h"
#include "rlnav/agents/agent.h"
#include "rlnav/io/file_io.h"
#include "rlnav/render/image.h"

namespace rlnav::tools {
namespace {

namespace fs = std::filesystem;

int ObservationSize(const char* scenario) {
  return Build(BuiltinScenario(scenario)).TakeEnv()->observation_space().size();
}

std::string UsageMessage(const std::string& name, int observation_dim) {
  try {
    MakeNamedPolicy(name, observation_dim);
  } catch (const UsageError& e) {
    return e.what();
  }
  return "(accepted)";
}

// RLNAV_MODEL_DIR set for the scope of one test.
class ModelDir {
 public:
  explicit ModelDir(const fs::path& dir) { setenv("RLNAV_MODEL_DIR", dir.c_str(), 1); }
  ~ModelDir() { unsetenv("RLNAV_MODEL_DIR"); }
  ModelDir(const ModelDir&) = delete;
  ModelDir& operator=(const ModelDir&) = delete;
};

TEST(MakeNamedPolicyTest, ControllersByNameAndPolicyFilesOfTheRightSize) {
  for (const char* name : {"go-to-goal", "apf", "follow", "random"}) {
    const NamedPolicy p = MakeNamedPolicy(name, 26);
    EXPECT_EQ(p.label, name);
    ASSERT_NE(p.policy, nullptr);
  }
  const int navigation = ObservationSize("navigation");
  const NamedPolicy file = MakeNamedPolicy("navigation_sac.policy", navigation);
  EXPECT_EQ(file.label, "navigation_sac.policy");
  auto* actor = dynamic_cast<agents::ActorPolicy*>(file.policy.get());
  ASSERT_NE(actor, nullptr);
  EXPECT_EQ(actor->network().input_size(), navigation);

  EXPECT_NE(
      UsageMessage("navigation_sac.policy", 26)
          .find("--policy: '" + (ModelDirectory() / "navigation_sac.policy").string() +
                "' takes a " + std::to_string(navigation) + "-value observation, the env gives 26"),
      std::string::npos)
      << UsageMessage("navigation_sac.policy", 26);
  EXPECT_EQ(UsageMessage("nope", 26)
                .find("--policy: 'nope' is neither one of go-to-goal, apf, "
                      "follow, random nor a policy file ("),
            0u)
      << UsageMessage("nope", 26);
  const fs::path dir = test::CaseDirectory("rlnav_episodes_");
  WriteFileAtomically(dir / "text.policy", "not a policy\n");
  EXPECT_NE(UsageMessage((dir / "text.policy").string(), 26).find("' is not a policy file: "),
            std::string::npos);
}

TEST(BestAvailablePolicyTest, TheFirstShippedModelThatFitsElseTheEnvsController) {
  const int follower = ObservationSize("follower_deploy");
  const int navigation = ObservationSize("navigation");
  // The shipped models.
  EXPECT_EQ(BestAvailablePolicy("navigation", navigation).label, "navigation_sac.policy");
  EXPECT_EQ(BestAvailablePolicy("leader", ObservationSize("leader_deploy")).label,
            "leader_sac.policy");
  EXPECT_EQ(BestAvailablePolicy("follower", follower).label, "follower_sac.policy");

  // A model directory of our own: a formation takes formation_<algo> first, then the follower's,
  // skipping files for another observation; with nothing that fits, the env's controller.
  const fs::path dir = test::CaseDirectory("rlnav_episodes_");
  const ModelDir scope(dir);
  EXPECT_EQ(BestAvailablePolicy("formation", follower).label, "follow");
  EXPECT_EQ(BestAvailablePolicy("follower", follower).label, "follow");
  EXPECT_EQ(BestAvailablePolicy("leader", 22).label, "apf");
  EXPECT_EQ(BestAvailablePolicy("navigation", navigation).label, "go-to-goal");
  const fs::path shipped = fs::path(RLNAV_SOURCE_DIR) / "models";
  fs::copy_file(shipped / "follower_sac.policy", dir / "follower_td3.policy");
  EXPECT_EQ(BestAvailablePolicy("formation", follower).label, "follower_td3.policy");
  fs::copy_file(shipped / "navigation_sac.policy", dir / "formation_sac.policy");  // wrong size
  EXPECT_EQ(BestAvailablePolicy("formation", follower).label, "follower_td3.policy");
  fs::copy_file(shipped / "follower_sac.policy", dir / "formation_ddpg.policy");
  EXPECT_EQ(BestAvailablePolicy("formation", follower).label, "formation_ddpg.policy");
  EXPECT_EQ(BestAvailablePolicy("follower", follower).label, "follower_td3.policy");
}

TEST(EvaluationPlanTest, SeedsAndStartsOfTheScenariosEvaluation) {
  Scenario s = BuiltinScenario("navigation");
  s.evaluation.seed = 40;
  s.evaluation.seeds.clear();
  s.evaluation.starts.clear();
  EpisodePlan plan = EvaluationPlan(s, 0);
  ASSERT_EQ(plan.seeds.size(), static_cast<std::size_t>(s.evaluation.episodes));
  for (std::size_t i = 0; i < plan.seeds.size(); ++i) {
    EXPECT_EQ(plan.seeds[i], 40 + i);
    EXPECT_TRUE(plan.starts[i].empty());
  }
  // A given count overrides evaluation.episodes; listed seeds and starts come first.
  s.evaluation.seeds = {7, 3};
  s.evaluation.starts = {Pose2{1.0, 2.0, 0.5}};
  plan = EvaluationPlan(s, 3);
  EXPECT_EQ(plan.seeds, (std::vector<std::uint64_t>{7, 3, 42}));
  ASSERT_EQ(plan.starts.size(), 3u);
  ASSERT_EQ(plan.starts[0].size(), 1u);
  EXPECT_EQ(plan.starts[0][0].x, 1.0);
  EXPECT_EQ(plan.starts[0][0].theta, 0.5);
  EXPECT_TRUE(plan.starts[1].empty());
  EXPECT_TRUE(plan.starts[2].empty());
}

TEST(WriteEpisodeImagesTest, ATrajectoryPlotAndOnePanelPerSeries) {
  std::unique_ptr<EnvBase> env = Build(BuiltinScenario("navigation")).TakeEnv();
  NamedPolicy policy = MakeNamedPolicy("go-to-goal", env->observation_space().size());
  EpisodeRecorder recorder;
  std::vector<EpisodeRecord> records;
  for (std::uint64_t seed : {1u, 2u})
    records.push_back(RunEpisode(*env, *policy.policy, seed, {}, recorder));
  const fs::path dir = test::CaseDirectory("rlnav_episodes_");
  WriteEpisodeImages(records, "two episodes", dir / "t.png", dir / "s.png");
  const render::Image trajectory = render::ReadImage(dir / "t.png");
  EXPECT_EQ(trajectory.width, 1200);
  EXPECT_EQ(trajectory.height, 900);
  const render::Image series = render::ReadImage(dir / "s.png");
  EXPECT_EQ(series.width, 1200);
  EXPECT_EQ(series.height, 5 * 160 + 120);  // x, y, theta, v, omega: taller than the default 900
  EXPECT_THROW(WriteEpisodeImages(records, "x", dir / "missing" / "t.png", dir / "s2.png"),
               std::exception);

  // 90 episodes do not fit a legend beside the plot (rlnav run --episodes 40 of a formation
  // failed with "too small for the legend"): the first kMaxLegendEntries are drawn.
  std::vector<EpisodeRecord> many(90, records[0]);
  ASSERT_NO_THROW(WriteEpisodeImages(many, "many", dir / "t90.png", dir / "s90.png"));
  EXPECT_EQ(render::ReadImage(dir / "t90.png").width, 1200);
  EXPECT_EQ(render::ReadImage(dir / "t90.png").rgb, [&] {
    WriteEpisodeImages(std::span(many).first(kMaxLegendEntries), "many (first 40 of 90 episodes)",
                       dir / "t40.png", dir / "s40.png");
    return render::ReadImage(dir / "t40.png").rgb;
  }());
}

}  // namespace
}  // namespace rlnav::tools
