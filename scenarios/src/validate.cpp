// Validate(Scenario): every section against its schema, then the rules across sections and against
// the world (CheckStartPose). Reads no file and builds nothing.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>

#include "messages.h"
#include "rlnav/io/text.h"
#include "rlnav/scenarios/scenario.h"

namespace rlnav {
namespace {

using internal::Fail;
using internal::Number;
using internal::Under;

// The rows the nearest-rows encoder keeps against the world's sensor (the section's own ranges are
// its schema's).
void CheckEncoderRows(const Scenario& s) {
  if (s.kind() == EnvKind::kNavigation || s.encoder.kind != EncoderSpec::Kind::kNearestRows) return;
  const int input_rows = s.world().sensor.max_rows;
  if (s.encoder.rows < 1 || s.encoder.rows > input_rows) {
    Fail("encoder.rows",
         "expected 1 <= rows <= input_rows (world.sensor.max_rows = " + std::to_string(input_rows) +
             "), got " + std::to_string(s.encoder.rows));
  }
}

// The start curriculum (training.curriculum_*) is the leader env's, inside its start disc.
void CheckCurriculum(const Scenario& s) {
  const agents::TrainerConfig& t = s.training.trainer;
  if (t.curriculum_episodes <= 0) return;
  const auto* leader = std::get_if<LeaderConfig>(&s.config);
  if (leader == nullptr) {
    Fail("training.curriculum_episodes",
         "the start curriculum is for env 'leader', this scenario's env is '" +
             std::string(ToString(s.kind())) + "'");
  }
  const double from = t.curriculum_start_radius;
  if (!(from > leader->start_min_goal_distance && from <= leader->start_radius)) {
    Fail("training.curriculum_start_radius",
         "expected in (config.start_min_goal_distance, config.start_radius] = (" +
             Number(leader->start_min_goal_distance) + ", " + Number(leader->start_radius) +
             "] while curriculum_episodes > 0, got " + Number(from));
  }
}

// Each fixed start against the world (the section's own ranges are its schema's).
void CheckEvaluationStarts(const Scenario& s) {
  const EvaluationSpec& e = s.evaluation;
  if (e.starts.empty()) return;
  const WorldConfig& world = s.world();
  const double radius = world.robots.empty() ? 0.0 : world.robots[0].radius;
  for (std::size_t i = 0; i < e.starts.size(); ++i) {
    Under("evaluation.starts[" + std::to_string(i) + "]", "",
          [&] { CheckStartPose(world, radius, e.starts[i]); });
  }
}

}  // namespace

void CheckStartPose(const WorldConfig& world, double robot_radius, const Pose2& p) {
  const Eigen::Vector2d bound = world.workspace.half_extent;
  const auto pose = [&] {
    return "[" + Number(p.x) + ", " + Number(p.y) + ", " + Number(p.theta) + "]";
  };
  if (!(std::abs(p.x) < bound.x() && std::abs(p.y) < bound.y() && std::isfinite(p.theta))) {
    throw std::invalid_argument("expected a finite pose inside the workspace (|x| < " +
                                Number(bound.x()) + ", |y| < " + Number(bound.y()) + "), got " +
                                pose());
  }
  const Eigen::Vector2d q(p.x, p.y);
  for (std::size_t i = 0; i < world.obstacles.size(); ++i) {
    const ObstacleConfig& o = world.obstacles[i];
    double distance = 0.0;  // from the robot's centre to the obstacle's outline (0 inside)
    if (o.shape == ObstacleShape::kCircle) {
      distance = std::max(0.0, (q - o.center).norm() - o.radius);
    } else {
      // The point in the box frame, then its distance to the axis-aligned half-size box.
      const Eigen::Vector2d d = q - o.center;
      const double c = std::cos(o.yaw), s = std::sin(o.yaw);
      const Eigen::Vector2d local(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
      const Eigen::Vector2d out = (local.cwiseAbs() - 0.5 * o.size).cwiseMax(0.0);
      distance = out.norm();
    }
    if (distance <= robot_radius) {
      throw std::invalid_argument("expected a start clear of the obstacles, got " + pose() +
                                  ", which overlaps obstacles[" + std::to_string(i) +
                                  "] at t = 0 (robot radius " + Number(robot_radius) + " m)");
    }
  }
}

void Validate(const Scenario& s) {
  if (s.name.empty()) Fail("name", "expected a non-empty name");
  // Written into file names, metrics.json and metrics.md; a YAML file's are checked as it is read,
  // a name from the file's stem or from code here.
  for (const auto& [key, text] :
       {std::pair{"name", &s.name}, std::pair{"description", &s.description}}) {
    if (FindInvalidUtf8(*text) != std::string::npos) {
      Fail(key, "expected UTF-8 text, got " + QuoteExcerpt(*text));
    }
  }
  // Each section against its schema, then the rules across sections.
  const EnvKind kind = s.kind();
  ValidateConfig(s.evaluation, "evaluation.", kind);
  CheckEvaluationStarts(s);
  CheckEncoderRows(s);
  if (kind != EnvKind::kNavigation) ValidateConfig(s.encoder, "encoder.");
  ValidateConfig(s.agent, "agent.");
  ValidateConfig(s.training, "training.", kind);
  CheckCurriculum(s);
  ValidateConfig(s.leader_policy, "leader_policy.");
  if (s.follower_shield.enabled) ValidateConfig(s.follower_shield, "follower_shield.");
  std::visit([](const auto& c) { ValidateConfig(c, "config."); }, s.config);
}

}  // namespace rlnav
