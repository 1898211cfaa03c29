#include "rlnav/eval/unicycle_reference.h"

#include <cmath>

namespace rlnav {

UnicycleState UnicycleDerivative(const UnicycleState& s, double force, double torque,
                                 const UnicycleParams& p) {
  UnicycleState d;
  // Eq. 3.1 (kinematics) and Eq. 3.3 (force balance).
  d << s(3) * std::cos(s(2)), s(3) * std::sin(s(2)), s(4), force / p.mass, torque / p.inertia;
  return d;
}

UnicycleState Rk4Step(const UnicycleState& s, double force, double torque, double dt,
                      const UnicycleParams& p) {
  const UnicycleState k1 = UnicycleDerivative(s, force, torque, p);
  const UnicycleState k2 = UnicycleDerivative(s + 0.5 * dt * k1, force, torque, p);
  const UnicycleState k3 = UnicycleDerivative(s + 0.5 * dt * k2, force, torque, p);
  const UnicycleState k4 = UnicycleDerivative(s + dt * k3, force, torque, p);
  return s + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

UnicycleState Rk4Integrate(UnicycleState s, double force, double torque, double duration, int n,
                           const UnicycleParams& p) {
  const double dt = duration / n;
  for (int i = 0; i < n; ++i)
    s = Rk4Step(s, force, torque, dt, p);
  return s;
}

}  // namespace rlnav
