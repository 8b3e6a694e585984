// The Bullet backend's soft world: soft obstacles stepped with the robot in one
// btSoftRigidDynamicsWorld, in two-way node–face contact (VF_SS), anchored nodes of zero mass,
// snapshots of every body. Figures quoted in the tolerances were measured with these scenes
// (dt 1/600 s) and are printed by the tests.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "sim/bullet/bullet_simulator.hpp"
#include "sim/bullet/soft_world_scenes.hpp"
#include "sim/soft_body_model.hpp"
#include "softplan/base/result.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan {
namespace {

using soft_world::centroid_velocity;
using soft_world::obstacle_model;
using soft_world::total_momentum;

std::unique_ptr<Simulator> make_world(const Scene& scene) {
  Result<SoftBodyModel> model = build_soft_body_model(scene);
  EXPECT_TRUE(model.ok());
  if (!model.ok()) return nullptr;
  Result<std::unique_ptr<Simulator>> sim =
      make_bullet_simulator(scene, std::make_shared<const SoftBodyModel>(std::move(model).value()),
                            std::make_shared<const ObstacleField>(scene.obstacles));
  EXPECT_TRUE(sim.ok()) << (sim.ok() ? "" : sim.diagnostics().front().message);
  return sim.ok() ? std::move(sim).value() : nullptr;
}

bool same_bits(std::span<const Vec3> a, std::span<const Vec3> b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!(a[i].x == b[i].x && a[i].y == b[i].y && a[i].z == b[i].z)) return false;
  }
  return true;
}

TEST(BulletSoftWorld, BuildsOneBodyPerSoftObstacle) {
  const Scene scene = soft_world::head_on_scene("bullet");
  const auto sim = make_world(scene);
  ASSERT_NE(sim, nullptr);
  ASSERT_EQ(sim->soft_obstacle_count(), 1U);
  ASSERT_NE(sim->soft_obstacle_model(0), nullptr);
  EXPECT_EQ(sim->soft_obstacle_model(1), nullptr);
  EXPECT_EQ(sim->soft_obstacle_positions(0).size(), 162U);
  EXPECT_TRUE(sim->soft_obstacle_positions(1).empty());
  const Vec3 start =
      soft_world::centroid_velocity(obstacle_model(*sim, 0), sim->soft_obstacle_velocities(0));
  EXPECT_NEAR(start.x, -1.0, 1e-12);
  // A scene without soft obstacles has none.
  Scene alone = scene;
  alone.soft_obstacles.clear();
  const auto single = make_world(alone);
  ASSERT_NE(single, nullptr);
  EXPECT_EQ(single->soft_obstacle_count(), 0U);
}

// Total momentum over the run, |Σ m v − Σ m v0| / Σ m |v0|, at dt 1/600 s: Bullet's own kPR
// pressure pushes each node along its own normal times its share of area, which sums to no zero
// force on a deformed body (measured: 2.9e-2, 3.2e-2 at dt 1/2400); `bullet.pressure: thirds`
// applies the exact volume gradient, whose forces cancel, and the contacts split every
// correction by inverse mass (measured: 6.3e-14).
constexpr double kKprMomentumTolerance = 0.05;
constexpr double kThirdsMomentumTolerance = 1e-9;
// The balls rebound at 0.714 m/s each with thirds (restitution 0.71: the gas gives back most of
// the energy it stored; kPR: 0.739 and 0.684 m/s).
constexpr double kThirdsRebound = 0.714;
constexpr double kReboundTolerance = 0.01;  // m/s

class HeadOn : public ::testing::TestWithParam<BulletPressure> {};

