#include "rlnav/eval/unicycle_reference.h"

#include <cmath>

#include <gtest/gtest.h>

namespace rlnav {
namespace {

TEST(Rk4, ConstantForceFromRestIsExact) {
  // A quadratic in t: RK4 integrates it exactly, x = F t^2 / 2m.
  UnicycleState s = UnicycleState::Zero();
  s = Rk4Integrate(s, 0.5, 0.0, 4.0, 40, UnicycleParams{});
  EXPECT_NEAR(s(0), 0.5 * 0.5 * 16.0, 1e-12);
  EXPECT_NEAR(s(3), 2.0, 1e-12);
}

TEST(Rk4, ConstantTorqueFromRestIsExact) {
  UnicycleState s = UnicycleState::Zero();
  s = Rk4Integrate(s, 0.0, 0.01, 3.0, 30, UnicycleParams{});
  EXPECT_NEAR(s(2), 0.01 / 0.005 * 9.0 / 2.0, 1e-12);  // theta = T t^2 / 2I
  EXPECT_NEAR(s(4), 6.0, 1e-12);
}

TEST(Rk4, CircleIsFourthOrder) {
  UnicycleState s0;
  s0 << 0.0, 0.0, 0.0, 0.5, 0.5;
  auto error = [&](int n) {
    const UnicycleState s = Rk4Integrate(s0, 0.0, 0.0, 10.0, n, UnicycleParams{});
    // Circle of radius v / w = 1 m.
    return std::hypot(s(0) - std::sin(5.0), s(1) - (1.0 - std::cos(5.0)));
  };
  const double e1 = error(50), e2 = error(100);
  EXPECT_LT(e1, 1e-5);
  EXPECT_NEAR(std::log2(e1 / e2), 4.0, 0.1);
}

}  // namespace
}  // namespace rlnav
