// The physical world: Bullet rigid-body unicycle robots among kinematic obstacles (SPEC §1-§3).
#pragma once

#include <memory>
#include <string_view>

#include <Eigen/Core>

#include "rlnav/env/config.h"
#include "rlnav/env/edge_sensor.h"
#include "rlnav/env/obstacle_motion.h"

namespace rlnav {

/// Observable state of one robot.
struct RobotState {
  double x = 0.0;      ///< m
  double y = 0.0;      ///< m
  double theta = 0.0;  ///< rad, wrapped to (-pi, pi]
  double v = 0.0;      ///< m/s, signed speed along the heading
  double omega = 0.0;  ///< rad/s
};

/// Bookkeeping of one robot since the last reset, for fidelity checks.
struct RobotCounters {
  double work_force = 0.0;   ///< J, sum over substeps of F * (heading . displacement)
  double work_torque = 0.0;  ///< J, sum over substeps of T * heading change
  /// m/s, largest speed across the substep's start heading removed by the no-slip step in one
  /// substep (zero up to rounding unless a contact pushed the robot sideways)
  double max_lateral_removed = 0.0;
  /// m/s, largest lateral speed left after the no-slip step (zero up to rounding)
  double max_lateral_residual = 0.0;
  double path_length = 0.0;  ///< m
};

/// How a World drives Bullet. Both give bit-identical results (WorldTest checks it on contacts,
/// moving obstacles and robots pushing each other); the stock pipeline is there to check that.
enum class BulletPipeline {
  /// Bullet's btDiscreteDynamicsWorld and btSequentialImpulseConstraintSolver with the work that
  /// computes nothing for rlnav's bodies skipped (no CCD, no damping; the solver's pass over an
  /// island without contacts): a quarter to a third less time per control step (env_bench
  /// control_step rows, stock_bullet against the default).
  kShortcuts,
  /// Bullet's classes exactly as it ships them.
  kStock,
};

/// Owns every Bullet object of one simulation. Robots are dynamic bodies driven by a force along
/// their heading and a torque about z, whose velocity is turned with the body after every substep
/// keeping its signed speed (no-slip, Eq. 3.1, 3.3, SPEC §2); obstacles are kinematic bodies
/// following closed-form motions.
class World {
 public:
  /// Validates and builds. Throws std::invalid_argument on a bad config.
  explicit World(const WorldConfig& config, BulletPipeline pipeline = BulletPipeline::kShortcuts);
  ~World();
  World(World&&) noexcept;
  World& operator=(World&&) noexcept;

  /// Rebuilds every body from the stored config (time back to 0, actions to 0).
  void Reset();
  /// Replaces the config, then rebuilds.
  void Reset(const WorldConfig& config);

  const WorldConfig& config() const;
  int num_robots() const;
  int num_obstacles() const;
  /// Index of the robot called `name`; throws std::invalid_argument if there is none.
  int RobotIndex(std::string_view name) const;

  /// Sets the normalised action of robot `i`: a_force, a_torque in [-1, 1] (clipped), held until
  /// changed. Force = a_force * force_max along the heading, torque = a_torque * torque_max.
  void SetAction(int i, double a_force, double a_torque);
  /// Advances one control step: `substeps` fixed Bullet steps of control_dt / substeps.
  void Step();

  double time() const;  ///< s since reset
  long steps() const;   ///< control steps since reset
  RobotState robot_state(int i) const;
  const RobotCounters& robot_counters(int i) const;
  ObstacleKinematics obstacle_state(int j) const;
  /// True once any robot's state became non-finite; the world then stops integrating.
  bool numerical_failure() const;

  /// Reads the edge sensor of robot `i` (obstacles, and other robots if robots_as_obstacles).
  void Sense(int i, EdgeReading* out) const;
  /// Smallest centre distance between robot `i` and any other robot (m); +infinity if alone.
  double NearestRobotDistance(int i) const;

  /// Worlds constructed in this process so far (each builds a Bullet dynamics world). A
  /// diagnostic: the tests use it to check that building a scenario builds one world.
  static long constructed_count();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rlnav