TEST_P(HeadOn, CollisionExchangesMomentum) {
  Scene scene = soft_world::head_on_scene("bullet");
  scene.bullet.pressure = GetParam();
  const bool thirds = GetParam() == BulletPressure::kThirds;
  const auto sim = make_world(scene);
  ASSERT_NE(sim, nullptr);
  const Vec3 p0 = total_momentum(*sim);
  const double scale = 2.0;  // Σ m |v0|: two 1 kg balls at 1 m/s
  double worst = 0.0;
  for (int i = 0; i < 600; ++i) {
    ASSERT_TRUE(sim->step(scene.simulation.dt).ok()) << sim->status().message;
    worst = std::max(worst, norm(total_momentum(*sim) - p0) / scale);
  }
  const Vec3 robot = centroid_velocity(sim->model(), sim->velocities());
  const Vec3 other = centroid_velocity(obstacle_model(*sim, 0), sim->soft_obstacle_velocities(0));
  const double exchanged = 1.0 - robot.x;  // kg·m/s: the robot's 1 kg came in at +1 m/s
  std::printf("head-on (%s): worst |dP|/P %.3g, exchanged %.4f kg m/s, rebound %.4f / %.4f m/s\n",
              thirds ? "thirds" : "kpr", worst, exchanged, robot.x, other.x);
  EXPECT_LT(worst, thirds ? kThirdsMomentumTolerance : kKprMomentumTolerance);
  // They part, each between 0 (inelastic) and 1 m/s (elastic) back the way it came.
  EXPECT_LT(robot.x, 0.0);
  EXPECT_GT(other.x, 0.0);
  EXPECT_GT(exchanged, 1.0);
  EXPECT_LT(exchanged, 2.0);
  if (thirds) {
    EXPECT_NEAR(-robot.x, kThirdsRebound, kReboundTolerance);
    EXPECT_NEAR(other.x, kThirdsRebound, kReboundTolerance);
  }
}

INSTANTIATE_TEST_SUITE_P(BulletSoftWorld, HeadOn,
                         ::testing::Values(BulletPressure::kKpr, BulletPressure::kThirds));

// Obstacle against obstacle: the same exchange as robot against obstacle, the robot far away.
TEST(BulletSoftWorld, ObstaclesCollideWithEachOther) {
  Scene scene = soft_world::head_on_scene("bullet");
  scene.bullet.pressure = BulletPressure::kThirds;
  scene.soft_obstacles[0].body.position = {0.35, 2, 0};
  SoftObstacle first = scene.soft_obstacles[0];
  first.name = "first_ball";
  first.body.position = {-0.35, 2, 0};
  first.body.velocity = {1, 0, 0};
  scene.soft_obstacles.insert(scene.soft_obstacles.begin(), first);
  scene.body.velocity = {0, 0, 0};
  const auto sim = make_world(scene);
  ASSERT_NE(sim, nullptr);
  ASSERT_EQ(sim->soft_obstacle_count(), 2U);
  const Vec3 p0 = total_momentum(*sim);
  for (int i = 0; i < 600; ++i) ASSERT_TRUE(sim->step(scene.simulation.dt).ok());
  const Vec3 a = centroid_velocity(obstacle_model(*sim, 0), sim->soft_obstacle_velocities(0));
  const Vec3 b = centroid_velocity(obstacle_model(*sim, 1), sim->soft_obstacle_velocities(1));
  EXPECT_LT(norm(total_momentum(*sim) - p0) / 2.0, kThirdsMomentumTolerance);
  // The same rebound as the robot's head-on; the robot, at rest 2 m away, is untouched (its own
  // pressure forces cancel to rounding).
  EXPECT_NEAR(-a.x, kThirdsRebound, kReboundTolerance);
  EXPECT_NEAR(b.x, kThirdsRebound, kReboundTolerance);
  EXPECT_LT(norm(centroid_velocity(sim->model(), sim->velocities())), 1e-12);
}

TEST(BulletSoftWorld, PinnedNodesStayPut) {
  const Scene scene = soft_world::pillow_scene("bullet");
  const auto sim = make_world(scene);
  ASSERT_NE(sim, nullptr);
  const SoftBodyModel& pillow = obstacle_model(*sim, 0);
  std::size_t pinned = 0;
  for (const std::uint8_t p : pillow.pinned) pinned += p;
  ASSERT_GT(pinned, 10U);
  for (int i = 0; i < 1200; ++i) {
    ASSERT_TRUE(sim->step(scene.simulation.dt).ok());
  }
  const std::span<const Vec3> x = sim->soft_obstacle_positions(0);
  for (std::size_t i = 0; i < pillow.node_count(); ++i) {
    if (pillow.pinned[i] == 0) continue;
    EXPECT_EQ(x[i], pillow.rest_positions[i]) << "pinned node " << i;
    EXPECT_EQ(sim->soft_obstacle_velocities(0)[i], (Vec3{0, 0, 0}));
  }
  const Vec3 ball = mass_centroid(sim->model(), sim->positions());
  const Vec3 top = mass_centroid(pillow, x);
  std::printf("pillow: ball centroid y %.4f m, pillow centroid y %.4f m, ball speed %.3g m/s\n",
              ball.y, top.y, norm(centroid_velocity(sim->model(), sim->velocities())));
  // The ball rests on the pillow: above its top (0.405 m at rest), below where it started.
  EXPECT_GT(ball.y, 0.405);
  EXPECT_LT(ball.y, 0.8);
  EXPECT_LT(norm(centroid_velocity(sim->model(), sim->velocities())), 0.05);
}

