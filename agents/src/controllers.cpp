#include "rlnav/agents/controllers.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "rlnav/env/world.h"

namespace rlnav::agents {
namespace {

double Wrap(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

void CheckSizes(const PolicyInput& input, Eigen::Ref<Eigen::VectorXd> action, int min_obs,
                const char* who) {
  if (input.observation.size() < min_obs || action.size() != 2) {
    throw std::invalid_argument(std::string(who) + ": expected an observation of at least " +
                                std::to_string(min_obs) + " values and an action of 2, got " +
                                std::to_string(input.observation.size()) + " and " +
                                std::to_string(action.size()));
  }
}

// Desired heading error and signed speed for moving along `direction` (robot frame).
void Steer(const GoToGoalConfig& c, double dx, double dy, double distance, double* heading_error,
           double* speed) {
  double error = std::atan2(dy, dx);
  double sign = 1.0;
  if (c.allow_reverse && std::abs(error) > std::numbers::pi / 2) {
    error = Wrap(error + std::numbers::pi);
    sign = -1.0;
  }
  *heading_error = error;
  // Slow down while misaligned so the robot turns before it drives.
  // The profile aims short of the goal by approach_offset so that the speed-tracking lag still
  // leaves |v| below the leader's 0.07 m/s parking bound when d first reaches 0.1 m.
  *speed = sign *
           std::min(c.max_speed, c.speed_gain * std::max(0.0, distance - c.approach_offset)) *
           std::max(0.0, std::cos(error));
}

}  // namespace

GoToGoalController::GoToGoalController(const GoToGoalConfig& config) : config_(config) {}

void GoToGoalController::Track(const GoToGoalConfig& c, double heading_error, double speed,
                               double v, double w, Eigen::Ref<Eigen::VectorXd> action) {
  const double w_d = std::clamp(c.heading_gain * heading_error, -c.max_turn_rate, c.max_turn_rate);
  const double accel = c.velocity_gain * (speed - v);
  const double alpha = c.turn_gain * (w_d - w);
  action[0] = std::clamp(accel / c.limits.max_acceleration, -1.0, 1.0);
  action[1] = std::clamp(alpha / c.limits.max_angular_acceleration, -1.0, 1.0);
}

void GoToGoalController::Act(const PolicyInput& input, Eigen::Ref<Eigen::VectorXd> action) {
  CheckSizes(input, action, 6, "GoToGoalController");
  const auto& o = input.observation;
  const double x = o[0], y = o[1], v = o[2], w = o[3], c = o[4], s = o[5];
  // Goal (origin) in the robot frame.
  const double gx = c * (-x) + s * (-y);
  const double gy = -s * (-x) + c * (-y);
  const double d = std::hypot(gx, gy);
  if (d <= config_.park_radius) {
    Track(config_, 0.0, 0.0, v, w, action);
    return;
  }
  double error = 0.0, speed = 0.0;
  Steer(config_, gx, gy, d, &error, &speed);
  Track(config_, error, speed, v, w, action);
}

ApfController::ApfController(const ApfConfig& config) : config_(config) {}

void ApfController::Act(const PolicyInput& input, Eigen::Ref<Eigen::VectorXd> action) {
  CheckSizes(input, action, 6, "ApfController");
  const auto& o = input.observation;
  const double x = o[0], y = o[1], v = o[2], w = o[3], c = o[4], s = o[5];
  const double gx = c * (-x) + s * (-y);
  const double gy = -s * (-x) + c * (-y);
  const double d = std::hypot(gx, gy);
  const GoToGoalConfig& m = config_.motion;
  if (d <= m.park_radius) {
    GoToGoalController::Track(m, 0.0, 0.0, v, w, action);
    return;
  }
  // Attraction: unit vector to the goal, scaled down inside 1 m.
  double fx = config_.attraction * gx / d * std::min(d, 1.0);
  double fy = config_.attraction * gy / d * std::min(d, 1.0);
  double nearest = std::numeric_limits<double>::infinity();
  if (input.edges != nullptr) {
    const EdgeMatrix& rows = input.edges->rows;
    for (Eigen::Index r = 0; r < rows.rows(); ++r) {
      const double dx = rows(r, 0), dy = rows(r, 1);
      const double length = std::hypot(dx, dy);
      const double clearance = std::max(rows(r, 2) - config_.robot_radius, 1e-3);
      if (length < 1e-9 || clearance >= config_.influence_distance) continue;
      nearest = std::min(nearest, clearance);
      // Push away from the boundary point: k (1/d - 1/d0) / d^2 along -(dx, dy).
      const double magnitude = config_.repulsion *
                               (1.0 / clearance - 1.0 / config_.influence_distance) /
                               (clearance * clearance);
      fx -= magnitude * dx / length;
      fy -= magnitude * dy / length;
    }
  }
  double error = 0.0, speed = 0.0;
  Steer(m, fx, fy, d, &error, &speed);
  // Slow down near obstacles: at most the clearance per second.
  if (std::isfinite(nearest)) speed = std::clamp(speed, -nearest, nearest);
  GoToGoalController::Track(m, error, speed, v, w, action);
}

namespace {

void CheckDwa(bool ok, const char* field, const std::string& expected, double got) {
  if (ok) return;
  char value[32];
  std::snprintf(value, sizeof value, "%g", got);
  throw std::invalid_argument(std::string("DwaController: ") + field + ": expected " + expected +
                              ", got " + value);
}

}  // namespace

DwaController::DwaController(const DwaConfig& config) : config_(config) {
  const DwaConfig& c = config;
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  const auto non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  CheckDwa(positive(c.max_speed), "max_speed", "> 0 (m/s)", c.max_speed);
  CheckDwa(non_negative(c.max_reverse_speed), "max_reverse_speed", ">= 0 (m/s)",
           c.max_reverse_speed);
  CheckDwa(positive(c.max_turn_rate), "max_turn_rate", "> 0 (rad/s)", c.max_turn_rate);
  CheckDwa(positive(c.control_dt), "control_dt", "> 0 (s)", c.control_dt);
  CheckDwa(positive(c.rollout_dt), "rollout_dt", "> 0 (s)", c.rollout_dt);
  CheckDwa(positive(c.horizon) && c.horizon >= c.rollout_dt && c.horizon / c.rollout_dt <= 1000,
           "horizon", "rollout_dt to 1000 rollout_dt (s)", c.horizon);
  CheckDwa(c.speed_samples >= 2 && c.speed_samples <= 101, "speed_samples", "2 to 101",
           c.speed_samples);
  CheckDwa(c.turn_samples >= 2 && c.turn_samples <= 101, "turn_samples", "2 to 101",
           c.turn_samples);
  CheckDwa(non_negative(c.robot_radius), "robot_radius", ">= 0 (m)", c.robot_radius);
  CheckDwa(non_negative(c.safety_margin), "safety_margin", ">= 0 (m)", c.safety_margin);
  CheckDwa(non_negative(c.heading_weight), "heading_weight", ">= 0", c.heading_weight);
  CheckDwa(non_negative(c.clearance_weight), "clearance_weight", ">= 0", c.clearance_weight);
  CheckDwa(positive(c.clearance_cap), "clearance_cap", "> 0 (m)", c.clearance_cap);
  CheckDwa(non_negative(c.speed_weight), "speed_weight", ">= 0", c.speed_weight);
  CheckDwa(non_negative(c.handoff_radius), "handoff_radius", ">= 0 (m)", c.handoff_radius);
  CheckDwa(positive(c.approach_deceleration), "approach_deceleration", "> 0 (m/s^2)",
           c.approach_deceleration);
  CheckDwa(positive(c.limits.max_acceleration), "limits.max_acceleration", "> 0 (m/s^2)",
           c.limits.max_acceleration);
  CheckDwa(positive(c.limits.max_angular_acceleration), "limits.max_angular_acceleration",
           "> 0 (rad/s^2)", c.limits.max_angular_acceleration);
}

void DwaController::Act(const PolicyInput& input, Eigen::Ref<Eigen::VectorXd> action) {
  CheckSizes(input, action, 6, "DwaController");
  const DwaConfig& c = config_;
  const auto& o = input.observation;
  const double x = o[0], y = o[1], v = o[2], w = o[3], cs = o[4], sn = o[5];
  const double gx = cs * (-x) + sn * (-y);  // the goal (origin) in the robot frame
  const double gy = -sn * (-x) + cs * (-y);
  const double d = std::hypot(gx, gy);

  // The obstacles as the robot senses them: robot-frame boundary points.
  std::vector<Eigen::Vector2d> points;
  double nearest = std::numeric_limits<double>::infinity();
  if (input.edges != nullptr) {
    const EdgeMatrix& rows = input.edges->rows;
    for (Eigen::Index r = 0; r < rows.rows(); ++r) {
      const double dx = rows(r, 0), dy = rows(r, 1);
      if (!std::isfinite(dx) || !std::isfinite(dy) || std::hypot(dx, dy) < 1e-9) continue;
      points.emplace_back(dx, dy);
      // The row's own signed distance (negative with the centre inside the obstacle).
      nearest = std::min(nearest, rows(r, 2) - c.robot_radius);
    }
  }
  if (d <= c.handoff_radius && nearest > d) {
    GoToGoalController(c.parking).Act(input, action);
    chosen_v_ = v;
    chosen_w_ = w;
    admissible_ = -1;
    return;
  }

  // The dynamic window: what one control step of the actuators reaches, within the limits (if
  // the robot is outside them, the step towards them).
  const auto window = [](double now, double reach, double lo, double hi) {
    double a = std::max(lo, now - reach), b = std::min(hi, now + reach);
    if (a > b) a = b = now > hi ? now - reach : now + reach;
    return std::pair{a, b};
  };
  auto [v_lo, v_hi] =
      window(v, c.limits.max_acceleration * c.control_dt, -c.max_reverse_speed, c.max_speed);
  // No faster than a stop at the goal allows.
  v_hi = std::max(v_lo, std::min(v_hi, std::sqrt(2.0 * c.approach_deceleration * d)));
  const auto [w_lo, w_hi] = window(w, c.limits.max_angular_acceleration * c.control_dt,
                                   -c.max_turn_rate, c.max_turn_rate);
  const int steps = static_cast<int>(std::floor(c.horizon / c.rollout_dt + 1e-9));
  // An arc must keep the safety margin; a robot already inside it (pushed there, or a moving
  // obstacle came close) may take any arc that gets no closer than it is, so that it can leave.
  const double margin = std::min(c.safety_margin, nearest);

  double best = -std::numeric_limits<double>::infinity();
  admissible_ = 0;
  for (int i = 0; i < c.speed_samples; ++i) {
    const double vs = v_lo + (v_hi - v_lo) * i / (c.speed_samples - 1);
    for (int j = 0; j < c.turn_samples; ++j) {
      const double ws = w_lo + (w_hi - w_lo) * j / (c.turn_samples - 1);
      // The arc in closed form, from the robot's pose (the origin of its frame).
      double px = 0.0, py = 0.0, th = 0.0;
      double clearance = std::numeric_limits<double>::infinity();  // along the rolled-out poses
      for (int k = 1; k <= steps; ++k) {
        const double t = c.rollout_dt;
        if (std::abs(ws) < 1e-9) {
          px += vs * t * std::cos(th);
          py += vs * t * std::sin(th);
        } else {
          px += vs / ws * (std::sin(th + ws * t) - std::sin(th));
          py -= vs / ws * (std::cos(th + ws * t) - std::cos(th));
        }
        th += ws * t;
        for (const Eigen::Vector2d& p : points) {
          clearance = std::min(clearance, std::hypot(p.x() - px, p.y() - py) - c.robot_radius);
        }
        if (clearance < margin) break;
      }
      if (clearance < margin) continue;
      // An arc that closes in must be able to stop before the obstacle.
      if (clearance < nearest &&
          std::abs(vs) > std::sqrt(2.0 * c.limits.max_acceleration * std::max(clearance, 0.0))) {
        continue;
      }
      ++admissible_;
      const double bearing = Wrap(std::atan2(gy - py, gx - px) - th);
      const double score =
          c.heading_weight * (1.0 - std::abs(bearing) / std::numbers::pi) +
          c.clearance_weight * std::min(clearance, c.clearance_cap) / c.clearance_cap +
          c.speed_weight * vs / c.max_speed;
      if (score > best) {
        best = score;
        chosen_v_ = vs;
        chosen_w_ = ws;
      }
    }
  }
  if (admissible_ == 0) {  // nothing is safe: brake as hard as the actuators allow
    chosen_v_ = 0.0;
    chosen_w_ = 0.0;
  }
  action[0] = std::clamp((chosen_v_ - v) / c.control_dt / c.limits.max_acceleration, -1.0, 1.0);
  action[1] =
      std::clamp((chosen_w_ - w) / c.control_dt / c.limits.max_angular_acceleration, -1.0, 1.0);
}

FollowerController::FollowerController(const FollowerControllerConfig& config) : config_(config) {}

void FollowerController::Act(const PolicyInput& input, Eigen::Ref<Eigen::VectorXd> action) {
  CheckSizes(input, action, 10, "FollowerController");
  const auto& o = input.observation;
  const double xg = o[0], yg = o[1], v = o[2], w = o[3];
  const double sin_rel = o[4], cos_rel = o[5];
  const double v_leader = o[8], w_leader = o[9];
  const double d = std::hypot(xg, yg);
  const GoToGoalConfig& m = config_.motion;
  if (d > config_.far_distance || std::abs(v_leader) < config_.parked_leader_speed) {
    // A parked leader gives no motion to track: go to the slot point and stop there.
    if (d <= config_.park_radius) {
      GoToGoalController::Track(m, 0.0, 0.0, v, w, action);
      return;
    }
    // Far from the slot: drive at it, adding the leader's speed so the gap closes.
    double error = 0.0, speed = 0.0;
    Steer(m, xg, yg, d, &error, &speed);
    speed += (speed >= 0.0 ? 1.0 : -1.0) * std::abs(v_leader) * std::max(0.0, std::cos(error));
    GoToGoalController::Track(m, error, speed, v, w, action);
    return;
  }
  // Near the slot: Kanayama tracking with the leader's motion as the reference.
  const double v_d = v_leader * cos_rel + config_.along_gain * xg;
  const double w_d =
      w_leader + v_leader * config_.lateral_gain * yg + config_.orientation_gain * sin_rel;
  const double accel = m.velocity_gain * (v_d - v);
  const double alpha = m.turn_gain * (w_d - w);
  action[0] = std::clamp(accel / m.limits.max_acceleration, -1.0, 1.0);
  action[1] = std::clamp(alpha / m.limits.max_angular_acceleration, -1.0, 1.0);
}

HoldPolicy::HoldPolicy(std::unique_ptr<Policy> inner, int hold_steps)
    : inner_(std::move(inner)), hold_steps_(hold_steps) {
  if (!inner_) throw std::invalid_argument("HoldPolicy: inner policy: expected a policy, got null");
  if (hold_steps < 0) {
    throw std::invalid_argument("HoldPolicy: hold_steps: expected >= 0, got " +
                                std::to_string(hold_steps));
  }
}

void HoldPolicy::Act(const PolicyInput& input, Eigen::Ref<Eigen::VectorXd> action) {
  if (step_ < hold_steps_) {
    ++step_;
    action.setZero();
    return;
  }
  inner_->Act(input, action);
}

void HoldPolicy::Reset() {
  step_ = 0;
  inner_->Reset();
}

}  // namespace rlnav::agents

namespace rlnav::agents {

struct ContactShield::Motion {
  double x = 0.0, y = 0.0, theta = 0.0, v = 0.0, w = 0.0;       // follower
  double lx = 0.0, ly = 0.0, ltheta = 0.0, lv = 0.0, lw = 0.0;  // leader
};

namespace {

void CheckShieldValue(bool ok, const char* field, const std::string& expected, double got) {
  if (ok) return;
  throw std::invalid_argument(std::string("ContactShield: ") + field + ": expected " + expected +
                              ", got " + std::to_string(got));
}

}  // namespace

ContactShield::ContactShield(std::unique_ptr<Policy> inner, const ContactShieldConfig& config,
                             const ShieldedFollower& follower)
    : inner_(std::move(inner)), config_(config), follower_(follower) {
  const auto finite = [](double v) { return std::isfinite(v); };
  ValidateConfig(config, "ContactShield: ");
  CheckShieldValue(finite(follower.relative_bound) && follower.relative_bound >= 0.0,
                   "relative_bound", "a finite value >= 0", follower.relative_bound);
  CheckShieldValue(finite(follower.obstacle_distance) && follower.obstacle_distance >= 0.0,
                   "obstacle_distance", "a finite value >= 0", follower.obstacle_distance);
  CheckShieldValue(finite(follower.contact_distance) && follower.contact_distance > 0.0,
                   "contact_distance", "a finite value > 0", follower.contact_distance);
  CheckShieldValue(finite(follower.control_period) && follower.control_period > 0.0,
                   "control_period", "a finite value > 0", follower.control_period);
  CheckShieldValue(finite(follower.v_max) && follower.v_max >= 0.0, "v_max", "a finite value >= 0",
                   follower.v_max);
  CheckShieldValue(finite(follower.omega_max) && follower.omega_max >= 0.0, "omega_max",
                   "a finite value >= 0", follower.omega_max);
  CheckShieldValue(finite(follower.limits.max_acceleration) && follower.limits.max_acceleration > 0,
                   "max_acceleration", "a finite value > 0", follower.limits.max_acceleration);
  CheckShieldValue(finite(follower.limits.max_angular_acceleration) &&
                       follower.limits.max_angular_acceleration > 0,
                   "max_angular_acceleration", "a finite value > 0",
                   follower.limits.max_angular_acceleration);
  CheckShieldValue(follower.slot.allFinite(), "slot", "finite values", follower.slot.norm());
}

double ContactShield::Advance(Motion* m, double a_force, double a_torque, double brake_after,
                              double duration, Checks checks,
                              std::vector<Eigen::Vector2d>* record) const {
  const bool check = checks != Checks::kNone;
  const bool moving = checks == Checks::kAll;  // the leader and the other followers too
  const double dt = config_.rollout_dt;
  const double accel = follower_.limits.max_acceleration;
  const double alpha = follower_.limits.max_angular_acceleration;
  const double leader_clear = follower_.contact_distance + config_.margin;
  const double obstacle_clear = follower_.obstacle_distance + config_.obstacle_margin;
  const int steps = std::max(1, static_cast<int>(std::lround(duration / dt)));
  const int per_period = std::max(1, static_cast<int>(std::lround(follower_.control_period / dt)));
  if (record != nullptr) record->clear();
  double slack = std::numeric_limits<double>::infinity();
  for (int k = 0; k < steps; ++k) {
    const bool brake = k * dt >= brake_after - 1e-9;
    const double f = brake ? std::clamp(-m->v / (accel * dt), -1.0, 1.0) : a_force;
    m->v += f * accel * dt;
    if (follower_.v_max > 0.0) m->v = std::clamp(m->v, -follower_.v_max, follower_.v_max);
    m->w += a_torque * alpha * dt;
    if (follower_.omega_max > 0.0) {
      m->w = std::clamp(m->w, -follower_.omega_max, follower_.omega_max);
    }
    m->theta += m->w * dt;
    m->x += m->v * std::cos(m->theta) * dt;
    m->y += m->v * std::sin(m->theta) * dt;
    m->ltheta += m->lw * dt;
    m->lx += m->lv * std::cos(m->ltheta) * dt;
    m->ly += m->lv * std::sin(m->ltheta) * dt;
    if (!check && record == nullptr) continue;
    // Where the follower is in the leader's frame at this instant (what the board shares).
    const double c = std::cos(m->ltheta), s = std::sin(m->ltheta);
    const double rx = m->x - m->lx, ry = m->y - m->ly;
    const Eigen::Vector2d q(c * rx + s * ry, -s * rx + c * ry);
    if (record != nullptr) record->push_back(q);
    if (!check) continue;
    if (moving && board_ != nullptr) {
      for (std::size_t j = 0; j < board_->paths_.size(); ++j) {
        const ShieldBoard::Path& other = board_->paths_[j];
        if (static_cast<int>(j) == board_index_ || other.step < 0 || other.step > step_ ||
            step_ - other.step > 1) {
          continue;  // itself, nothing shared yet, or older than the previous step
        }
        const auto index = static_cast<std::size_t>(k + (step_ - other.step) * per_period);
        if (index >= other.points.size()) continue;
        slack = std::min(slack, (q - other.points[index]).norm() -
                                    (follower_.radius + other.radius + config_.margin));
      }
    }
    if (moving && leader_in_range_) {
      slack = std::min(slack, std::hypot(m->lx - m->x, m->ly - m->y) - leader_clear);
    }
    if (follower_.relative_bound > 0.0) {
      // The slot error in the follower frame against the relative bound (|x_rel|, |y_rel|).
      const double sx = m->lx + c * follower_.slot.x() - s * follower_.slot.y() - m->x;
      const double sy = m->ly + s * follower_.slot.x() + c * follower_.slot.y() - m->y;
      const double fc = std::cos(m->theta), fs = std::sin(m->theta);
      const double x_rel = fc * sx + fs * sy, y_rel = -fs * sx + fc * sy;
      slack = std::min(slack, follower_.relative_bound - config_.bound_margin -
                                  std::max(std::abs(x_rel), std::abs(y_rel)));
    }
    for (const Eigen::Vector3d& plane : planes_) {
      slack = std::min(slack, plane[2] - plane[0] * m->x - plane[1] * m->y - obstacle_clear);
    }
  }
  return slack;
}

double ContactShield::Slack(const Motion& now, double a_force, double a_torque, bool brake) const {
  // Held over the horizon against everything; then, for what stands still (the obstacles and the
  // bound), applied for one control period and braked to rest: an action whose stop is unsafe is
  // refused before the follower is too fast to stop in time.
  Motion held = now;
  const double moving = Advance(&held, a_force, a_torque, brake ? 0.0 : kNever, config_.horizon,
                                Checks::kAll, nullptr);
  Motion stopped = now;
  stopped.lv = 0.0;  // the bound moves with the leader; here the follower's own stop is checked
  stopped.lw = 0.0;
  const double period = brake ? 0.0 : follower_.control_period;
  const double stop = period + (std::abs(now.v) + follower_.limits.max_acceleration * period) /
                                   follower_.limits.max_acceleration;
  return std::min(moving, Advance(&stopped, a_force, a_torque, period, stop + config_.rollout_dt,
                                  Checks::kStatic, nullptr));
}

void ContactShield::Act(const PolicyInput& input, Eigen::Ref<Eigen::VectorXd> action) {
  if (!inner_) {
    throw std::logic_error(
        "ContactShield::Act: no inner policy (a filter-only shield): use Filter");
  }
  CheckSizes(input, action, 10, "ContactShield");
  inner_->Act(input, action);
  Filter(input, action);
}

void ContactShield::Filter(const PolicyInput& input, Eigen::Ref<Eigen::VectorXd> action) {
  CheckSizes(input, action, 10, "ContactShield");
  const auto& o = input.observation;
  const double vf = o[2], wf = o[3], sin_rel = o[4], cos_rel = o[5], vl = o[8], wl = o[9];
  const double dx = follower_.slot.x(), dy = follower_.slot.y();
  Motion now;
  now.v = vf;
  now.w = wf;
  now.ltheta = std::atan2(sin_rel, cos_rel);
  now.lv = vl;
  now.lw = wl;
  if (has_previous_) {
    // (x_g, y_g) is the previous step's error: the leader relative to the follower then, moved
    // on by one control period with that step's speeds and action, in today's follower frame.
    const double ps = previous_[4], pc = previous_[5];
    Motion back;
    back.v = previous_[0];
    back.w = previous_[1];
    back.lx = o[0] - (pc * dx - ps * dy);
    back.ly = o[1] - (ps * dx + pc * dy);
    back.ltheta = std::atan2(ps, pc);
    back.lv = previous_[2];
    back.lw = previous_[3];
    Advance(&back, previous_action_[0], previous_action_[1], kNever, follower_.control_period,
            Checks::kNone, nullptr);
    const double cx = back.lx - back.x, cy = back.ly - back.y;
    const double c = std::cos(back.theta), s = std::sin(back.theta);
    now.lx = c * cx + s * cy;
    now.ly = -s * cx + c * cy;
  } else {
    // At reset the observation's error is the current one.
    now.lx = o[0] - (cos_rel * dx - sin_rel * dy);
    now.ly = o[1] - (sin_rel * dx + cos_rel * dy);
  }
  leader_in_range_ = std::hypot(now.lx, now.ly) <= config_.range;
  // Each obstacle within range as the half-plane beyond its nearest boundary point (the edge
  // reading is the current step's, in the follower frame): n . p <= d, n the unit vector to it.
  planes_.clear();
  if (config_.avoid_obstacles && input.edges != nullptr) {
    const EdgeMatrix& rows = input.edges->rows;
    const Eigen::Index present = std::min<Eigen::Index>(input.edges->num_present, rows.rows());
    for (Eigen::Index r = rows.rows() - present; r < rows.rows(); ++r) {
      const double length = std::hypot(rows(r, 0), rows(r, 1));
      if (!(rows(r, 2) > 0.0 && rows(r, 2) <= config_.range && length > 1e-9)) continue;
      planes_.emplace_back(rows(r, 0) / length, rows(r, 1) / length, rows(r, 2));
    }
  }
  const bool finite = std::isfinite(action[0]) && std::isfinite(action[1]);
  const double af = finite ? std::clamp(action[0], -1.0, 1.0) : 0.0;
  const double at = finite ? std::clamp(action[1], -1.0, 1.0) : 0.0;
  bool chosen_brake = false;
  if (finite && (leader_in_range_ || !planes_.empty() || board_ != nullptr ||
                 follower_.relative_bound > 0.0)) {
    if (Slack(now, af, at, false) < 0.0) {
      bool best_safe = false;
      double best_score = -std::numeric_limits<double>::infinity();
      double best_f = af, best_t = at;
      bool best_brake = false;
      const auto consider = [&](double f, double t, bool brake) {
        const double slack = Slack(now, f, t, brake);
        const double command =
            brake ? std::clamp(-vf / (follower_.limits.max_acceleration * follower_.control_period),
                               -1.0, 1.0)
                  : f;
        const bool safe = slack >= 0.0;
        const double cost = (command - af) * (command - af) + (t - at) * (t - at);
        const double score = safe ? -cost : slack;
        if ((safe && !best_safe) || (safe == best_safe && score > best_score)) {
          best_safe = safe;
          best_score = score;
          best_f = command;
          best_t = t;
          best_brake = brake;
        }
      };
      for (double f : {-1.0, -0.5, 0.0, 0.5, 1.0})
        for (double t : {-1.0, 0.0, 1.0})
          consider(f, t, false);
      for (double t : {-1.0, 0.0, 1.0})
        consider(0.0, t, true);
      action[0] = best_f;
      action[1] = best_t;
      chosen_brake = best_brake;
      ++interventions_;
    }
  }
  // The action as the env applies it (clipped; a non-finite one is refused there, taken as 0).
  const bool now_finite = std::isfinite(action[0]) && std::isfinite(action[1]);
  previous_action_[0] = now_finite ? std::clamp(action[0], -1.0, 1.0) : 0.0;
  previous_action_[1] = now_finite ? std::clamp(action[1], -1.0, 1.0) : 0.0;
  if (board_ != nullptr) {
    // Share the path of the action returned, for the other followers' shields.
    ShieldBoard::Path& own = board_->paths_[static_cast<std::size_t>(board_index_)];
    Motion path = now;
    Advance(&path, previous_action_[0], previous_action_[1], chosen_brake ? 0.0 : kNever,
            config_.horizon, Checks::kNone, &own.points);
    own.step = step_;
    own.radius = follower_.radius;
  }
  ++step_;
  previous_ << vf, wf, vl, wl, sin_rel, cos_rel;
  has_previous_ = true;
}

void ContactShield::JoinBoard(std::shared_ptr<ShieldBoard> board, int index) {
  if (!board || index < 0 || index >= static_cast<int>(board->paths_.size())) {
    throw std::invalid_argument("ContactShield::JoinBoard: expected a board and an index in [0, " +
                                std::to_string(board ? board->paths_.size() : 0) + "), got " +
                                std::to_string(index));
  }
  board_ = std::move(board);
  board_index_ = index;
}

ShieldBoard::ShieldBoard(int followers) {
  if (followers < 1) {
    throw std::invalid_argument("ShieldBoard: followers: expected >= 1, got " +
                                std::to_string(followers));
  }
  paths_.resize(static_cast<std::size_t>(followers));
}

void ContactShield::Reset() {
  step_ = 0;
  if (board_ != nullptr) board_->paths_[static_cast<std::size_t>(board_index_)] = {};
  has_previous_ = false;
  previous_action_.setZero();
  if (inner_) inner_->Reset();
}

ShieldedFollower FollowerModel(const EnvBase& env, int agent) {
  const EnvSpec& spec = env.spec();
  const int robot = spec.AgentRobot(agent);
  const RobotSpec& r = spec.robots[static_cast<std::size_t>(robot)];
  if (r.role != RobotRole::kFollower || r.leader < 0) {
    throw std::invalid_argument("follower_shield: agent " + std::to_string(agent) + " ('" + r.name +
                                "') is not a follower with a leader");
  }
  const World* world = env.world();
  if (world == nullptr) {
    throw std::invalid_argument("follower_shield: env '" + spec.name + "' has no world");
  }
  const RobotConfig& self = world->config().robots[static_cast<std::size_t>(robot)];
  const RobotConfig& leader = world->config().robots[static_cast<std::size_t>(r.leader)];
  ShieldedFollower f;
  f.slot = r.slot;
  f.contact_distance = self.radius + leader.radius;
  f.radius = self.radius;
  // obstacle_distance and relative_bound keep their defaults (the follower reward's, SPEC §5),
  // which the env does not expose: a caller with the env's config sets them.
  f.control_period = spec.control_period;
  f.v_max = self.v_max;
  f.omega_max = self.omega_max;
  f.limits.max_acceleration = self.force_max / self.mass;
  f.limits.max_angular_acceleration = self.torque_max / self.inertia;
  return f;
}

std::unique_ptr<ContactShield> ShieldFollower(std::unique_ptr<Policy> inner, const EnvBase& env,
                                              int agent, const ContactShieldConfig& config) {
  return std::make_unique<ContactShield>(std::move(inner), config, FollowerModel(env, agent));
}

}  // namespace rlnav::agents
