#include "rlnav/env/world.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include <btBulletDynamicsCommon.h>

static_assert(sizeof(btScalar) == sizeof(double),
              "rlnav needs Bullet in double precision (BT_USE_DOUBLE_PRECISION)");

namespace rlnav {
namespace {

// Collision groups: obstacles never need to be paired with each other.
constexpr int kRobotGroup = 1;
constexpr int kObstacleGroup = 2;
constexpr double kBodyHeight = 0.1;  // m, thickness of the extruded discs and boxes

void NoProfileEnter(const char*) {}
void NoProfileLeave() {}

// Bullet's built-in profiler keeps global timers and costs time on every internal step; rlnav
// measures itself, so the zones are replaced by no-ops once per process.
void DisableBulletProfiler() {
  static std::once_flag once;
  std::call_once(once, [] {
    btSetCustomEnterProfileZoneFunc(&NoProfileEnter);
    btSetCustomLeaveProfileZoneFunc(&NoProfileLeave);
  });
}

// Bullet's pipeline with three of its steps cut to what they compute for rlnav's bodies (World
// builds every body: no damping, no additional damping, no CCD threshold, no gyroscopic flag).
// Each cut runs only when its condition holds and hands over to Bullet's own code otherwise; the
// results are bit-identical to Bullet's (WorldTest.ShortcutsStepBitIdenticallyToStockBullet).
// Measured with perf on bench/vector_env_bench navigation/step, they were a third of a step:
// - createPredictiveContacts: Bullet integrates every body's transform to test it against the
//   body's CCD motion threshold and, with no threshold set, throws the result away.
// - predictUnconstraintMotion: Bullet damps every velocity by pow(1 - damping, h), exactly 1 for
//   zero damping. (A body's additional damping cannot be read back; World never sets it.)
// - solveGroup of an island without contacts or joints: the sequential-impulse solver copies each
//   body into its pool, iterates over no constraint and writes back v + F h / m and w + I^-1 T h.
//   That write-back is done here directly, with the same operations in the same order.
class DynamicsWorld final : public btDiscreteDynamicsWorld {
 public:
  DynamicsWorld(btDispatcher* dispatcher, btBroadphaseInterface* broadphase,
                btConstraintSolver* solver, btCollisionConfiguration* config, bool shortcuts)
      : btDiscreteDynamicsWorld(dispatcher, broadphase, solver, config), shortcuts_(shortcuts) {}

 protected:
  void createPredictiveContacts(btScalar h) override {
    if (!shortcuts_ || AnyCcdThreshold()) {
      btDiscreteDynamicsWorld::createPredictiveContacts(h);
      return;
    }
    releasePredictiveContacts();
    for (int i = 0; i < m_nonStaticRigidBodies.size(); ++i)
      m_nonStaticRigidBodies[i]->setHitFraction(1.0);
  }

  void predictUnconstraintMotion(btScalar h) override {
    if (!shortcuts_) {
      btDiscreteDynamicsWorld::predictUnconstraintMotion(h);
      return;
    }
    for (int i = 0; i < m_nonStaticRigidBodies.size(); ++i) {
      btRigidBody* body = m_nonStaticRigidBodies[i];
      if (body->isStaticOrKinematicObject()) continue;
      if (body->getLinearDamping() != 0 || body->getAngularDamping() != 0) body->applyDamping(h);
      body->predictIntegratedTransform(h, body->getInterpolationWorldTransform());
    }
  }

 private:
  bool AnyCcdThreshold() const {
    for (int i = 0; i < m_nonStaticRigidBodies.size(); ++i)
      if (m_nonStaticRigidBodies[i]->getCcdSquareMotionThreshold() != 0) return true;
    return false;
  }

  bool shortcuts_;
};

class ConstraintSolver final : public btSequentialImpulseConstraintSolver {
 public:
  explicit ConstraintSolver(bool shortcuts) : shortcuts_(shortcuts) {}

  btScalar solveGroup(btCollisionObject** bodies, int num_bodies, btPersistentManifold** manifolds,
                      int num_manifolds, btTypedConstraint** constraints, int num_constraints,
                      const btContactSolverInfo& info, btIDebugDraw* draw,
                      btDispatcher* dispatcher) override {
    if (!shortcuts_ || num_manifolds != 0 || num_constraints != 0 || !Free(bodies, num_bodies)) {
      return btSequentialImpulseConstraintSolver::solveGroup(
          bodies, num_bodies, manifolds, num_manifolds, constraints, num_constraints, info, draw,
          dispatcher);
    }
    const btScalar h = info.m_timeStep;
    const btVector3 no_delta(0, 0, 0);  // the solver's velocity change, none without constraints
    for (int i = 0; i < num_bodies; ++i) {
      btRigidBody* body = btRigidBody::upcast(bodies[i]);
      const btVector3 force_impulse = body->getTotalForce() * body->getInvMass() * h;
      const btVector3 torque_impulse =
          body->getTotalTorque() * body->getInvInertiaTensorWorld() * h;
      body->setLinearVelocity((body->getLinearVelocity() + no_delta) + force_impulse);
      body->setAngularVelocity((body->getAngularVelocity() + no_delta) + torque_impulse);
      body->setCompanionId(-1);
    }
    return 0;
  }

