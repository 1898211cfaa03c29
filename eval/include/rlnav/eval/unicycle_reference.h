// Reference unicycle model (Eq. 3.1 + 3.3) integrated with classical RK4, for fidelity tests.
#pragma once

#include <Eigen/Core>

namespace rlnav {

/// State (x, y, theta, v, omega): m, m, rad (unwrapped), m/s, rad/s.
using UnicycleState = Eigen::Matrix<double, 5, 1>;

/// Mass properties of the reference model.
struct UnicycleParams {
  double mass = 1.0;       ///< kg
  double inertia = 0.005;  ///< kg m^2
};

/// Time derivative of Eq. 3.1 + 3.3 under force `force` (N) and torque `torque` (N m).
UnicycleState UnicycleDerivative(const UnicycleState& s, double force, double torque,
                                 const UnicycleParams& p);

/// One classical fourth-order Runge-Kutta step of `dt` seconds with constant inputs.
UnicycleState Rk4Step(const UnicycleState& s, double force, double torque, double dt,
                      const UnicycleParams& p);

/// Integrates `duration` seconds in `n` equal RK4 steps with constant inputs.
UnicycleState Rk4Integrate(UnicycleState s, double force, double torque, double duration, int n,
                           const UnicycleParams& p);

}  // namespace rlnav
