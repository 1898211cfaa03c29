#include "rlnav/agents/factory.h"

#include <random>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace rlnav::agents {
namespace {

// Output sizes of the actor's dense layers, input to output.
std::vector<int> DenseSizes(const nn::Sequential<float>& net) {
  std::vector<int> sizes;
  for (nn::Index i = 0; i < net.size(); ++i) {
    if (net.layer(i).kind() == "dense")
      sizes.push_back(static_cast<int>(net.layer(i).output_size()));
  }
  return sizes;
}

TEST(FactoryTest, MakesTheNamedAlgorithmWithItsOwnConfig) {
  AgentConfigs configs;
  configs.ddpg.hidden = {3};
  configs.td3.hidden = {4, 4};
  configs.sac.hidden = {5};
  configs.sac.gamma = 0.9;
  std::mt19937_64 rng(1);
  const auto ddpg = MakeAgent("ddpg", 6, 2, configs, rng);
  const auto td3 = MakeAgent("td3", 6, 2, configs, rng);
  const auto sac = MakeAgent("sac", 6, 2, configs, rng);
  EXPECT_EQ(ddpg->algorithm(), "ddpg");
  EXPECT_EQ(td3->algorithm(), "td3");
  EXPECT_EQ(sac->algorithm(), "sac");
  EXPECT_EQ(DenseSizes(ddpg->actor()), (std::vector<int>{3, 2}));
  EXPECT_EQ(DenseSizes(td3->actor()), (std::vector<int>{4, 4, 2}));
  EXPECT_EQ(DenseSizes(sac->actor()), (std::vector<int>{5, 4}));  // mean and log std
  EXPECT_EQ(sac->discount(), 0.9);
  EXPECT_EQ(ddpg->discount(), 0.99);
  EXPECT_EQ(ddpg->observation_dim(), 6);
  EXPECT_EQ(sac->action_dim(), 2);
}

TEST(FactoryTest, SameSeedSameNetworks) {
  AgentConfigs configs;
  std::mt19937_64 a(3);
  std::mt19937_64 b(3);
  const auto first = MakeAgent("td3", 4, 2, configs, a);
  const auto second = MakeAgent("td3", 4, 2, configs, b);
  for (std::size_t k = 0; k < first->actor().parameters().size(); ++k) {
    EXPECT_EQ(first->actor().parameters()[k]->value, second->actor().parameters()[k]->value);
  }
}

TEST(FactoryTest, UnknownAlgorithmNamesTheChoices) {
  std::mt19937_64 rng(1);
  try {
    MakeAgent("ppo", 4, 2, AgentConfigs{}, rng);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "unknown algorithm 'ppo' (expected sac, td3 or ddpg)");
  }
}

}  // namespace
}  // namespace rlnav::agents
