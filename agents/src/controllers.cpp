#include "rlnav/agents/controllers.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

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