 private:
  // Every body dynamic, with no gyroscopic term: what the write-back above covers.
  static bool Free(btCollisionObject** bodies, int n) {
    constexpr int kGyroscopic = BT_ENABLE_GYROSCOPIC_FORCE_EXPLICIT |
                                BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_WORLD |
                                BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_BODY;
    for (int i = 0; i < n; ++i) {
      const btRigidBody* body = btRigidBody::upcast(bodies[i]);
      if (body == nullptr || body->getInvMass() == 0 || (body->getFlags() & kGyroscopic) != 0)
        return false;
    }
    return true;
  }

  bool shortcuts_;
};

double Clip(double a) {
  return std::clamp(a, -1.0, 1.0);
}

}  // namespace

struct World::Impl {
  // Infrastructure, created once and kept across resets so that its internal pools are already
  // grown when the next episode steps (nothing allocates per step after the first episode).
  std::unique_ptr<btDefaultCollisionConfiguration> collision_config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<ConstraintSolver> solver;
  std::unique_ptr<DynamicsWorld> world;

  struct Robot {
    std::unique_ptr<btCollisionShape> shape;
    std::unique_ptr<btRigidBody> body;
    double a_force = 0.0;
    double a_torque = 0.0;
    RobotCounters counters;
    btVector3 prev_origin{0, 0, 0};  // position and heading at the start of the current substep
    btVector3 prev_heading{1, 0, 0};
  };
  struct Obstacle {
    std::unique_ptr<btCollisionShape> shape;
    std::unique_ptr<btRigidBody> body;
    ObstacleKinematics now;
  };

  WorldConfig config;
  std::vector<Robot> robots;
  std::vector<Obstacle> obstacles;
  std::vector<EdgeSensor> sensors;  // one per robot (radii may differ)
  long steps = 0;
  bool numerical_failure = false;

  explicit Impl(bool shortcuts) {
    DisableBulletProfiler();
    collision_config = std::make_unique<btDefaultCollisionConfiguration>();
    dispatcher = std::make_unique<btCollisionDispatcher>(collision_config.get());
    broadphase = std::make_unique<btDbvtBroadphase>();
    solver = std::make_unique<ConstraintSolver>(shortcuts);
    world = std::make_unique<DynamicsWorld>(dispatcher.get(), broadphase.get(), solver.get(),
                                            collision_config.get(), shortcuts);
    world->setGravity(btVector3(0, 0, 0));
    // Only robots (active) and kinematic obstacles (moved by us) need their AABBs refreshed.
    world->setForceUpdateAllAabbs(false);
  }

  ~Impl() { Clear(); }

  void Clear() {
    for (auto& o : obstacles)
      world->removeRigidBody(o.body.get());
    for (auto& r : robots)
      world->removeRigidBody(r.body.get());
    obstacles.clear();
    robots.clear();
  }

