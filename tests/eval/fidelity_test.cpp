#include "rlnav/eval/fidelity.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

namespace rlnav {
namespace {

const FidelityReport& Report() {
  static const FidelityReport report = RunFidelity();
  return report;
}

const FidelityManoeuvre& Find(const std::string& name) {
  for (const auto& m : Report().manoeuvres) {
    if (m.name == name) return m;
  }
  throw std::runtime_error("no manoeuvre " + name);
}

TEST(Fidelity, RunsFourManoeuvresAtFourSubsteps) {
  ASSERT_EQ(Report().manoeuvres.size(), 4u);
  for (const auto& m : Report().manoeuvres) {
    ASSERT_EQ(m.samples.size(), 4u) << m.name;
    EXPECT_DOUBLE_EQ(m.samples[0].substep, 0.02);
    EXPECT_DOUBLE_EQ(m.samples[3].substep, 0.0025);
  }
}

TEST(Fidelity, ConstantInputsFromRestHitTheDerivedErrorExactly) {
  // Semi-implicit Euler from rest: position (heading) error a h t / 2, energy residual 1/(n+1).
  for (const char* name : {"force_from_rest", "torque_from_rest"}) {
    for (const FidelitySample& s : Find(name).samples) {
      const double err =
          std::string(name) == "force_from_rest" ? s.position_error : s.heading_error;
      EXPECT_NEAR(err, s.position_bound, 1e-9 * s.position_bound) << name << " h=" << s.substep;
      EXPECT_NEAR(s.position_bound, 0.5 * 1.0 * s.substep * 5.0, 1e-15);
      EXPECT_NEAR(s.energy_residual, s.energy_predicted, 1e-9) << name;
      EXPECT_LE(s.max_lateral, 1e-15);
    }
  }
}

TEST(Fidelity, CircleHitsTheDerivedErrorAndKeepsItsSpeedAndEnergy) {
  for (const FidelitySample& s : Find("circle").samples) {
    // The geometric-sum error of the derivation, to rounding, and about h v |u(0) - u(t)| / 2.
    EXPECT_NEAR(s.position_error, s.position_bound, 1e-9 * s.position_bound) << "h=" << s.substep;
    const double first_order = 0.5 * s.substep * 0.5 * 2.0 * std::abs(std::sin(0.5 * 0.5 * 10.0));
    EXPECT_NEAR(s.position_error, first_order, 0.01 * first_order) << "h=" << s.substep;
    // The no-slip step turns the velocity with the body: no speed is lost while turning (the old
    // projection lost a factor cos(w h) per substep: 0.0118 m/s over this circle at h = 0.01).
    EXPECT_LE(s.speed_error, 1e-12) << "h=" << s.substep;
    EXPECT_NEAR(s.energy_residual, 0.0, 1e-12);
    EXPECT_EQ(s.energy_predicted, 0.0);
    EXPECT_LE(s.max_lateral, 1e-15);
  }
}

TEST(Fidelity, ObservedOrderIsOneForEveryManoeuvre) {
  for (const auto& m : Report().manoeuvres) {
    EXPECT_NEAR(m.observed_order, Report().expected_order, 0.1) << m.name;
  }
}

TEST(Fidelity, MixedProfileErrorHalvesWithTheSubstepAndEnergyResidualShrinks) {
  const FidelityManoeuvre& m = Find("mixed_profile");
  for (std::size_t i = 1; i < m.samples.size(); ++i) {
    const double ratio = m.samples[i - 1].position_error / m.samples[i].position_error;
    EXPECT_NEAR(ratio, 2.0, 0.2) << "between h=" << m.samples[i - 1].substep;
    EXPECT_LT(std::abs(m.samples[i].energy_residual), std::abs(m.samples[i - 1].energy_residual));
    EXPECT_LE(m.samples[i].max_lateral, 1e-15);
  }
  // SPEC §2 goal: at most 0.03 m after the 30 s profile at the default substep (the projection
  // used before Dec 2026 left 1.63 m).
  EXPECT_LE(m.samples[1].position_error, 0.03);
  EXPECT_DOUBLE_EQ(m.samples[1].substep, 0.01);
  // The force acts along the heading the velocity lies on and the no-slip step keeps the signed
  // speed, so v integrates the piecewise-constant F / m exactly: only rounding is left.
  EXPECT_LE(m.samples[1].speed_error, 1e-9);
}

TEST(Fidelity, TextEndsWithTheSummaryLineAndJsonIsAnObject) {
  const std::string text = FormatFidelityText(Report());
  const std::string last = text.substr(text.rfind('\n', text.size() - 2) + 1);
  EXPECT_EQ(last.rfind("summary: largest end position error at substep 0.01 s = ", 0), 0u);
  const std::string json = FormatFidelityJson(Report());
  EXPECT_EQ(json.front(), '{');
  EXPECT_NE(json.find("\"name\": \"mixed_profile\""), std::string::npos);
  EXPECT_NE(json.find("\"summary_position_error\": "), std::string::npos);
}

}  // namespace
}  // namespace rlnav
