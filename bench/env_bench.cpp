// Physics-core benchmarks (issue: control step + sensor <= 12 us single-thread). The bare-library
// baselines run in the same process so that figures can be compared as ratios within one run.
#include <cmath>
#include <vector>

#include <benchmark/benchmark.h>
#include <btBulletDynamicsCommon.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/distance.h>

#include "rlnav/env/lidar.h"
#include "rlnav/env/world.h"
#include "rlnav/eval/fidelity.h"
#include "rlnav/eval/unicycle_reference.h"

namespace {

using namespace rlnav;

WorldConfig TenObstacles() {
  WorldConfig c;
  RobotConfig r;
  r.pose = {0.0, 0.0, 0.3};
  c.robots.push_back(r);
  for (int i = 0; i < 10; ++i) {
    ObstacleConfig o;
    const double a = 0.628 * i;
    o.center = {5.0 * std::cos(a), 5.0 * std::sin(a)};
    o.radius = 0.2 + 0.06 * i;
    if (i % 2 == 0) {
      o.motion = ObstacleMotion::kLinear;
      o.velocity = {0.1 * std::sin(a), 0.1 * std::cos(a)};
    }
    c.obstacles.push_back(o);
  }
  return c;
}

void Drive(World& w, long k) {
  double af, at;
  MixedProfileAction(static_cast<int>(k % 300), &af, &at);
  w.SetAction(0, af, at);
}

void ControlSteps(benchmark::State& state, BulletPipeline pipeline) {
  World world(TenObstacles(), pipeline);
  long k = 0;
  for (auto _ : state) {
    if (k % 300 == 0) world.Reset();
    Drive(world, k++);
    world.Step();
    benchmark::DoNotOptimize(world.robot_state(0).x);
  }
}

void BM_ControlStep(benchmark::State& state) {
  ControlSteps(state, BulletPipeline::kShortcuts);
}
BENCHMARK(BM_ControlStep)->Name("control_step/1robot_10obstacles");

// The same with Bullet's classes as shipped (BulletPipeline::kStock): what World's shortcuts save.
void BM_ControlStepStockBullet(benchmark::State& state) {
  ControlSteps(state, BulletPipeline::kStock);
}
BENCHMARK(BM_ControlStepStockBullet)->Name("control_step/1robot_10obstacles/stock_bullet");

void BM_Sense(benchmark::State& state) {
  World world(TenObstacles());
  EdgeReading reading;
  for (auto _ : state) {
    world.Sense(0, &reading);
    benchmark::DoNotOptimize(reading.d_min);
  }
}
BENCHMARK(BM_Sense)->Name("sensor/10obstacles");

// The range sensor (rlnav/env/lidar.h) beside the edge sensor, in the same world: 64 rays over
// the full circle, cast in closed form against the 10 obstacles (issue 26's goal: <= 5 us).
void BM_Lidar(benchmark::State& state) {
  World world(TenObstacles());
  LidarConfig config;
  config.rays = static_cast<int>(state.range(0));
  config.angle_min = -std::acos(-1.0);
  config.angle_max = std::acos(-1.0) * (1.0 - 2.0 / config.rays);
  LidarScan scan;
  for (auto _ : state) {
    CastLidar(world, 0, config, &scan);
    benchmark::DoNotOptimize(scan.ranges.data());
  }
}
BENCHMARK(BM_Lidar)->Name("lidar/10obstacles")->Arg(64)->Arg(360);

void BM_StepPlusSense(benchmark::State& state) {
  World world(TenObstacles());
  EdgeReading reading;
  long k = 0;
  for (auto _ : state) {
    if (k % 300 == 0) world.Reset();
    Drive(world, k++);
    world.Step();
    world.Sense(0, &reading);
    benchmark::DoNotOptimize(reading.d_min);
  }
}
BENCHMARK(BM_StepPlusSense)->Name("control_step_plus_sensor/1robot_10obstacles");

void BM_Rk4(benchmark::State& state) {
  UnicycleState s;
  s << 0.0, 0.0, 0.0, 0.5, 0.2;
  const UnicycleParams p;
  for (auto _ : state) {
    s = Rk4Integrate(s, 0.3, 0.001, 0.1, 10, p);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_Rk4)->Name("rk4_reference/10substeps");

// Bare libraries: one planar Bullet body, 10 substeps with lateral-velocity removal, nothing else;
// then the same plus 10 FCL sphere-cylinder distances through fcl::distance.
struct Bare {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  btCylinderShapeZ shape{btVector3(0.1, 0.1, 0.05)};
  btRigidBody body{btRigidBody::btRigidBodyConstructionInfo(1.0, nullptr, &shape,
                                                            btVector3(0.005, 0.005, 0.005))};
  Bare() {
    world.setGravity(btVector3(0, 0, 0));
    body.setLinearFactor(btVector3(1, 1, 0));
    body.setAngularFactor(btVector3(0, 0, 1));
    body.setActivationState(DISABLE_DEACTIVATION);
    world.addRigidBody(&body);
  }
  ~Bare() { world.removeRigidBody(&body); }
  void Step() {
    for (int s = 0; s < 10; ++s) {
      const btMatrix3x3& b = body.getWorldTransform().getBasis();
      const btVector3 h(b[0][0], b[1][0], 0);
      body.applyCentralForce(h * 0.3);
      body.applyTorque(btVector3(0, 0, 0.001));
      world.stepSimulation(0.01, 0, 0.01);
      const btVector3 v = body.getLinearVelocity();
      const btMatrix3x3& b2 = body.getWorldTransform().getBasis();
      const btVector3 h2(b2[0][0], b2[1][0], 0);
      body.setLinearVelocity(h2 * v.dot(h2));
    }
  }
};

void BM_BareBullet(benchmark::State& state) {
  Bare bare;
  for (auto _ : state) {
    bare.Step();
    benchmark::DoNotOptimize(bare.body.getWorldTransform());
  }
}
BENCHMARK(BM_BareBullet)->Name("baseline/bare_bullet_10substeps");

void BM_BareBulletFcl(benchmark::State& state) {
  Bare bare;
  auto robot = std::make_shared<fcl::Sphered>(0.1);
  std::vector<fcl::CollisionObjectd> objects;
  fcl::CollisionObjectd robot_object(robot);
  for (int i = 0; i < 10; ++i) {
    auto cyl = std::make_shared<fcl::Cylinderd>(0.2 + 0.06 * i, 1.0);
    fcl::Transform3d tf = fcl::Transform3d::Identity();
    tf.translation() << 5.0 * std::cos(0.628 * i), 5.0 * std::sin(0.628 * i), 0.0;
    objects.emplace_back(cyl, tf);
  }
  fcl::DistanceRequestd request;
  fcl::DistanceResultd result;
  for (auto _ : state) {
    bare.Step();
    const btVector3& p = bare.body.getWorldTransform().getOrigin();
    fcl::Transform3d tf = fcl::Transform3d::Identity();
    tf.translation() << p.x(), p.y(), 0.0;
    robot_object.setTransform(tf);
    double sum = 0.0;
    for (auto& o : objects) {
      result.clear();
      sum += fcl::distance(&robot_object, &o, request, result);
    }
    benchmark::DoNotOptimize(sum);
  }
}
BENCHMARK(BM_BareBulletFcl)->Name("baseline/bare_bullet_10substeps_plus_10_fcl_distances");

}  // namespace

BENCHMARK_MAIN();