  void Build() {
    Clear();
    // Reset the broadphase and solver so that a rebuilt world steps bit-identically to a new one.
    broadphase->resetPool(dispatcher.get());
    solver->reset();

    robots.reserve(config.robots.size());
    for (const RobotConfig& rc : config.robots) {
      Robot r;
      r.shape =
          std::make_unique<btCylinderShapeZ>(btVector3(rc.radius, rc.radius, 0.5 * kBodyHeight));
      // Only I_zz acts: the angular factor (0, 0, 1) removes roll and pitch.
      const btVector3 inertia(rc.inertia, rc.inertia, rc.inertia);
      btRigidBody::btRigidBodyConstructionInfo info(rc.mass, nullptr, r.shape.get(), inertia);
      info.m_linearDamping = 0.0;
      info.m_angularDamping = 0.0;
      info.m_friction = 0.0;
      info.m_restitution = 0.0;
      info.m_startWorldTransform.setIdentity();
      info.m_startWorldTransform.setOrigin(btVector3(rc.pose.x, rc.pose.y, 0.0));
      info.m_startWorldTransform.setRotation(btQuaternion(btVector3(0, 0, 1), rc.pose.theta));
      r.body = std::make_unique<btRigidBody>(info);
      r.body->setLinearFactor(btVector3(1, 1, 0));
      r.body->setAngularFactor(btVector3(0, 0, 1));
      r.body->setActivationState(DISABLE_DEACTIVATION);
      r.body->setFlags(0);  // no gyroscopic term: rotation is about z only
      r.body->setSleepingThresholds(0.0, 0.0);
      const double c = std::cos(rc.pose.theta);
      const double s = std::sin(rc.pose.theta);
      r.body->setLinearVelocity(btVector3(rc.v0 * c, rc.v0 * s, 0.0));
      r.body->setAngularVelocity(btVector3(0, 0, rc.omega0));
      world->addRigidBody(r.body.get(), kRobotGroup, kRobotGroup | kObstacleGroup);
      robots.push_back(std::move(r));
    }

    obstacles.reserve(config.obstacles.size());
    std::vector<ObstacleGeometry> geometry;
    geometry.reserve(config.obstacles.size() + config.robots.size());
    for (const ObstacleConfig& oc : config.obstacles) {
      Obstacle o;
      if (oc.shape == ObstacleShape::kCircle) {
        o.shape =
            std::make_unique<btCylinderShapeZ>(btVector3(oc.radius, oc.radius, 0.5 * kBodyHeight));
      } else {
        o.shape = std::make_unique<btBoxShape>(
            btVector3(0.5 * oc.size.x(), 0.5 * oc.size.y(), 0.5 * kBodyHeight));
      }
      o.now = ObstacleAt(oc, config.workspace, 0.0);
      btRigidBody::btRigidBodyConstructionInfo info(0.0, nullptr, o.shape.get());
      info.m_friction = 0.0;
      info.m_startWorldTransform.setIdentity();
      info.m_startWorldTransform.setOrigin(btVector3(o.now.center.x(), o.now.center.y(), 0.0));
      info.m_startWorldTransform.setRotation(btQuaternion(btVector3(0, 0, 1), oc.yaw));
      o.body = std::make_unique<btRigidBody>(info);
      if (oc.motion != ObstacleMotion::kStatic && config.physics.obstacle_substep_sync) {
        o.body->setCollisionFlags(o.body->getCollisionFlags() |
                                  btCollisionObject::CF_KINEMATIC_OBJECT);
        o.body->setActivationState(DISABLE_DEACTIVATION);
      }
      world->addRigidBody(o.body.get(), kObstacleGroup, kRobotGroup);
      geometry.push_back(GeometryOf(oc, o.now.center));
      obstacles.push_back(std::move(o));
    }

    sensors.clear();
    for (std::size_t i = 0; i < config.robots.size(); ++i) {
      sensors.emplace_back(config.sensor, config.robots[i].radius);
      std::vector<ObstacleGeometry> g = geometry;
      if (config.sensor.robots_as_obstacles) {
        for (std::size_t k = 0; k < config.robots.size(); ++k) {
          if (k == i) continue;
          ObstacleGeometry other;
          other.shape = ObstacleShape::kCircle;
          other.radius = config.robots[k].radius;
          other.center = {config.robots[k].pose.x, config.robots[k].pose.y};
          g.push_back(other);
        }
      }
      sensors.back().SetObstacles(g);
    }
    steps = 0;
    numerical_failure = false;
  }

  double substep() const { return config.physics.control_dt / config.physics.substeps; }

  void Step() {
    if (numerical_failure) {
      ++steps;
      return;
    }
    const double h = substep();
    const double t0 = static_cast<double>(steps) * config.physics.control_dt;
    const bool substep_sync = config.physics.obstacle_substep_sync;
    if (!substep_sync) MoveObstacleBodies(t0 + 0.5 * config.physics.control_dt);
    for (int s = 0; s < config.physics.substeps; ++s) {
      if (substep_sync) MoveObstacleBodies(t0 + (s + 1) * h);
      // Force along the current heading and torque about z, re-applied every substep (SPEC §2).
      for (std::size_t i = 0; i < robots.size(); ++i) {
        Robot& r = robots[i];
        const RobotConfig& rc = config.robots[i];
        const btTransform& tf = r.body->getWorldTransform();
        const btMatrix3x3& basis = tf.getBasis();
        r.prev_heading = btVector3(basis[0][0], basis[1][0], 0.0);
        r.prev_origin = tf.getOrigin();
        r.body->applyCentralForce(r.prev_heading * (r.a_force * rc.force_max));
        r.body->applyTorque(btVector3(0, 0, r.a_torque * rc.torque_max));
      }
      world->stepSimulation(h, 0, h);
      for (std::size_t i = 0; i < robots.size(); ++i)
        NoSlip(i, h);
      if (numerical_failure) break;
    }
    const double t_end = t0 + config.physics.control_dt;
    for (std::size_t j = 0; j < obstacles.size(); ++j) {
      obstacles[j].now = ObstacleAt(config.obstacles[j], config.workspace, t_end);
    }
    ++steps;
  }

