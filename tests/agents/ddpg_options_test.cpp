// The MATLAB-default options of the agents (docs/ddpg_matlab_defaults.md): L2 regularisation,
// per-parameter gradient clipping, Glorot initialisation and MATLAB's decaying Gaussian / Euler
// Ornstein-Uhlenbeck noise for DDPG. Each against a hand computation or the formula, and the
// defaults against the former code paths.
#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "by_hand.h"
#include "configs.h"
#include "rlnav/agents/ddpg.h"
#include "rlnav/agents/noise.h"
#include "rlnav/agents/sac.h"
#include "rlnav/io/archive.h"
#include "rlnav/nn/dense.h"
#include "rlnav/nn/optimizer.h"
#include "rlnav/nn/parameters.h"
#include "rlnav/nn/serialization.h"

namespace rlnav::agents {
namespace {

using testing::DenseAt;
using testing::TinyBatch;
using testing::WithHidden;

// --- nn: the gradient treatments ---

struct Params {
  std::vector<nn::Parameter<double>> storage;
  std::vector<nn::Parameter<double>*> list;
  void Add(std::string name, nn::Matrix<double> value, nn::Matrix<double> grad) {
    storage.push_back({std::move(name), std::move(value), std::move(grad)});
  }
  std::span<nn::Parameter<double>* const> view() {
    list.clear();
    for (auto& p : storage)
      list.push_back(&p);
    return list;
  }
};

nn::Matrix<double> Mat(int rows, int cols, std::initializer_list<double> values) {
  nn::Matrix<double> m(rows, cols);
  int k = 0;
  for (double v : values) {
    m(k / cols, k % cols) = v;
    ++k;
  }
  return m;
}

// Gradients of norms 5 (3-4-0), 13 (5-12) and 0.5: per parameter, threshold 4, the first two are
// cut to norm 4 along their own direction and the third is left alone; the global clip scales all
// three by 4 / sqrt(25 + 169 + 0.25).
TEST(GradientClipTest, PerParameterBoundsEachTensorGlobalBoundsTheTotal) {
  const auto make = [] {
    Params p;
    p.Add("0.dense.weight", Mat(1, 3, {0, 0, 0}), Mat(1, 3, {3, 4, 0}));
    p.Add("0.dense.bias", Mat(2, 1, {0, 0}), Mat(2, 1, {5, -12}));
    p.Add("2.dense.weight", Mat(1, 1, {0}), Mat(1, 1, {-0.5}));
    return p;
  };
  Params per = make();
  EXPECT_DOUBLE_EQ(nn::ClipGradNormPerParameter<double>(per.view(), 4.0), 13.0);
  EXPECT_NEAR(per.storage[0].grad.norm(), 4.0, 1e-12);
  EXPECT_NEAR(per.storage[1].grad.norm(), 4.0, 1e-12);
  EXPECT_DOUBLE_EQ(per.storage[0].grad(0, 0), 3.0 * 4.0 / 5.0);  // direction kept
  EXPECT_DOUBLE_EQ(per.storage[1].grad(1, 0), -12.0 * 4.0 / 13.0);
  EXPECT_EQ(per.storage[2].grad(0, 0), -0.5);  // under the threshold: untouched
  // The global norm after the per-parameter clip is above the threshold: the two methods differ.
  EXPECT_GT(nn::GlobalGradNorm<double>(per.view()), 4.0 * std::sqrt(2.0));

  Params global = make();
  const double total = std::sqrt(25.0 + 169.0 + 0.25);
  EXPECT_DOUBLE_EQ(nn::ClipGradNorm<double>(global.view(), 4.0), total);
  EXPECT_NEAR(nn::GlobalGradNorm<double>(global.view()), 4.0, 1e-12);
  EXPECT_NEAR(global.storage[2].grad(0, 0), -0.5 * 4.0 / total, 1e-15);
  EXPECT_THROW(nn::ClipGradNormPerParameter<double>(global.view(), 0.0), std::invalid_argument);
}

TEST(L2GradientTest, AddsFactorTimesTheWeightsAndSkipsBiasesUnlessAsked) {
  const auto make = [] {
    Params p;
    p.Add("0.dense.weight", Mat(1, 2, {0.5, -2.0}), Mat(1, 2, {0.1, 0.1}));
    p.Add("0.dense.bias", Mat(1, 1, {3.0}), Mat(1, 1, {-0.2}));
    p.Add("1.lstm.bias", Mat(1, 1, {1.0}), Mat(1, 1, {0.0}));
    return p;
  };
  EXPECT_FALSE(nn::IsBias(make().storage[0]));
  EXPECT_TRUE(nn::IsBias(make().storage[1]));
  EXPECT_TRUE(nn::IsBias(make().storage[2]));
  Params weights = make();
  nn::AddL2Gradient<double>(weights.view(), 0.25, /*include_biases=*/false);
  EXPECT_DOUBLE_EQ(weights.storage[0].grad(0, 0), 0.1 + 0.25 * 0.5);
  EXPECT_DOUBLE_EQ(weights.storage[0].grad(0, 1), 0.1 + 0.25 * -2.0);
  EXPECT_EQ(weights.storage[1].grad(0, 0), -0.2);
  EXPECT_EQ(weights.storage[2].grad(0, 0), 0.0);
  Params all = make();
  nn::AddL2Gradient<double>(all.view(), 0.25, /*include_biases=*/true);
  EXPECT_DOUBLE_EQ(all.storage[1].grad(0, 0), -0.2 + 0.25 * 3.0);
  EXPECT_DOUBLE_EQ(all.storage[2].grad(0, 0), 0.25);
  Params none = make();
  nn::AddL2Gradient<double>(none.view(), 0.0, true);
  EXPECT_EQ(none.storage[0].grad, make().storage[0].grad);
  EXPECT_THROW(nn::AddL2Gradient<double>(none.view(), -1e-4, false), std::invalid_argument);
  EXPECT_THROW(nn::AddL2Gradient<double>(none.view(), std::nan(""), false), std::invalid_argument);
}

// One Adam step (Kingma & Ba, step 1) on g + lambda w, by hand: m = (1 - b1) g', v = (1 - b2) g'^2,
// and w' = w - lr (m / (1 - b1)) / (sqrt(v / (1 - b2)) + eps) = w - lr g' / (|g'| + eps). With
// lambda = 0.1 the second weight's gradient changes sign (0.1 - 0.2): it moves up, towards 0.
TEST(L2GradientTest, OneAdamStepOnTheRegularisedGradientMatchesTheHandComputation) {
  Params p;
  p.Add("0.dense.weight", Mat(1, 2, {0.5, -2.0}), Mat(1, 2, {0.1, 0.1}));
  nn::Adam<double> adam(p.view(), {.learning_rate = 0.01, .beta1 = 0.9, .beta2 = 0.999});
  nn::AddL2Gradient<double>(p.view(), 0.1, false);
  adam.Step();
  const double g[2] = {0.1 + 0.1 * 0.5, 0.1 + 0.1 * -2.0};  // 0.15, -0.1
  const double w[2] = {0.5, -2.0};
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(adam.first_moments()[0](0, k), 0.1 * g[k], 1e-15);
    EXPECT_NEAR(adam.second_moments()[0](0, k), 0.001 * g[k] * g[k], 1e-15);
    EXPECT_NEAR(p.storage[0].value(0, k), w[k] - 0.01 * g[k] / (std::abs(g[k]) + 1e-8), 1e-12);
  }
  EXPECT_GT(p.storage[0].value(0, 1), -2.0);  // without L2 it would have gone to -2.01
}

// --- the agents: the options reach the networks' optimisers ---

// The Adam first moments m_k of `prefix` after one step: (1 - beta1) times the gradient the step
// used, i.e. after L2 and clipping.
std::vector<nn::Matrix<float>> FirstMoments(const Agent& agent, const std::string& prefix,
                                            std::size_t count) {
  ArchiveWriter out;
  agent.Save(out);
  const ArchiveReader in = ArchiveReader::Parse(out.Bytes(), "test");
  std::vector<nn::Matrix<float>> m(count);
  for (std::size_t k = 0; k < count; ++k)
    nn::GetMatrix(in, prefix + "/m" + std::to_string(k), m[k]);
  return m;
}

// Same seed, same networks, same batch: the critic's loss gradient g is the same in both agents,
// so m(lambda) - m(0) = 0.1 lambda w for the weights and 0 for the biases.
TEST(DdpgOptionsTest, L2AddsLambdaTimesTheCriticWeightsToItsGradient) {
  DdpgConfig plain = WithHidden<DdpgConfig>({4});
  plain.gradient_threshold = 1e9;  // no clipping, so that the two gradients differ by lambda w only
  DdpgConfig l2 = plain;
  l2.l2_regularization = 0.05;
  std::mt19937_64 rng_a(7), rng_b(7);
  DdpgAgent a(1, 1, plain, rng_a);
  DdpgAgent b(1, 1, l2, rng_b);
  std::vector<nn::Matrix<float>> w0;
  for (const nn::Parameter<float>* p : b.critic(0).parameters())
    w0.push_back(p->value);
  a.Update(TinyBatch(), rng_a);
  b.Update(TinyBatch(), rng_b);
  const auto ma = FirstMoments(a, "agent/critic_adam0", w0.size());
  const auto mb = FirstMoments(b, "agent/critic_adam0", w0.size());
  ASSERT_EQ(w0.size(), 4u);  // weight, bias, weight, bias
  for (std::size_t k = 0; k < w0.size(); ++k) {
    SCOPED_TRACE(b.critic(0).parameters()[k]->name);
    if (k % 2 == 1) {
      EXPECT_EQ(ma[k], mb[k]);  // biases: not regularised
    } else {
      const nn::Matrix<float> expected = 0.1f * 0.05f * w0[k];
      // Float rounding of 0.1 (g + lambda w) and 0.1 g: a few ulps of |0.1 g|.
      EXPECT_LT((mb[k] - ma[k] - expected).cwiseAbs().maxCoeff(),
                1e-7f + 1e-6f * ma[k].cwiseAbs().maxCoeff());
      EXPECT_GT(expected.cwiseAbs().maxCoeff(), 1e-4f);  // the term is visible
    }
  }
}

TEST(DdpgOptionsTest, L2OfTheBiasesAndOfTheActor) {
  DdpgConfig config = WithHidden<DdpgConfig>({});
  config.gradient_threshold = 1e9;
  config.l2_regularization = 1e3;  // dominates every loss gradient here
  config.l2_biases = true;
  std::mt19937_64 rng(8);
  DdpgAgent agent(1, 1, config, rng);
  // lambda times each value (>= 250) outweighs the loss gradients (of order 1).
  DenseAt(agent.critic(0), 0).weight() << 0.6f, -0.4f;
  DenseAt(agent.critic(0), 0).bias()(0, 0) = 0.5f;
  DenseAt(agent.actor(), 0).weight()(0, 0) = 0.7f;
  DenseAt(agent.actor(), 0).bias()(0, 0) = -0.25f;
  const nn::Matrix<float> critic_w = DenseAt(agent.critic(0), 0).weight();
  const nn::Matrix<float> actor_w = DenseAt(agent.actor(), 0).weight();
  agent.Update(TinyBatch(), rng);
  // Adam's first step moves each value by lr * sign(gradient): here towards 0 for every one.
  const nn::Dense<float>& critic = DenseAt(agent.critic(0), 0);
  for (int j = 0; j < critic_w.cols(); ++j) {
    EXPECT_NEAR(std::abs(critic.weight()(0, j)), std::abs(critic_w(0, j)) - 1e-3f, 1e-6f);
  }
  EXPECT_NEAR(critic.bias()(0, 0), 0.5f - 1e-3f, 1e-6f);
  const nn::Dense<float>& actor = DenseAt(agent.actor(), 0);
  EXPECT_NEAR(actor.weight()(0, 0), actor_w(0, 0) - 1e-4f, 2e-7f);
  EXPECT_NEAR(actor.bias()(0, 0), -0.25f + 1e-4f, 2e-7f);
}

TEST(DdpgOptionsTest, PerParameterClippingBoundsEveryCriticTensor) {
  DdpgConfig config = WithHidden<DdpgConfig>({8});
  config.gradient_threshold = 1e-4;  // below every tensor's gradient norm here
  DdpgConfig global = config;
  config.gradient_threshold_per_parameter = true;
  std::mt19937_64 rng_a(9), rng_b(9);
  DdpgAgent per(1, 1, config, rng_a);
  DdpgAgent all(1, 1, global, rng_b);
  per.Update(TinyBatch(), rng_a);
  all.Update(TinyBatch(), rng_b);
  const auto mp = FirstMoments(per, "agent/critic_adam0", 4);
  const auto mg = FirstMoments(all, "agent/critic_adam0", 4);
  double total = 0.0, smallest = 1.0;
  for (std::size_t k = 0; k < 4; ++k) {
    // m = 0.1 g: each clipped tensor has norm 0.1 * threshold.
    EXPECT_NEAR(mp[k].norm(), 1e-5, 1e-9) << k;
    total += mg[k].squaredNorm();
    smallest = std::min(smallest, static_cast<double>(mg[k].norm()));
  }
  EXPECT_NEAR(std::sqrt(total), 1e-5, 1e-9);  // global: the whole network has norm 0.1 * threshold
  EXPECT_LT(smallest, 0.9e-5);                // and its tensors share it unevenly
}

TEST(DdpgOptionsTest, GlorotInitKeepsTheLayersAndTheDrawsAndNarrowsTheReluLayers) {
  DdpgConfig he = WithHidden<DdpgConfig>({128, 128});
  DdpgConfig glorot = he;
  glorot.glorot_init = true;
  std::mt19937_64 rng_a(10), rng_b(10);
  DdpgAgent a(3, 2, he, rng_a);
  DdpgAgent b(3, 2, glorot, rng_b);
  EXPECT_EQ(rng_a(), rng_b());  // as many draws
  ASSERT_EQ(a.critic(0).parameters().size(), b.critic(0).parameters().size());
  for (std::size_t k = 0; k < a.critic(0).parameters().size(); ++k) {
    EXPECT_EQ(a.critic(0).parameters()[k]->name, b.critic(0).parameters()[k]->name);
  }
  // Critic layer 0 is 128 x 5: He limit sqrt(6 / 5) = 1.10, Glorot sqrt(6 / 133) = 0.212.
  const float he_max = DenseAt(a.critic(0), 0).weight().cwiseAbs().maxCoeff();
  const float glorot_max = DenseAt(b.critic(0), 0).weight().cwiseAbs().maxCoeff();
  EXPECT_GT(he_max, 0.9f);
  EXPECT_LT(glorot_max, 0.2125f);
  EXPECT_GT(glorot_max, 0.2f);
  // The output layer is Glorot in both (MakeMlp's choice): the same values.
  EXPECT_EQ(DenseAt(a.critic(0), 4).weight(), DenseAt(b.critic(0), 4).weight());
  EXPECT_TRUE(DenseAt(b.critic(0), 0).bias().isZero());
}

// --- MATLAB's noise models ---

TEST(MatlabNoiseTest, GaussianStdDecaysAfterEverySampleDownToItsMinimum) {
  MatlabActionNoise noise({.std = 0.3, .std_decay_rate = 0.01, .std_min = 0.2}, 2);
  std::mt19937_64 rng(11), mirror(11);
  Eigen::VectorXd x(2), expected(2);
  double s = 0.3;
  for (int k = 0; k < 60; ++k) {
    EXPECT_DOUBLE_EQ(noise.std(), s) << k;
    noise.Sample(rng, x);
    GaussianNoise{s}.Sample(mirror, expected);  // x = s N with the std before the decay
    EXPECT_EQ(x, expected) << k;
    s = std::max(s * (1.0 - 0.01), 0.2);
  }
  EXPECT_DOUBLE_EQ(noise.std(), 0.2);  // 0.3 * 0.99^41 < 0.2: at the floor
  noise.Reset();
  EXPECT_DOUBLE_EQ(noise.std(), 0.2);  // an episode start keeps the decayed std
}

TEST(MatlabNoiseTest, OrnsteinUhlenbeckFollowsMatlabsEulerRecursion) {
  const MatlabActionNoiseConfig config{.ornstein_uhlenbeck = true,
                                       .std = 0.3,
                                       .std_decay_rate = 1e-3,
                                       .mean_attraction = 0.15,
                                       .sample_time = 0.1};
  MatlabActionNoise noise(config, 1);
  std::mt19937_64 rng(12), mirror(12);
  Eigen::VectorXd x(1);
  double expected = 0.0, s = 0.3;
  for (int k = 0; k < 50; ++k) {
    noise.Sample(rng, x);
    std::normal_distribution<double> normal(0.0, 1.0);
    // x(k) = x(k-1) + MeanAttractionConstant (Mean - x(k-1)) Ts + s randn sqrt(Ts), Mean 0.
    expected = expected + 0.15 * (0.0 - expected) * 0.1 + s * normal(mirror) * std::sqrt(0.1);
    s *= 1.0 - 1e-3;
    EXPECT_NEAR(x[0], expected, 1e-12) << k;
  }
  EXPECT_NEAR(noise.std(), 0.3 * std::pow(1.0 - 1e-3, 50), 1e-14);
  noise.Reset();
  EXPECT_EQ(noise.value()[0], 0.0);
}

// With MATLAB's defaults (s 0.3, theta 0.15) at Ts = 0.1 s the Euler process settles at variance
// s^2 Ts / (1 - (1 - theta Ts)^2) = 0.302 (std 0.55), 0.75 % above the continuous s^2 / 2 theta.
TEST(MatlabNoiseTest, OrnsteinUhlenbeckStationaryVarianceIsTheEulerOne) {
  MatlabActionNoise noise({.ornstein_uhlenbeck = true, .std = 0.3}, 1);
  std::mt19937_64 rng(13);
  Eigen::VectorXd x(1);
  const int paths = 4000;
  double sum2 = 0.0;
  for (int p = 0; p < paths; ++p) {
    noise.Reset();
    for (int k = 0; k < 700; ++k)  // 10 time constants of 1 / (theta Ts) = 67 steps
      noise.Sample(rng, x);
    sum2 += x[0] * x[0];
  }
  const double expected = 0.09 * 0.1 / (1.0 - 0.985 * 0.985);
  EXPECT_NEAR(sum2 / paths, expected, expected * 0.08);  // relative sd sqrt(2 / 4000) = 2.2 %
}

TEST(MatlabNoiseTest, RejectsBadParameters) {
  EXPECT_THROW(MatlabActionNoise({.std = 0.1, .std_min = 0.2}, 1), std::invalid_argument);
  EXPECT_THROW(MatlabActionNoise({.std_decay_rate = 1.0}, 1), std::invalid_argument);
  EXPECT_THROW(MatlabActionNoise({.ornstein_uhlenbeck = true, .mean_attraction = 25.0}, 1),
               std::invalid_argument);  // theta Ts = 2.5: unstable
  EXPECT_THROW(MatlabActionNoise({}, 0), std::invalid_argument);
}

// --- DDPG with MATLAB's noise ---

TEST(DdpgOptionsTest, DefaultNoiseIsTheFormerGaussianDrawForDraw) {
  DdpgConfig config = WithHidden<DdpgConfig>({});
  config.exploration_std_min = 0.05;  // no decay: still the plain Gaussian path
  std::mt19937_64 init(14);
  DdpgAgent agent(1, 2, config, init);
  DenseAt(agent.actor(), 0).weight().setZero();  // mu(s) = 0
  std::mt19937_64 rng(15), mirror(15);
  Eigen::VectorXd obs = Eigen::VectorXd::Zero(1), action(2), expected(2);
  for (int k = 0; k < 20; ++k) {
    agent.Explore(obs, rng, action);
    GaussianNoise{0.1}.Sample(mirror, expected);
    EXPECT_EQ(action, expected.cwiseMax(-1.0).cwiseMin(1.0)) << k;
  }
  ArchiveWriter out;
  agent.Save(out);
  // Checkpoints keep their former entries.
  EXPECT_FALSE(ArchiveReader::Parse(out.Bytes(), "t").Has("agent/exploration_std"));
}

TEST(DdpgOptionsTest, OrnsteinUhlenbeckExplorationDecaysAndSurvivesACheckpoint) {
  DdpgConfig config = WithHidden<DdpgConfig>({});
  config.exploration_ou = true;
  config.exploration_std = 0.3;
  config.exploration_std_decay_rate = 1e-2;
  config.exploration_std_min = 0.1;
  std::mt19937_64 init(16);
  DdpgAgent agent(1, 1, config, init);
  DenseAt(agent.actor(), 0).weight().setZero();
  MatlabActionNoise reference({.ornstein_uhlenbeck = true,
                               .std = 0.3,
                               .std_decay_rate = 1e-2,
                               .std_min = 0.1,
                               .mean_attraction = 0.15,
                               .sample_time = 0.1},
                              1);
  std::mt19937_64 rng(17), mirror(17);
  Eigen::VectorXd obs = Eigen::VectorXd::Zero(1), action(1), expected(1);
  for (int k = 0; k < 30; ++k) {
    agent.Explore(obs, rng, action);
    reference.Sample(mirror, expected);
    EXPECT_EQ(action[0], std::clamp(expected[0], -1.0, 1.0)) << k;
  }
  agent.ResetExploration();  // a new episode: OU value 0, the decayed std kept
  reference.Reset();
  agent.Explore(obs, rng, action);
  reference.Sample(mirror, expected);
  EXPECT_EQ(action[0], std::clamp(expected[0], -1.0, 1.0));

  ArchiveWriter out;
  agent.Save(out);
  const ArchiveReader in = ArchiveReader::Parse(out.Bytes(), "t");
  EXPECT_DOUBLE_EQ(in.GetDouble("agent/exploration_std"), reference.std());
  std::mt19937_64 other_init(18);
  DdpgAgent restored(1, 1, config, other_init);
  restored.Load(in);
  std::mt19937_64 rng_copy = rng;
  Eigen::VectorXd again(1);
  agent.Explore(obs, rng, action);
  restored.Explore(obs, rng_copy, again);
  EXPECT_EQ(action, again);
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(DdpgOptionsTest, BadValuesNameTheScenarioKey) {
  const auto ddpg = [](auto change) {
    return ErrorOf([&] {
      DdpgConfig c = WithHidden<DdpgConfig>({});
      change(c);
      std::mt19937_64 rng(1);
      DdpgAgent agent(1, 1, c, rng);
    });
  };
  EXPECT_EQ(ddpg([](DdpgConfig& c) { c.l2_regularization = -1.0; }),
            "agent.ddpg.l2_regularization: expected a finite value >= 0, got -1");
  EXPECT_EQ(
      ddpg([](DdpgConfig& c) { c.exploration_std_min = 0.2; }),
      "agent.ddpg.exploration_std_min: expected 0 <= value <= 0.1 (exploration_std), got 0.2");
  EXPECT_EQ(ddpg([](DdpgConfig& c) { c.exploration_std_decay_rate = 1.5; }),
            "agent.ddpg.exploration_std_decay_rate: expected 0 <= value < 1, got 1.5");
  EXPECT_EQ(ddpg([](DdpgConfig& c) {
              c.exploration_ou = true;
              c.ou_mean_attraction = 30.0;
            }),
            "agent.ddpg.ou_mean_attraction: expected 0 < ou_mean_attraction * ou_sample_time "
            "(0.1 s) < 2, got 30");
  EXPECT_EQ(ddpg([](DdpgConfig& c) { c.ou_mean_attraction = 30.0; }), "(no error)");  // unused
  EXPECT_EQ(ErrorOf([] {
              Td3Config c = WithHidden<Td3Config>({});
              c.l2_regularization = -2.0;
              std::mt19937_64 rng(1);
              Td3Agent agent(1, 1, c, rng);
            }),
            "agent.td3.l2_regularization: expected a finite value >= 0, got -2");
  EXPECT_EQ(ErrorOf([] {
              SacConfig c = WithHidden<SacConfig>({});
              c.l2_regularization = std::nan("");
              std::mt19937_64 rng(1);
              SacAgent agent(1, 1, c, rng);
            }),
            "agent.sac.l2_regularization: expected a finite value >= 0, got nan");
}

}  // namespace
}  // namespace rlnav::agents
