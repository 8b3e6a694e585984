// Moving obstacles on both backends: a massive wall moving at u into a free elastic ball (no
// gravity, no node restitution) sends the ball off at between u and 2u — the contact response
// works on the velocity relative to the obstacle, and the ball's gas and springs give back the
// compression (an elastic body off an infinitely heavy wall leaves at 2u) — on the native backend
// and on Bullet's kinematic bodies; a fast thin moving slab is caught by the native sweep, and
// the monitor sees a node it runs over.

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "geometry/generators.hpp"
#include "scene/moving_obstacles.hpp"
#include "scene/obstacle_field.hpp"
#include "sim/material_monitor.hpp"
#include "sim/measured_step.hpp"
#include "sim/simulator_factory.hpp"
#include "sim/soft_body_model.hpp"
#include "softplan/base/result.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan {
namespace {

constexpr double kDt = 1.0 / 1000.0;

// A 162-node ball of R = 0.2 m at rest at x = 0.5, and a wall (x half-thickness `half`) at
// x = 0 moving at +u along x from t = 0.
Scene pushed_ball_scene(double u, double half) {
  Scene scene;
  scene.source_path = "<moving wall>";
  scene.world.bounds = {{-3, -3, -3}, {5, 3, 3}};
  scene.world.gravity = {0, 0, 0};
  scene.body.mesh = make_icosphere(2, 0.2);
  scene.body.position = {0.5, 0, 0};
  scene.body.mass = 0.5;
  scene.body.stiffness = 400.0;
  scene.body.gas_amount = 4.0;
  scene.body.friction = 0.0;
  scene.body.restitution = 0.0;
  Obstacle wall;
  wall.kind = ObstacleKind::kBox;
  wall.name = "wall";
  wall.half_extents = {half, 0.6, 0.6};
  wall.motion.kind = MotionKind::kLinear;
  wall.motion.velocity = {u, 0, 0};
  scene.obstacles = {wall};
  scene.simulation.dt = kDt;
  return scene;
}

Vec3 centroid_velocity(const Simulator& sim) {
  Vec3 v;
  const SoftBodyModel& m = sim.model();
  for (std::size_t i = 0; i < m.node_count(); ++i) v += sim.velocities()[i] * m.masses[i];
  return v / m.total_mass;
}

std::unique_ptr<Simulator> make(const std::string& backend, const Scene& scene) {
  Result<std::unique_ptr<Simulator>> sim = make_scene_simulator(backend, scene);
  EXPECT_TRUE(sim.ok()) << (sim.ok() ? "" : sim.diagnostics()[0].to_string());
  return sim.ok() ? std::move(sim).value() : nullptr;
}

class MovingWallTest : public ::testing::TestWithParam<std::string> {};

// After the wall has caught up (0.3 m gap at 1 m/s) and hit it, the ball moves faster than the
// wall (the wall is behind it) and at most 2u (plus 2% for the spring damping's sign), straight
// along x, and no node is behind the wall's face.
TEST_P(MovingWallTest, PushesAFreeBallAlong) {
  const double u = 1.0;
  const Scene scene = pushed_ball_scene(u, 0.05);
  const std::unique_ptr<Simulator> sim = make(GetParam(), scene);
  ASSERT_NE(sim, nullptr);
  for (int k = 0; k < 800; ++k) ASSERT_TRUE(sim->step(kDt).ok()) << k;
  const Vec3 v = centroid_velocity(*sim);
  EXPECT_GT(v.x, u) << GetParam();
  EXPECT_LT(v.x, 2.02 * u) << GetParam();
  EXPECT_LT(std::abs(v.y) + std::abs(v.z), 0.05 * u);
  const double face = 0.05 + u * sim->time();  // the wall's +x face now
  double back = 1e9;
  for (const Vec3& p : sim->positions()) back = std::min(back, p.x);
  EXPECT_GT(back, face - 0.01) << "a node is behind the wall's face";
}

INSTANTIATE_TEST_SUITE_P(Backends, MovingWallTest, ::testing::Values("native", "bullet"),
                         [](const auto& backend) { return backend.param; });

// Native and Bullet agree on the pushed ball's velocity within 5% and its place within 3 cm
// after 0.8 s (their contact margins and stiffness mappings differ, docs/backends.md).
TEST(MovingWallParity, BothBackendsPushTheBallTheSameWay) {
  const Scene scene = pushed_ball_scene(1.0, 0.05);
  const std::unique_ptr<Simulator> native = make("native", scene);
  const std::unique_ptr<Simulator> bullet = make("bullet", scene);
  for (int k = 0; k < 800; ++k) {
    ASSERT_TRUE(native->step(kDt).ok());
    ASSERT_TRUE(bullet->step(kDt).ok());
  }
  const Vec3 a = mass_centroid(native->model(), native->positions());
  const Vec3 b = mass_centroid(bullet->model(), bullet->positions());
  EXPECT_LT(norm(a - b), 0.03);
  EXPECT_LT(norm(centroid_velocity(*native) - centroid_velocity(*bullet)),
            0.05 * norm(centroid_velocity(*native)));
}

// A 2 cm slab at 30 m/s moves 3 cm per step, past a node's reach: the native sweep in the
// relative frame catches every node, and the honest monitor agrees that none tunnelled.
TEST(MovingWallNative, FastThinSlabDoesNotTunnel) {
  const Scene scene = pushed_ball_scene(30.0, 0.01);
  const std::unique_ptr<Simulator> sim = make("native", scene);
  const ObstacleField field(scene.obstacles);
  const MovingObstacles moving(scene.obstacles);
  std::vector<Vec3> before;
  for (int k = 0; k < 40; ++k) {
    before.assign(sim->positions().begin(), sim->positions().end());
    const double t0 = sim->time();
    ASSERT_TRUE(sim->step(kDt).ok());
    PenetrationReading reading;
    PenetrationScratch scratch;
    measure_penetration(field, before, sim->positions(), 0.005, reading, scratch,
                        {&moving, t0, sim->time()});
    EXPECT_TRUE(reading.tunnelled.empty()) << "step " << k;
  }
  EXPECT_GT(centroid_velocity(*sim).x, 20.0);
}

// The monitor on its own: a still node that a slab passes over in one step tunnelled.
TEST(MovingWallMonitor, SeesANodeTheSlabRanOver) {
  const Scene scene = pushed_ball_scene(30.0, 0.01);
  const ObstacleField field(scene.obstacles);
  const MovingObstacles moving(scene.obstacles);
  const std::vector<Vec3> node{{0.02, 0, 0}};  // the slab's face reaches it at t ≈ 0.33 ms
  PenetrationReading reading;
  PenetrationScratch scratch;
  measure_penetration(field, node, node, 0.0, reading, scratch, {&moving, 0.0, 0.002});
  ASSERT_EQ(reading.tunnelled.size(), 1U);
  EXPECT_EQ(reading.tunnelled_through, 0);
  EXPECT_GT(reading.max_penetration, 0.0);
  measure_penetration(field, node, node, 0.0, reading, scratch, {&moving, 0.0, 0.0001});
  EXPECT_TRUE(reading.tunnelled.empty());
}

// Bullet sub-steps count the obstacle's speed: a 2 cm slab at 30 m/s would cross a node's reach
// in one 1 ms step, so the step is split although the ball itself is still.
TEST(MovingWallBullet, FastObstacleSplitsTheStep) {
  const Scene scene = pushed_ball_scene(30.0, 0.01);
  const std::unique_ptr<Simulator> sim = make("bullet", scene);
  ASSERT_TRUE(sim->step(kDt).ok());
  EXPECT_GT(sim->last_stats().substeps, 1);
  const Scene slow = pushed_ball_scene(0.1, 0.01);
  const std::unique_ptr<Simulator> calm = make("bullet", slow);
  ASSERT_TRUE(calm->step(kDt).ok());
  EXPECT_EQ(calm->last_stats().substeps, 1);
}

// measured_step: the reading of a good step (with the moving obstacles' penetration), and an
// untouched reading when the step fails.
TEST(MeasuredStep, MeasuresAGoodStepAndLeavesAFailedOneAlone) {
  const Scene scene = pushed_ball_scene(1.0, 0.05);
  const std::unique_ptr<Simulator> sim = make("native", scene);
  const ObstacleField field(scene.obstacles);
  const MovingObstacles moving(scene.obstacles);
  StepScratch scratch;
  MaterialReading reading;
  reading.volume = -1.0;
  ASSERT_TRUE(measured_step(*sim, kDt, {&field, &moving, 0.005}, reading, scratch));
  EXPECT_NEAR(reading.volume_ratio, measure_material(sim->model(), sim->positions()).volume_ratio,
              0.0);
  EXPECT_GT(reading.volume, 0.0);
  EXPECT_EQ(scratch.before.size(), sim->model().node_count());
  reading.volume = -1.0;
  EXPECT_FALSE(measured_step(*sim, -1.0, {&field, &moving, 0.005}, reading, scratch));
  EXPECT_EQ(reading.volume, -1.0);
}

// A moving mesh is refused by Bullet with a located error naming the obstacle's key.
TEST(MovingWallBullet, RefusesAMovingMesh) {
  Scene scene = pushed_ball_scene(1.0, 0.05);
  Obstacle mesh;
  mesh.kind = ObstacleKind::kMesh;
  mesh.mesh = make_box({0.1, 0.1, 0.1});
  translate_mesh(mesh.mesh, {2, 0, 0});
  mesh.motion.kind = MotionKind::kLinear;
  mesh.motion.velocity = {0, 1, 0};
  scene.obstacles.push_back(mesh);
  Result<std::unique_ptr<Simulator>> sim = make_scene_simulator("bullet", scene);
  ASSERT_FALSE(sim.ok());
  EXPECT_EQ(sim.diagnostics()[0].key, "obstacles[1].motion");
  EXPECT_TRUE(make_scene_simulator("native", scene).ok());
}

}  // namespace
}  // namespace softplan