  // Places the Bullet bodies of moving obstacles at their positions at time t.
  void MoveObstacleBodies(double t) {
    for (std::size_t j = 0; j < obstacles.size(); ++j) {
      if (config.obstacles[j].motion == ObstacleMotion::kStatic) continue;
      Obstacle& o = obstacles[j];
      const Eigen::Vector2d c = ObstacleAt(config.obstacles[j], config.workspace, t).center;
      btTransform tf = o.body->getWorldTransform();
      tf.setOrigin(btVector3(c.x(), c.y(), 0.0));
      o.body->setWorldTransform(tf);
      // Static bodies are skipped by Bullet's AABB refresh; kinematic ones are refreshed anyway.
      if (!config.physics.obstacle_substep_sync) world->updateSingleAabb(o.body.get());
    }
  }

  // No-slip (Eq. 3.1) after a substep, SPEC §2: the velocity turns with the body and keeps its
  // signed speed, v <- (v . h_prev) h. Bullet pushed along h_prev (the heading at the start of the
  // substep), so v . h_prev is the speed the force produced; a projection onto the new heading
  // instead would shrink it by cos(w h) every substep and brake a turning robot. Then the optional
  // speed limits (motor saturation), and the bookkeeping of work and removed lateral speed.
  void NoSlip(std::size_t i, double h) {
    Robot& r = robots[i];
    const RobotConfig& rc = config.robots[i];
    const btTransform& tf = r.body->getWorldTransform();
    const btMatrix3x3& basis = tf.getBasis();
    const double norm = std::sqrt(basis[0][0] * basis[0][0] + basis[1][0] * basis[1][0]);
    const double ux = basis[0][0] / norm;
    const double uy = basis[1][0] / norm;
    const double pnorm = std::sqrt(r.prev_heading.x() * r.prev_heading.x() +
                                   r.prev_heading.y() * r.prev_heading.y());
    const double px = r.prev_heading.x() / pnorm;
    const double py = r.prev_heading.y() / pnorm;
    const btVector3 lin = r.body->getLinearVelocity();
    double v = lin.x() * px + lin.y() * py;
    // What contacts (or anything but the force) added across the old heading is dropped.
    const double lateral = std::abs(-lin.x() * py + lin.y() * px);
    if (rc.v_max > 0.0) v = std::clamp(v, -rc.v_max, rc.v_max);
    r.body->setLinearVelocity(btVector3(v * ux, v * uy, 0.0));
    double w = r.body->getAngularVelocity().z();
    if (rc.omega_max > 0.0) {
      // The rotation of this substep already used the unclamped rate; the next one uses this.
      const double clamped = std::clamp(w, -rc.omega_max, rc.omega_max);
      if (clamped != w) r.body->setAngularVelocity(btVector3(0, 0, clamped));
    }
    const btVector3 after = r.body->getLinearVelocity();
    RobotCounters& c = r.counters;
    c.max_lateral_removed = std::max(c.max_lateral_removed, lateral);
    c.max_lateral_residual =
        std::max(c.max_lateral_residual, std::abs(-after.x() * uy + after.y() * ux));
    const btVector3 d = tf.getOrigin() - r.prev_origin;
    c.work_force += r.a_force * rc.force_max * d.dot(r.prev_heading);
    // Bullet turned the body by exactly w h this substep (exponential map about z).
    c.work_torque += r.a_torque * rc.torque_max * w * h;
    c.path_length += d.length();
    if (!std::isfinite(tf.getOrigin().x()) || !std::isfinite(tf.getOrigin().y()) ||
        !std::isfinite(v) || !std::isfinite(w) || !std::isfinite(ux) || !std::isfinite(uy)) {
      numerical_failure = true;
    }
  }

  RobotState State(std::size_t i) const {
    const btRigidBody& b = *robots[i].body;
    const btTransform& tf = b.getWorldTransform();
    RobotState s;
    s.x = tf.getOrigin().x();
    s.y = tf.getOrigin().y();
    const double hx = tf.getBasis()[0][0];
    const double hy = tf.getBasis()[1][0];
    s.theta = WrapAngle(std::atan2(hy, hx));
    const double norm = std::sqrt(hx * hx + hy * hy);
    s.v = (b.getLinearVelocity().x() * hx + b.getLinearVelocity().y() * hy) / norm;
    s.omega = b.getAngularVelocity().z();
    return s;
  }

