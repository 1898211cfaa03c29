#include "rlnav/eval/fidelity.h"

#include <cmath>
#include <complex>
#include <cstdio>
#include <limits>
#include <numbers>
#include <sstream>

#include "rlnav/env/world.h"
#include "rlnav/eval/unicycle_reference.h"

namespace rlnav {
namespace {

constexpr double kControlDt = 0.1;

struct Manoeuvre {
  const char* name;
  double duration;
  double v0;
  double omega0;
  bool mixed;
  double a_force;
  double a_torque;
};

// The canonical manoeuvres. Constant inputs: force 1 N (a = 1 m/s^2); torque 0.005 N m
// (alpha = 1 rad/s^2); free circle at v = 0.5 m/s, omega = 0.5 rad/s.
constexpr Manoeuvre kManoeuvres[] = {
    {"force_from_rest", 5.0, 0.0, 0.0, false, 1.0, 0.0},
    {"torque_from_rest", 5.0, 0.0, 0.0, false, 0.0, 0.25},
    {"circle", 10.0, 0.5, 0.5, false, 0.0, 0.0},
    {"mixed_profile", 30.0, 0.0, 0.0, true, 0.0, 0.0},
};

double Slope(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double lx = std::log(x[i]);
    const double ly = std::log(y[i]);
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

std::string Num(double v) {
  if (std::isnan(v)) return "null";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

}  // namespace

std::vector<double> FidelitySubsteps() {
  return {0.02, 0.01, 0.005, 0.0025};
}

void MixedProfileAction(int k, double* a_force, double* a_torque) {
  const double t = k * kControlDt;
  // Smooth but non-trivial: forward and reverse thrust, turning both ways with |omega| < 1 rad/s.
  *a_force = 0.6 * std::sin(2.0 * std::numbers::pi * t / 7.0) + 0.15;
  *a_torque = 0.25 * std::cos(2.0 * std::numbers::pi * t / 6.0);
}

FidelityReport RunFidelity() {
  FidelityReport report;
  const RobotConfig robot;  // SPEC §2 defaults
  const UnicycleParams params{robot.mass, robot.inertia};
  for (const Manoeuvre& m : kManoeuvres) {
    FidelityManoeuvre out;
    out.name = m.name;
    out.duration = m.duration;
    out.reference = m.mixed ? "RK4 (h = 1e-4 s)" : "closed form";
    out.error_kind = std::string(m.name) == "torque_from_rest" ? "heading" : "position";
    std::vector<double> hs;
    std::vector<double> errors;
    for (double h : FidelitySubsteps()) {
      WorldConfig config;
      config.physics.control_dt = kControlDt;
      config.physics.substeps = static_cast<int>(std::lround(kControlDt / h));
      config.workspace.half_extent = {1e6, 1e6};
      RobotConfig r = robot;
      r.v0 = m.v0;
      r.omega0 = m.omega0;
      config.robots.push_back(r);
      World world(config);
      const int steps = static_cast<int>(std::lround(m.duration / kControlDt));
      UnicycleState ref;
      ref << 0.0, 0.0, 0.0, m.v0, m.omega0;
      for (int k = 0; k < steps; ++k) {
        double af = m.a_force;
        double at = m.a_torque;
        if (m.mixed) MixedProfileAction(k, &af, &at);
        world.SetAction(0, af, at);
        world.Step();
        if (m.mixed) {
          ref = Rk4Integrate(ref, af * robot.force_max, at * robot.torque_max, kControlDt, 1000,
                             params);
        }
      }
      const double t = m.duration;
      if (!m.mixed) {
        const double a = m.a_force * robot.force_max / robot.mass;
        const double alpha = m.a_torque * robot.torque_max / robot.inertia;
        if (m.v0 == 0.0 && m.omega0 == 0.0) {
          // Constant force/torque from rest along theta = 0 (SPEC §2 closed forms).
          ref << 0.5 * a * t * t, 0.0, 0.5 * alpha * t * t, a * t, alpha * t;
        } else {
          const double th = m.omega0 * t;
          const double rad = m.v0 / m.omega0;
          ref << rad * std::sin(th), rad * (1.0 - std::cos(th)), th, m.v0, m.omega0;
        }
      }
      const RobotState s = world.robot_state(0);
      const RobotCounters& c = world.robot_counters(0);
      FidelitySample sample;
      sample.substep = h;
      sample.position_error = std::hypot(s.x - ref(0), s.y - ref(1));
      sample.heading_error = std::abs(WrapAngle(s.theta - ref(2)));
      sample.speed_error = std::abs(s.v - ref(3));
      sample.kinetic_energy =
          0.5 * robot.mass * s.v * s.v + 0.5 * robot.inertia * s.omega * s.omega;
      const double ke0 = 0.5 * robot.mass * m.v0 * m.v0 + 0.5 * robot.inertia * m.omega0 * m.omega0;
      sample.work = ke0 + c.work_force + c.work_torque;
      sample.energy_residual = (sample.work - sample.kinetic_energy) /
                               std::max(std::abs(sample.work), sample.kinetic_energy);
      sample.max_lateral = c.max_lateral_residual;
      const double n = t / h;
      sample.energy_predicted = std::numeric_limits<double>::quiet_NaN();
      if (!m.mixed && m.v0 == 0.0) {
        // Semi-implicit Euler from rest under a constant input: x_n = a h^2 n (n + 1) / 2, so
        // the position error is a h t / 2 and (W - KE) / W = 1 / (n + 1).
        const double a = m.a_force * robot.force_max / robot.mass;
        const double alpha = m.a_torque * robot.torque_max / robot.inertia;
        sample.position_bound = 0.5 * a * h * t;
        if (out.error_kind == "heading") sample.position_bound = 0.5 * alpha * h * t;
        sample.energy_predicted = 1.0 / (n + 1.0);
      } else if (!m.mixed) {
        // Free circle: substep k moves v h along the heading at its start, k w h, and the no-slip
        // step keeps the speed, so the end point is the geometric sum
        //   P_n = v h sum_{k<n} e^{i k phi} = exact(t) * rho e^{-i phi / 2},
        // phi = w h, rho = (phi / 2) / sin(phi / 2): the exact arc rotated back by phi / 2 and
        // stretched by rho ~ 1 + phi^2 / 24. The error is |exact(t)| |rho e^{-i phi/2} - 1|,
        // ~ h v |u(0) - u(t)| / 2 (first order, bounded in t), and the energy is kept exactly.
        const double w = m.omega0;
        const double phi = w * h;
        const double chord = 2.0 * std::abs(std::sin(0.5 * w * t));
        const double rho = (0.5 * phi) / std::sin(0.5 * phi);
        const std::complex<double> drift = rho * std::polar(1.0, -0.5 * phi) - 1.0;
        sample.position_bound = std::abs(m.v0 / w) * chord * std::abs(drift);
        sample.energy_predicted = 0.0;
      }
      hs.push_back(h);
      errors.push_back(out.error_kind == "heading" ? sample.heading_error : sample.position_error);
      out.samples.push_back(sample);
      if (std::abs(h - 0.01) < 1e-12) {
        report.summary_position_error =
            std::max(report.summary_position_error, sample.position_error);
      }
    }
    out.observed_order = Slope(hs, errors);
    report.manoeuvres.push_back(std::move(out));
  }
  return report;
}

std::string FormatFidelityText(const FidelityReport& report) {
  std::ostringstream os;
  char line[256];
  os << "rlnav fidelity: Bullet unicycle (m = 1 kg, I = 0.005 kg m^2) against Eq. 3.1 + 3.3\n";
  os << "scheme: semi-implicit Euler + no-slip rotation of the velocity, expected order "
     << report.expected_order << "\n\n";
  for (const FidelityManoeuvre& m : report.manoeuvres) {
    std::snprintf(line, sizeof line, "%s (%.0f s, reference: %s)\n", m.name.c_str(), m.duration,
                  m.reference.c_str());
    os << line;
    os << "  substep   pos err [m]   bound [m]     heading [rad]  speed [m/s]   energy res   "
          "predicted    lateral [m/s]\n";
    for (const FidelitySample& s : m.samples) {
      std::snprintf(line, sizeof line,
                    "  %-8.4g  %-12.4e  %-12.4e  %-13.4e  %-12.4e  %-11.4e  %-11.4e  %.1e\n",
                    s.substep, s.position_error, s.position_bound, s.heading_error, s.speed_error,
                    s.energy_residual, s.energy_predicted, s.max_lateral);
      os << line;
    }
    std::snprintf(line, sizeof line, "  observed order (%s error): %.3f\n\n", m.error_kind.c_str(),
                  m.observed_order);
    os << line;
  }
  std::snprintf(line, sizeof line,
                "summary: largest end position error at substep 0.01 s = %.4e m\n",
                report.summary_position_error);
  os << line;
  return os.str();
}

std::string FormatFidelityJson(const FidelityReport& report) {
  std::ostringstream os;
  os << "{\"expected_order\": " << Num(report.expected_order) << ", \"manoeuvres\": [";
  for (std::size_t i = 0; i < report.manoeuvres.size(); ++i) {
    const FidelityManoeuvre& m = report.manoeuvres[i];
    os << (i ? ", " : "") << "{\"name\": \"" << m.name << "\", \"reference\": \"" << m.reference
       << "\", \"error_kind\": \"" << m.error_kind << "\", \"duration\": " << Num(m.duration)
       << ", \"observed_order\": " << Num(m.observed_order) << ", \"samples\": [";
    for (std::size_t k = 0; k < m.samples.size(); ++k) {
      const FidelitySample& s = m.samples[k];
      os << (k ? ", " : "") << "{\"substep\": " << Num(s.substep)
         << ", \"position_error\": " << Num(s.position_error)
         << ", \"position_bound\": " << Num(s.position_bound)
         << ", \"heading_error\": " << Num(s.heading_error)
         << ", \"speed_error\": " << Num(s.speed_error)
         << ", \"kinetic_energy\": " << Num(s.kinetic_energy) << ", \"work\": " << Num(s.work)
         << ", \"energy_residual\": " << Num(s.energy_residual)
         << ", \"energy_predicted\": " << Num(s.energy_predicted)
         << ", \"max_lateral\": " << Num(s.max_lateral) << "}";
    }
    os << "]}";
  }
  os << "], \"summary_position_error\": " << Num(report.summary_position_error) << "}\n";
  return os.str();
}

}  // namespace rlnav
