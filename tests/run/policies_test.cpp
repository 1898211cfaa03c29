// Policies by name (run/src/policies.cpp): controllers, policy files and shipped models, the best
// shipped policy of an env, one policy per agent, and the follower shield around them.
#include "rlnav/run/policies.h"

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "scratch_dir.h"

#include "rlnav/agents/agent.h"
#include "rlnav/io/file_io.h"

namespace rlnav {
namespace {

namespace fs = std::filesystem;

int ObservationSize(const char* scenario) {
  return Build(BuiltinScenario(scenario)).TakeEnv()->observation_space().size();
}

std::string Message(const std::string& name, int observation_dim) {
  try {
    MakeNamedPolicy(name, observation_dim);
  } catch (const std::invalid_argument& e) {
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
  for (const char* name : {"go-to-goal", "apf", "dwa", "follow", "random"}) {
    EXPECT_TRUE(IsControllerName(name));
    const NamedPolicy p = MakeNamedPolicy(name, 26);
    EXPECT_EQ(p.label, name);
    ASSERT_NE(p.policy, nullptr);
  }
  EXPECT_FALSE(IsControllerName("default"));
  const int navigation = ObservationSize("navigation");
  const NamedPolicy file = MakeNamedPolicy("navigation_sac.policy", navigation);
  EXPECT_EQ(file.label, "navigation_sac.policy");
  auto* actor = dynamic_cast<agents::ActorPolicy*>(file.policy.get());
  ASSERT_NE(actor, nullptr);
  EXPECT_EQ(actor->network().input_size(), navigation);

  EXPECT_EQ(Message("navigation_sac.policy", 26), "--policy: 'navigation_sac.policy' takes a " +
                                                      std::to_string(navigation) +
                                                      "-value observation, the env gives 26");
  EXPECT_EQ(Message("nope", 26)
                .find("--policy: 'nope' is neither one of go-to-goal, apf, dwa, "
                      "follow, random nor a policy file ("),
            0u)
      << Message("nope", 26);
  const fs::path dir = test::CaseDirectory("rlnav_policies_");
  WriteFileAtomically(dir / "text.policy", "not a policy\n");
  EXPECT_NE(Message((dir / "text.policy").string(), 26).find("' is not a policy file: "),
            std::string::npos);
  // Not a regular file: refused before reading (a device would be read without end).
  EXPECT_NE(Message("/dev/zero", 26).find("no model file '/dev/zero': not a regular file"),
            std::string::npos)
      << Message("/dev/zero", 26);
}

TEST(PolicySourceTest, ControllersTravelByNameAndFilesAsTheirBytes) {
  const PolicySource controller = ResolvePolicySource("apf");
  EXPECT_EQ(controller.name, "apf");
  EXPECT_FALSE(controller.bytes.has_value());
  const PolicySource file = ResolvePolicySource("navigation_sac.policy");
  ASSERT_TRUE(file.bytes.has_value());
  EXPECT_EQ(*file.bytes, ReadTextFile(ModelDirectory() / "navigation_sac.policy"));
  // The bytes make the policy without the file: a copy of the source on another machine.
  const PolicySource moved{"elsewhere/navigation_sac.policy", file.bytes};
  const int navigation = ObservationSize("navigation");
  NamedPolicy a = MakeNamedPolicy(moved, navigation);
  NamedPolicy b = MakeNamedPolicy("navigation_sac.policy", navigation);
  EXPECT_EQ(a.label, "elsewhere/navigation_sac.policy");
  const Eigen::VectorXd obs = Eigen::VectorXd::LinSpaced(navigation, -0.5, 0.7);
  Eigen::VectorXd x(2), y(2);
  a.policy->Act(PolicyInput{obs, nullptr}, x);
  b.policy->Act(PolicyInput{obs, nullptr}, y);
  EXPECT_EQ(x, y);
  EXPECT_NE(x, Eigen::VectorXd::Zero(2));
  try {
    ResolvePolicySource("ghost", "policy");
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).find("policy: 'ghost' is neither one of "), 0u) << e.what();
  }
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
  const fs::path dir = test::CaseDirectory("rlnav_policies_");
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

std::vector<std::string> Labels(const std::vector<NamedPolicy>& policies) {
  std::vector<std::string> labels;
  for (const NamedPolicy& p : policies)
    labels.push_back(p.label);
  return labels;
}

TEST(AgentPoliciesTest, NoneOneOrOnePerAgentWithDefaultsByName) {
  const std::unique_ptr<EnvBase> triangle =
      Build(BuiltinScenario("triangle_leader_agent")).TakeEnv();
  ASSERT_EQ(triangle->num_agents(), 3);
  const std::vector<NamedPolicy> defaults = AgentPolicies(*triangle, {});
  // A formation's followers take the shipped formation follower first.
  EXPECT_EQ(Labels(defaults), (std::vector<std::string>{"leader_sac.policy", "formation_sac.policy",
                                                        "formation_sac.policy"}));
  EXPECT_NE(defaults[1].policy.get(), defaults[2].policy.get());  // an instance each
  const std::vector<PolicySource> mixed = {{"default", {}}, {"follow", {}}, {"default", {}}};
  EXPECT_EQ(Labels(AgentPolicies(*triangle, mixed)),
            (std::vector<std::string>{"leader_sac.policy", "follow", "formation_sac.policy"}));
  const std::vector<PolicySource> one = {{"follow", {}}};
  try {
    AgentPolicies(*triangle, one);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).find("--policy: the agents observe different sizes (leader 22, "
                                         "follower_1 26, follower_2 26)"),
              0u)
        << e.what();
  }
  const std::vector<PolicySource> two = {{"follow", {}}, {"follow", {}}};
  EXPECT_THROW(AgentPolicies(*triangle, two), std::invalid_argument);
}

TEST(ApplyFollowerShieldTest, OnlyTheFollowersAndOnlyWhereTheScenarioSaysSo) {
  Scenario scenario = BuiltinScenario("follower_deploy");
  ASSERT_TRUE(scenario.follower_shield.enabled);
  const std::unique_ptr<EnvBase> env = Build(scenario).TakeEnv();
  std::vector<NamedPolicy> policies = AgentPolicies(*env, {});
  const Policy* inner = policies[0].policy.get();
  const auto shields = ApplyFollowerShield(scenario, *env, &policies);
  ASSERT_EQ(shields.size(), 1u);
  EXPECT_EQ(policies[0].label, "follower_sac.policy + shield");
  EXPECT_NE(policies[0].policy.get(), inner);
  EXPECT_EQ(static_cast<const Policy*>(shields[0]), policies[0].policy.get());

  scenario.follower_shield.enabled = false;
  std::vector<NamedPolicy> alone = AgentPolicies(*env, {});
  EXPECT_TRUE(ApplyFollowerShield(scenario, *env, &alone).empty());
  EXPECT_EQ(alone[0].label, "follower_sac.policy");
}

}  // namespace
}  // namespace rlnav
