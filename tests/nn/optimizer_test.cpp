#include "rlnav/nn/optimizer.h"

#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace rlnav::nn {
namespace {

TEST(AdamTest, TwoStepsMatchHandComputedValuesWithBiasCorrection) {
  Parameter<double> p{"w", Matrix<double>(2, 1), Matrix<double>(2, 1)};
  p.value << 1.0, -1.0;
  std::vector<Parameter<double>*> params = {&p};
  Adam<double> adam(params, {.learning_rate = 0.1, .beta1 = 0.9, .beta2 = 0.999, .epsilon = 1e-8});

  // Step 1, g = (0.5, -2): m = (0.05, -0.2), v = (0.00025, 0.004); m̂ = g, v̂ = g², so the step is
  // lr * sign(g) up to ε.
  p.grad << 0.5, -2.0;
  adam.Step();
  EXPECT_NEAR(p.value(0), 1.0 - 0.1 * 0.5 / (0.5 + 1e-8), 1e-15);
  EXPECT_NEAR(p.value(1), -1.0 + 0.1 * 2.0 / (2.0 + 1e-8), 1e-15);

  // Step 2, g = (1, 1): m = 0.9 m + 0.1 g = (0.145, -0.08), v = 0.999 v + 0.001 g² =
  // (0.00124975, 0.004996); bias corrections 1 - 0.9² = 0.19 and 1 - 0.999² = 0.001999.
  const double before0 = p.value(0);
  const double before1 = p.value(1);
  p.grad << 1.0, 1.0;
  adam.Step();
  const double m_hat0 = 0.145 / 0.19, v_hat0 = 0.00124975 / 0.001999;
  const double m_hat1 = -0.08 / 0.19, v_hat1 = 0.004996 / 0.001999;
  EXPECT_NEAR(p.value(0), before0 - 0.1 * m_hat0 / (std::sqrt(v_hat0) + 1e-8), 1e-14);
  EXPECT_NEAR(p.value(1), before1 - 0.1 * m_hat1 / (std::sqrt(v_hat1) + 1e-8), 1e-14);
  // Numerically (independent Python evaluation of the same recurrence):
  EXPECT_NEAR(p.value(0), 0.8034818, 1e-6);
  EXPECT_NEAR(p.value(1), -0.8733663, 1e-6);
  EXPECT_EQ(adam.step_count(), 2);
  // The gradient is left for the caller to clear.
  EXPECT_EQ(p.grad(0), 1.0);
}

TEST(AdamTest, FloatStepAgreesWithDouble) {
  Parameter<float> pf{"w", Matrix<float>::Constant(3, 2, 0.5f), Matrix<float>(3, 2)};
  Parameter<double> pd{"w", Matrix<double>::Constant(3, 2, 0.5), Matrix<double>(3, 2)};
  std::vector<Parameter<float>*> lf = {&pf};
  std::vector<Parameter<double>*> ld = {&pd};
  Adam<float> af(lf);
  Adam<double> ad(ld);
  for (int k = 0; k < 5; ++k) {
    pd.grad << 0.1, -0.2, 0.3, 1.0 + k, -3.0, 0.01;
    pf.grad = pd.grad.cast<float>();
    af.Step();
    ad.Step();
  }
  EXPECT_LE((pf.value.cast<double>() - pd.value).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(AdamTest, InvalidConfigIsAnError) {
  Parameter<float> p{"w", Matrix<float>::Zero(1, 1), Matrix<float>::Zero(1, 1)};
  std::vector<Parameter<float>*> params = {&p};
  EXPECT_THROW(Adam<float>(params, {.learning_rate = 0.0}), std::invalid_argument);
  EXPECT_THROW(Adam<float>(params, {.beta1 = 1.0}), std::invalid_argument);
  EXPECT_THROW(Adam<float>(params, {.beta2 = -0.1}), std::invalid_argument);
  EXPECT_THROW(Adam<float>(params, {.epsilon = 0.0}), std::invalid_argument);
  Adam<float> adam(params);
  EXPECT_THROW(adam.set_learning_rate(-1.0), std::invalid_argument);
}

}  // namespace
}  // namespace rlnav::nn