TEST(BulletSoftWorld, BallPassesTheCurtain) {
  const Scene scene = soft_world::curtain_scene("bullet");
  const auto sim = make_world(scene);
  ASSERT_NE(sim, nullptr);
  soft_world::TunnelWatch watch(*sim, 0);
  int crossings = 0;
  for (int i = 0; i < 1200; ++i) {
    sim->set_external_forces(soft_world::curtain_push(*sim));
    crossings += watch.step(*sim, scene.simulation.dt);
    ASSERT_TRUE(sim->status().ok()) << sim->status().message;
  }
  const Vec3 ball = mass_centroid(sim->model(), sim->positions());
  std::printf("curtain: ball centroid z %.3f m after 2 s, %d robot node crossings\n", ball.z,
              crossings);
  EXPECT_GT(ball.z, 0.3);  // behind the curtain (z 0) by more than its radius
  EXPECT_EQ(crossings, 0);
}

TEST(BulletSoftWorld, SnapshotRestoresEveryBodyBitExactly) {
  const Scene scene = soft_world::head_on_scene("bullet");
  const auto a = make_world(scene);
  const auto b = make_world(scene);
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  const double dt = scene.simulation.dt;
  for (int i = 0; i < 40; ++i) a->step(dt);  // in contact from step ~30
  const SimSnapshot snap = a->snapshot();
  for (int i = 0; i < 60; ++i) a->step(dt);
  const std::vector<Vec3> robot(a->positions().begin(), a->positions().end());
  const std::vector<Vec3> other(a->soft_obstacle_positions(0).begin(),
                                a->soft_obstacle_positions(0).end());
  const std::vector<Vec3> other_v(a->soft_obstacle_velocities(0).begin(),
                                  a->soft_obstacle_velocities(0).end());
  // Into the same simulator (its trees have moved on) and into a fresh one.
  for (Simulator* sim : {a.get(), b.get()}) {
    ASSERT_TRUE(sim->restore(snap).ok());
    for (int i = 0; i < 60; ++i) sim->step(dt);
    EXPECT_TRUE(same_bits(sim->positions(), robot));
    EXPECT_TRUE(same_bits(sim->soft_obstacle_positions(0), other));
    EXPECT_TRUE(same_bits(sim->soft_obstacle_velocities(0), other_v));
  }
}

TEST(BulletSoftWorld, SnapshotsOfAnotherWorldAreRefused) {
  const Scene world = soft_world::head_on_scene("bullet");
  Scene alone = world;
  alone.soft_obstacles.clear();
  const auto w = make_world(world);
  const auto s = make_world(alone);
  ASSERT_NE(w, nullptr);
  ASSERT_NE(s, nullptr);
  const SnapshotCheck into_world = w->restore(s->snapshot());
  EXPECT_FALSE(into_world.ok());
  EXPECT_NE(into_world.message.find("soft obstacle"), std::string::npos) << into_world.message;
  const SnapshotCheck into_single = s->restore(w->snapshot());
  EXPECT_FALSE(into_single.ok());
  EXPECT_NE(into_single.message.find("soft obstacle"), std::string::npos) << into_single.message;
  // Another obstacle model with the same count: refused too.
  Scene other = world;
  other.soft_obstacles[0].body.mesh = make_icosphere(2, 0.29);
  const auto o = make_world(other);
  ASSERT_NE(o, nullptr);
  EXPECT_FALSE(w->restore(o->snapshot()).ok());
}

}  // namespace
}  // namespace softplan
