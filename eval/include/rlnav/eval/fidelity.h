// Fidelity of the Bullet robot against the unicycle model (Eq. 3.1 + 3.3): canonical manoeuvres at
// several substeps, their errors, observed convergence order and energy balance.
#pragma once

#include <string>
#include <vector>

namespace rlnav {

/// One manoeuvre at one substep.
struct FidelitySample {
  double substep = 0.0;           ///< s
  double position_error = 0.0;    ///< m, |p_bullet - p_reference| at the end
  double heading_error = 0.0;     ///< rad, |wrap(theta_bullet - theta_reference)| at the end
  double speed_error = 0.0;       ///< m/s, |v_bullet - v_reference| at the end
  double position_bound = 0.0;    ///< m, the scheme's predicted first-order bound (0: none)
  double kinetic_energy = 0.0;    ///< J, 1/2 m v^2 + 1/2 I w^2 at the end
  double work = 0.0;              ///< J, work done by F and T (plus the initial kinetic energy)
  double energy_residual = 0.0;   ///< (work - kinetic_energy) / max(|work|, kinetic_energy)
  double energy_predicted = 0.0;  ///< the residual the scheme predicts (NaN where not derived)
  double max_lateral = 0.0;       ///< m/s, largest lateral speed left after a no-slip step
};

/// One manoeuvre over all substeps.
struct FidelityManoeuvre {
  std::string name;        ///< force_from_rest, torque_from_rest, circle, mixed_profile
  std::string reference;   ///< "closed form" or "RK4 (h = ...)"
  std::string error_kind;  ///< which error the order is fitted to: position or heading
  double duration = 0.0;   ///< s
  std::vector<FidelitySample> samples;
  double observed_order = 0.0;  ///< least-squares slope of log(error) against log(substep)
};

/// The whole report.
struct FidelityReport {
  std::vector<FidelityManoeuvre> manoeuvres;
  double expected_order = 1.0;  ///< semi-implicit Euler with the no-slip velocity rotation
  /// m, largest end position error over all manoeuvres at the default substep 0.01 s
  double summary_position_error = 0.0;
};

/// The substeps the report uses: 0.02, 0.01, 0.005, 0.0025 s.
std::vector<double> FidelitySubsteps();

/// Runs every manoeuvre with the SPEC §2 robot at every substep of `FidelitySubsteps()`.
FidelityReport RunFidelity();

/// The 30 s mixed force/torque profile: normalised action at control step `k` (10 Hz).
void MixedProfileAction(int k, double* a_force, double* a_torque);

/// Human-readable table; the last line is the summary figure.
std::string FormatFidelityText(const FidelityReport& report);
/// The same as a JSON object.
std::string FormatFidelityJson(const FidelityReport& report);

}  // namespace rlnav