  void CheckRobot(int i, const char* where) const {
    if (i < 0 || i >= static_cast<int>(robots.size())) {
      throw std::invalid_argument(std::string(where) + ": robot index " + std::to_string(i) +
                                  " out of range [0, " + std::to_string(robots.size()) + ")");
    }
  }
};

namespace {
// Diagnostics only (World::constructed_count); relaxed: nothing is ordered by it.
std::atomic<long> g_worlds_constructed{0};
}  // namespace

World::World(const WorldConfig& config, BulletPipeline pipeline)
    : impl_(std::make_unique<Impl>(pipeline == BulletPipeline::kShortcuts)) {
  g_worlds_constructed.fetch_add(1, std::memory_order_relaxed);
  Reset(config);
}

long World::constructed_count() {
  return g_worlds_constructed.load(std::memory_order_relaxed);
}
World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

void World::Reset() {
  impl_->Build();
}

void World::Reset(const WorldConfig& config) {
  Validate(config);
  impl_->config = config;
  impl_->Build();
}

const WorldConfig& World::config() const {
  return impl_->config;
}
int World::num_robots() const {
  return static_cast<int>(impl_->robots.size());
}
int World::num_obstacles() const {
  return static_cast<int>(impl_->obstacles.size());
}

int World::RobotIndex(std::string_view name) const {
  for (std::size_t i = 0; i < impl_->config.robots.size(); ++i) {
    if (impl_->config.robots[i].name == name) return static_cast<int>(i);
  }
  throw std::invalid_argument("no robot named '" + std::string(name) + "'");
}

void World::SetAction(int i, double a_force, double a_torque) {
  impl_->CheckRobot(i, "World::SetAction");
  if (!std::isfinite(a_force) || !std::isfinite(a_torque)) {
    throw std::invalid_argument("World::SetAction: action must be finite, got [" +
                                std::to_string(a_force) + ", " + std::to_string(a_torque) + "]");
  }
  impl_->robots[static_cast<std::size_t>(i)].a_force = Clip(a_force);
  impl_->robots[static_cast<std::size_t>(i)].a_torque = Clip(a_torque);
}

void World::Step() {
  impl_->Step();
}

double World::time() const {
  return static_cast<double>(impl_->steps) * impl_->config.physics.control_dt;
}
long World::steps() const {
  return impl_->steps;
}

RobotState World::robot_state(int i) const {
  impl_->CheckRobot(i, "World::robot_state");
  return impl_->State(static_cast<std::size_t>(i));
}

const RobotCounters& World::robot_counters(int i) const {
  impl_->CheckRobot(i, "World::robot_counters");
  return impl_->robots[static_cast<std::size_t>(i)].counters;
}

ObstacleKinematics World::obstacle_state(int j) const {
  if (j < 0 || j >= num_obstacles()) {
    throw std::invalid_argument("World::obstacle_state: obstacle index " + std::to_string(j) +
                                " out of range");
  }
  return impl_->obstacles[static_cast<std::size_t>(j)].now;
}

bool World::numerical_failure() const {
  return impl_->numerical_failure;
}

void World::Sense(int i, EdgeReading* out) const {
  impl_->CheckRobot(i, "World::Sense");
  Impl& m = *impl_;
  EdgeSensor& sensor = m.sensors[static_cast<std::size_t>(i)];
  for (std::size_t j = 0; j < m.obstacles.size(); ++j) {
    sensor.SetCenter(static_cast<int>(j), m.obstacles[j].now.center);
  }
  if (m.config.sensor.robots_as_obstacles) {
    int slot = static_cast<int>(m.obstacles.size());
    for (std::size_t k = 0; k < m.robots.size(); ++k) {
      if (static_cast<int>(k) == i) continue;
      const RobotState s = m.State(k);
      sensor.SetCenter(slot++, Eigen::Vector2d(s.x, s.y));
    }
  }
  const RobotState s = m.State(static_cast<std::size_t>(i));
  sensor.Sense(Pose2{s.x, s.y, s.theta}, out);
}

double World::NearestRobotDistance(int i) const {
  impl_->CheckRobot(i, "World::NearestRobotDistance");
  const RobotState a = impl_->State(static_cast<std::size_t>(i));
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < impl_->robots.size(); ++k) {
    if (static_cast<int>(k) == i) continue;
    const RobotState b = impl_->State(k);
    best = std::min(best, std::hypot(a.x - b.x, a.y - b.y));
  }
  return best;
}

}  // namespace rlnav
