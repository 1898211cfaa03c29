#include "rlnav/agents/agent.h"

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "error_of.h"
#include "rlnav/agents/factory.h"
#include "rlnav/io/archive.h"
#include "rlnav/nn/serialization.h"
#include "scratch_dir.h"

namespace rlnav::agents {
namespace {

namespace fs = std::filesystem;

std::string ReadAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

class AgentTest : public test::ScratchDirTest {
 protected:
};

// Every shipped policy, loaded and written again by an agent of its algorithm and architecture,
// gives its own bytes: the policy format is what it was when they were trained.
TEST_F(AgentTest, ShippedPoliciesRoundTripToTheSameBytes) {
  int files = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(RLNAV_SOURCE_DIR) / "models")) {
    if (entry.path().extension() != ".policy") continue;
    ++files;
    const ArchiveReader archive = ArchiveReader::Load(entry.path());
    const std::string algorithm = archive.GetString("algorithm");
    std::vector<double> hidden_d(archive.DoubleCount("hidden"));
    archive.GetDoubles("hidden", hidden_d);
    const std::vector<int> hidden(hidden_d.begin(), hidden_d.end());
    AgentConfigs configs;
    configs.ddpg.hidden = configs.td3.hidden = configs.sac.hidden = hidden;
    std::mt19937_64 rng(1);
    const auto agent = MakeAgent(algorithm, static_cast<int>(archive.GetInt("observation_dim")),
                                 static_cast<int>(archive.GetInt("action_dim")), configs, rng);
    const auto policy = LoadPolicy(entry.path());
    const auto source = policy->network().parameters();
    const auto target = agent->actor().parameters();
    ASSERT_EQ(source.size(), target.size()) << entry.path();
    for (std::size_t k = 0; k < source.size(); ++k)
      target[k]->value = source[k]->value;
    agent->SavePolicy(dir_ / "again.policy");
    EXPECT_EQ(ReadAll(dir_ / "again.policy"), ReadAll(entry.path())) << entry.path();
  }
  EXPECT_GE(files, 3);
}

TEST_F(AgentTest, LoadedPolicyActsLikeTheAgentThatSavedIt) {
  for (const char* algorithm : {"ddpg", "td3", "sac"}) {
    AgentConfigs configs;
    configs.ddpg.hidden = configs.td3.hidden = configs.sac.hidden = {6, 5};
    std::mt19937_64 rng(7);
    const auto agent = MakeAgent(algorithm, 3, 2, configs, rng);
    agent->SavePolicy(dir_ / "p.policy");
    const auto policy = LoadPolicy(dir_ / "p.policy");
    std::normal_distribution<double> normal;
    for (int trial = 0; trial < 5; ++trial) {
      Eigen::VectorXd observation(3);
      for (Eigen::Index i = 0; i < 3; ++i)
        observation[i] = 2.0 * normal(rng);
      Eigen::VectorXd a(2);
      Eigen::VectorXd b(2);
      agent->Act(PolicyInput{observation, nullptr}, a);
      policy->Act(PolicyInput{observation, nullptr}, b);
      EXPECT_EQ(a, b) << algorithm;
      EXPECT_LE(a.cwiseAbs().maxCoeff(), 1.0);
    }
    Eigen::VectorXd wrong(4);
    Eigen::VectorXd action(2);
    EXPECT_THROW(policy->Act(PolicyInput{wrong, nullptr}, action), std::invalid_argument);
  }
}

TEST_F(AgentTest, LoadPolicyRejectsOtherFilesNamingThem) {
  ArchiveWriter checkpoint;
  checkpoint.PutString("kind", "rlnav-checkpoint");
  checkpoint.Save(dir_ / "c.rlckpt");
  EXPECT_NE(test::ErrorOf<CheckpointError>([&] {
              LoadPolicy(dir_ / "c.rlckpt");
            }).find("c.rlckpt: not an rlnav policy file"),
            std::string::npos);
  ArchiveWriter unknown;
  unknown.PutString("kind", "rlnav-policy");
  unknown.PutString("algorithm", "ppo");
  unknown.Save(dir_ / "u.policy");
  EXPECT_NE(test::ErrorOf<CheckpointError>([&] {
              LoadPolicy(dir_ / "u.policy");
            }).find("unknown algorithm 'ppo'"),
            std::string::npos);
  EXPECT_THROW(LoadPolicy(dir_ / "missing.policy"), CheckpointError);
}

// A policy whose sizes were corrupted behind a valid checksum (what fuzz/policy_fuzz found: a
// layer's own std::invalid_argument escaped LoadPolicy) is a CheckpointError naming the file and
// the key, before anything is allocated.
TEST_F(AgentTest, APolicyWithCorruptedSizesIsACheckpointErrorNamingTheKey) {
  AgentConfigs configs;
  configs.td3.hidden = {8};
  std::mt19937_64 rng(1);
  const auto agent = MakeAgent("td3", 6, 2, configs, rng);
  const fs::path path = dir_ / "sizes.policy";
  const auto write = [&](std::int64_t observation_dim, const std::vector<double>& hidden) {
    ArchiveWriter out;
    out.PutString("kind", "rlnav-policy");
    out.PutString("algorithm", "td3");
    out.PutInt("observation_dim", observation_dim);
    out.PutInt("action_dim", 2);
    out.PutDoubles("hidden", hidden);
    nn::PutParameters(out, "actor", std::as_const(*agent).actor().parameters());
    out.Save(path);
  };
  const auto message = [&] { return test::ErrorOf<CheckpointError>([&] { LoadPolicy(path); }); };
  write(6, {8});
  EXPECT_EQ(LoadPolicy(path)->network().input_size(), 6);  // the file as SavePolicy writes it
  write(6, {1e300});
  EXPECT_EQ(message(),
            path.string() + ": hidden[0]: expected an integer from 1 to 1048576, got 1e+300");
  write(6, {std::numeric_limits<double>::quiet_NaN()});
  EXPECT_EQ(message(),
            path.string() + ": hidden[0]: expected an integer from 1 to 1048576, got nan");
  write(6, {8.5});
  EXPECT_EQ(message(),
            path.string() + ": hidden[0]: expected an integer from 1 to 1048576, got 8.5");
  write(-3, {8});
  EXPECT_EQ(message(),
            path.string() + ": observation_dim: expected an integer from 1 to 1048576, got -3");
  // Within the bounds but more parameters than the file holds: refused before allocating.
  write(1000000, {1000000});
  EXPECT_NE(message().find(": observation_dim, hidden, action_dim: expected sizes whose "),
            std::string::npos)
      << message();
  // Sizes that fit the file but not the stored parameters: the archive's shape check.
  write(7, {8});
  EXPECT_NE(message().find(path.string()), std::string::npos) << message();
}

}  // namespace
}  // namespace rlnav::agents
