// The Bullet backend against analytic results: free fall, inflation, external forces, the driven
// node, contact with every obstacle kind, snapshots and the instability guard.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "geometry/measures.hpp"
#include "sim/bullet/bullet_test_support.hpp"
#include "softplan/geometry/mat3.hpp"

namespace softplan {
namespace {

using testing::centroid;
using testing::empty_scene;
using testing::make_bullet;
using testing::model_for;

double lowest_y(const Simulator& sim) {
  double y = INFINITY;
  for (const Vec3& p : sim.positions()) y = std::min(y, p.y);
  return y;
}

void run(Simulator& sim, int steps, double dt) {
  for (int i = 0; i < steps && sim.status().ok(); ++i) sim.step(dt);
}

TEST(BulletBackend, FreeFallFollowsSymplecticEuler) {
  Scene scene = empty_scene(3);
  scene.world.gravity = {0, -9.81, 0};
  scene.body.position = {0, 5, 0};
  auto sim = make_bullet(scene);
  ASSERT_NE(sim, nullptr);
  EXPECT_EQ(sim->backend_name(), "bullet");
  const double dt = scene.simulation.dt;
  const Vec3 c0 = centroid(*sim);
  const int steps = 600;  // 1 s
  run(*sim, steps, dt);
  ASSERT_TRUE(sim->status().ok()) << sim->status().message;
  const double drop = c0.y - centroid(*sim).y;
  // Issue: within 0.5% of ½gt² after 1 s.
  EXPECT_NEAR(drop, 0.5 * 9.81 * 1.0, 0.005 * 0.5 * 9.81);
  // Bullet's v += g·dt, x += v·dt after n steps gives g·dt²·n(n+1)/2 (docs/simulator.md).
  // Bullet's pressure rule (n̂_i · mean incident area, not a third of each face's area vector)
  // does not sum to zero once Gauss–Seidel breaks the mesh's symmetry: measured 1.4e-5 of the
  // drop.
  const double n = steps;
  const double discrete = 9.81 * dt * dt * n * (n + 1) / 2;
  EXPECT_NEAR(drop, discrete, 5e-5 * discrete);
}

TEST(BulletBackend, FreeFallWithoutGasIsExactlySymplecticEuler) {
  Scene scene = empty_scene(2);
  scene.world.gravity = {0, -9.81, 0};
  scene.body.gas_amount = 0.0;
  auto sim = make_bullet(scene);
  const double dt = scene.simulation.dt;
  const Vec3 c0 = centroid(*sim);
  run(*sim, 600, dt);
  // Links alone conserve momentum (equal and opposite corrections on equal masses); the body
  // collapses without gas, and the drop still matches to 5e-8 relative (measured).
  const double n = 600;
  const double discrete = 9.81 * dt * dt * n * (n + 1) / 2;
  EXPECT_NEAR(c0.y - centroid(*sim).y, discrete, 2e-7 * discrete);
  EXPECT_NEAR(sim->time(), 1.0, 1e-12);
  EXPECT_EQ(sim->step_count(), 600);
}

double settle_zero_g(const Scene& scene, int steps) {
  auto sim = make_bullet(scene);
  EXPECT_NE(sim, nullptr);
  run(*sim, steps, scene.simulation.dt);
  EXPECT_TRUE(sim->status().ok()) << sim->status().message;
  return sim->last_stats().volume_ratio;
}

TEST(BulletBackend, InflationRisesWithGasAndMatchesTheMappedStiffness) {
  Scene scene = empty_scene(3);
  scene.simulation.drag = 20.0;  // settles faster; a drag does not move the equilibrium
  double previous = 1.0;
  for (const double gas : {2.0, 10.0, 50.0}) {
    scene.body.gas_amount = gas;
    const double ratio = settle_zero_g(scene, 1500);
    const double expected =
        testing::uniform_scaling_volume_ratio(model_for(scene), scene.body.stiffness);
    SCOPED_TRACE(::testing::Message()
                 << "nRT " << gas << " V/V0 " << ratio << " estimate " << expected);
    EXPECT_GT(ratio, previous);
    // The calibration (bullet_parameters.hpp) holds k_eff to ±3%; the uniform-scaling estimate
    // is itself ~0.4% from the true equilibrium: 6% of the inflation V/V0 − 1.
    EXPECT_NEAR(ratio - 1.0, expected - 1.0, 0.06 * (expected - 1.0));
    previous = ratio;
  }
}

TEST(BulletBackend, InwardWoundMeshIsFlippedAndStillInflates) {
  Scene scene = empty_scene(2);
  scene.simulation.drag = 20.0;
  scene.body.gas_amount = 20.0;
  SoftBodyModel outward = model_for(scene);
  SoftBodyModel inward = outward;
  for (Face& f : inward.faces) std::swap(f[1], f[2]);
  inward.rest_volume = -inward.rest_volume;
  auto a = make_bullet_simulator(scene, outward);
  auto b = make_bullet_simulator(scene, inward);
  ASSERT_TRUE(a.ok());
  ASSERT_TRUE(b.ok());
  run(*a.value(), 900, scene.simulation.dt);
  run(*b.value(), 900, scene.simulation.dt);
  EXPECT_GT(a.value()->last_stats().volume_ratio, 1.01);
  EXPECT_NEAR(b.value()->last_stats().volume_ratio, a.value()->last_stats().volume_ratio, 1e-9);
}

TEST(BulletBackend, WithoutGasTheBodyDoesNotInflate) {
  Scene scene = empty_scene(2);
  scene.body.gas_amount = 0.0;
  auto sim = make_bullet(scene);
  run(*sim, 300, scene.simulation.dt);
  EXPECT_NEAR(sim->last_stats().volume_ratio, 1.0, 1e-9);
  EXPECT_EQ(sim->last_stats().pressure, 0.0);
}

TEST(BulletBackend, ExternalForcesAccelerateTheCentroidForOneStepEach) {
  Scene scene = empty_scene(2);
  auto sim = make_bullet(scene);
  const double dt = scene.simulation.dt;
  const std::size_t n = sim->model().node_count();
  const Vec3 per_node{0.0, 0.0, 2.0 / static_cast<double>(n)};  // 2 N in total on 1 kg
  const std::vector<Vec3> forces(n, per_node);
  const Vec3 c0 = centroid(*sim);
  const int steps = 120;
  for (int i = 0; i < steps; ++i) {
    sim->set_external_forces(forces);
    sim->step(dt);
  }
  // Links conserve momentum exactly; Bullet's pressure rule almost (see the free-fall test).
  const double expected = 2.0 * dt * dt * steps * (steps + 1) / 2.0;
  EXPECT_NEAR(centroid(*sim).z - c0.z, expected, 2e-4 * expected);
  // Forces last one step: without new ones the centroid coasts at a·t.
  const Vec3 c1 = centroid(*sim);
  sim->step(dt);
  EXPECT_NEAR(centroid(*sim).z - c1.z, 2.0 * steps * dt * dt, 2e-4 * 2.0 * steps * dt * dt);
}

TEST(BulletBackend, DrivenNodeFollowsItsTargetAndDragsTheBody) {
  Scene scene = empty_scene(2);
  scene.simulation.drag = 1.0;
  auto sim = make_bullet(scene);
  const double dt = scene.simulation.dt;
  const Vec3 start = sim->positions()[0];
  const Vec3 velocity{0.5, 0.0, 0.0};
  sim->drive_node(0, start, velocity);
  for (int i = 1; i <= 300; ++i) {
    sim->step(dt);
    // As natively: the node starts each step on its trajectory and ends it v·dt further.
    const Vec3 target = start + velocity * (dt * i);
    ASSERT_NEAR(norm(sim->positions()[0] - target), 0.0, 1e-12) << "step " << i;
    ASSERT_NEAR(norm(sim->velocities()[0] - velocity), 0.0, 1e-12);
  }
  // The links pull the rest of the body along, but it lags behind the node (0.5 m/s for 0.5 s).
  const double moved = centroid(*sim).x - testing::centroid_of(sim->model().rest_positions, *sim).x;
  EXPECT_GT(moved, 0.05);
  EXPECT_LT(moved, 0.5 * 299 * dt);
  // Released, the node moves with the body again (gravity-free coasting, not its old target).
  sim->release_driven_node();
  const Vec3 before = sim->positions()[0];
  run(*sim, 60, dt);
  EXPECT_GT(norm(sim->positions()[0] - (before + velocity * (60 * dt))), 1e-4);
  EXPECT_TRUE(sim->status().ok());
}

struct DropResult {
  double penetration = 0.0;
  double lowest = 0.0;
  double centroid_y = 0.0;
  double speed = 0.0;
  std::int32_t contacts = 0;  // most node contacts in one step
};

DropResult drop_onto(Scene scene, double seconds) {
  scene.world.gravity = {0, -9.81, 0};
  scene.simulation.drag = 2.0;
  auto sim = make_bullet(scene);
  double penetration = 0.0;
  std::int32_t contacts = 0;
  const double dt = scene.simulation.dt;
  const int steps = static_cast<int>(seconds / dt);
  for (int i = 0; i < steps && sim->status().ok(); ++i) {
    sim->step(dt);
    penetration = std::max(penetration, sim->last_stats().max_penetration);
    contacts = std::max(contacts, sim->last_stats().contact_count);
  }
  EXPECT_TRUE(sim->status().ok()) << sim->status().message;
  DropResult r;
  r.penetration = penetration;
  r.lowest = lowest_y(*sim);
  r.centroid_y = centroid(*sim).y;
  // The centroid's speed: a resting Bullet body keeps a contact jitter of its nodes (kinetic
  // energy ~1e-3 J at 162 nodes) while its centroid stands still.
  Vec3 momentum;
  for (std::size_t i = 0; i < sim->model().node_count(); ++i) {
    momentum += sim->velocities()[i] * sim->model().masses[i];
  }
  r.speed = norm(momentum) / sim->model().total_mass;
  r.contacts = contacts;
  return r;
}

TEST(BulletBackend, DropOnPlaneRestsAboveIt) {
  Scene scene = empty_scene(2);
  Obstacle floor;
  floor.kind = ObstacleKind::kPlane;
  floor.normal = {0, 1, 0};
  floor.offset = 0.0;
  scene.obstacles.push_back(floor);
  scene.body.position = {0, 1.0, 0};
  const DropResult r = drop_onto(scene, 3.0);
  const double radius = scene.body.radius;
  EXPECT_LT(r.penetration, 0.02 * radius);  // issue: penetration < 2% of the radius
  EXPECT_GT(r.lowest, -0.02 * radius);
  EXPECT_LT(r.lowest, 0.05 * radius);     // it is on the floor, not hovering
  EXPECT_GT(r.centroid_y, 0.5 * radius);  // the gas holds it up
  EXPECT_LT(r.centroid_y, 1.05 * radius);
  EXPECT_LT(r.speed, 0.02);
  EXPECT_GT(r.contacts, 0);
}

TEST(BulletBackend, BendingLinksResistTheSag) {
  // A soft, under-inflated ball sags on the floor; bending links (across each interior edge)
  // stiffen it against flattening, so it rests higher.
  Scene scene = empty_scene(2);
  Obstacle floor;
  floor.kind = ObstacleKind::kPlane;
  scene.obstacles.push_back(floor);
  scene.body.position = {0, 0.6, 0};
  scene.body.stiffness = 200.0;
  scene.body.gas_amount = 2.0;
  const DropResult plain = drop_onto(scene, 2.0);
  scene.body.bending_stiffness = 200.0;
  const DropResult bent = drop_onto(scene, 2.0);
  std::printf("[ measured ] resting centroid height: %.4f m plain, %.4f m with bending links\n",
              plain.centroid_y, bent.centroid_y);
  EXPECT_GT(bent.centroid_y, plain.centroid_y + 0.01 * scene.body.radius)
      << plain.centroid_y << " vs " << bent.centroid_y;
  EXPECT_LT(bent.penetration, 0.02 * scene.body.radius);
}

TEST(BulletBackend, TiltedPlaneWithoutFrictionLetsTheBodySlide) {
  Scene scene = empty_scene(2);
  Obstacle slope;
  slope.kind = ObstacleKind::kPlane;
  const double angle = 20.0 * M_PI / 180.0;
  slope.normal = {std::sin(angle), std::cos(angle), 0};  // descends toward +x
  slope.offset = 0.0;
  scene.body.position = {0, 0.55 / std::cos(angle), 0};
  double slid[2] = {0, 0};
  int k = 0;
  for (const double mu : {1.0, 0.0}) {
    slope.friction = mu;
    scene.body.friction = mu;
    scene.obstacles = {slope};
    scene.world.gravity = {0, -9.81, 0};
    auto sim = make_bullet(scene);
    const double x0 = centroid(*sim).x;
    run(*sim, 600, scene.simulation.dt);
    ASSERT_TRUE(sim->status().ok());
    EXPECT_LT(sim->last_stats().max_penetration, 0.02 * scene.body.radius);
    slid[k++] = centroid(*sim).x - x0;
  }
  // Frictionless: g·sin θ for most of the second ≈ 1.5 m; with friction it rolls/creeps less.
  EXPECT_GT(slid[1], 1.0);
  EXPECT_GT(slid[1], slid[0] + 0.2);
}

TEST(BulletBackend, RestsOnBoxSphereAndMeshObstacles) {
  const double radius = 0.5;
  for (const ObstacleKind kind : {ObstacleKind::kBox, ObstacleKind::kSphere, ObstacleKind::kMesh}) {
    Scene scene = empty_scene(2, radius);
    Obstacle o;
    o.kind = kind;
    double top = 0.0;
    if (kind == ObstacleKind::kBox) {
      o.center = {0, -0.25, 0};
      o.half_extents = {1.0, 0.25, 1.0};
      top = 0.0;
    } else if (kind == ObstacleKind::kSphere) {
      o.center = {0, -1.0, 0};
      o.radius = 1.0;
      top = 0.0;
    } else {
      o.mesh = make_box({1.0, 0.25, 1.0});
      translate_mesh(o.mesh, {0, -0.25, 0});
      top = 0.0;
    }
    scene.obstacles.push_back(o);
    scene.body.position = {0, 0.8, 0};
    SCOPED_TRACE(static_cast<int>(kind));
    const DropResult r = drop_onto(scene, 1.0);
    EXPECT_GT(r.contacts, 0);
    EXPECT_LT(r.penetration, 0.02 * radius);
    if (kind != ObstacleKind::kSphere) {  // on the sphere the body rolls off to one side
      EXPECT_GT(r.lowest, top - 0.02 * radius);
    }
    EXPECT_GT(r.centroid_y, top + 0.4 * radius);
  }
}

TEST(BulletBackend, SnapshotRestoreContinuesBitExactlyInContact) {
  Scene scene = empty_scene(2);
  scene.world.gravity = {0, -9.81, 0};
  Obstacle floor;
  floor.kind = ObstacleKind::kPlane;
  scene.obstacles.push_back(floor);
  scene.body.position = {0, 0.6, 0};
  auto sim = make_bullet(scene);
  const double dt = scene.simulation.dt;
  run(*sim, 150, dt);  // in contact by now
  ASSERT_GT(sim->last_stats().contact_count, 0);
  const SimSnapshot snap = sim->snapshot();
  run(*sim, 200, dt);
  const std::vector<Vec3> first(sim->positions().begin(), sim->positions().end());
  const std::vector<Vec3> first_v(sim->velocities().begin(), sim->velocities().end());
  const double first_time = sim->time();
  ASSERT_TRUE(sim->restore(snap).ok());
  EXPECT_EQ(sim->step_count(), 150);
  EXPECT_EQ(sim->time(), snap.state.time);
  EXPECT_TRUE(std::equal(snap.state.positions.begin(), snap.state.positions.end(),
                         sim->positions().begin()));
  run(*sim, 200, dt);
  EXPECT_EQ(sim->time(), first_time);
  for (std::size_t i = 0; i < first.size(); ++i) {
    ASSERT_EQ(sim->positions()[i], first[i]) << "node " << i;
    ASSERT_EQ(sim->velocities()[i], first_v[i]) << "node " << i;
  }
}

TEST(BulletBackend, SnapshotKeepsTheDrivenNodeAndPendingForces) {
  Scene scene = empty_scene(2);
  scene.simulation.drag = 1.0;
  auto sim = make_bullet(scene);
  const double dt = scene.simulation.dt;
  sim->drive_node(5, sim->positions()[5], {0.0, 0.3, 0.0});
  run(*sim, 50, dt);
  const std::vector<Vec3> push(sim->model().node_count(), Vec3{0.01, 0.0, 0.0});
  sim->set_external_forces(push);
  const SimSnapshot snap = sim->snapshot();
  run(*sim, 100, dt);
  const std::vector<Vec3> first(sim->positions().begin(), sim->positions().end());
  sim->release_driven_node();
  run(*sim, 10, dt);  // diverge: the node is free now
  // Brings back the drive and the forces pending at the snapshot.
  ASSERT_TRUE(sim->restore(snap).ok());
  run(*sim, 100, dt);
  for (std::size_t i = 0; i < first.size(); ++i) ASSERT_EQ(sim->positions()[i], first[i]) << i;
}

TEST(BulletBackend, StiffnessBeyondTheIterationCapIsAWarning) {
  Scene scene = empty_scene(2);
  scene.body.stiffness = 1e9;
  auto sim = make_bullet_simulator(scene, model_for(scene));
  ASSERT_TRUE(sim.ok());
  ASSERT_EQ(sim.diagnostics().size(), 1u);
  EXPECT_EQ(sim.diagnostics().front().severity, Severity::kWarning);
  EXPECT_NE(sim.diagnostics().front().message.find("position iterations"), std::string::npos);
  scene.body.stiffness = 1000.0;
  EXPECT_TRUE(make_bullet_simulator(scene, model_for(scene)).diagnostics().empty());
}

TEST(BulletBackend, SameSceneGivesBitIdenticalRuns) {
  Scene scene = empty_scene(2);
  scene.world.gravity = {0, -9.81, 0};
  Obstacle box;
  box.kind = ObstacleKind::kBox;
  box.center = {0.1, -0.25, 0};
  box.half_extents = {0.5, 0.25, 0.5};
  box.rotation = rotation_from_euler_deg({0, 0, 10});
  scene.obstacles.push_back(box);
  scene.body.position = {0, 0.7, 0};
  auto a = make_bullet(scene);
  auto b = make_bullet(scene);
  run(*a, 400, scene.simulation.dt);
  run(*b, 400, scene.simulation.dt);
  ASSERT_GT(a->last_stats().contact_count, 0);
  for (std::size_t i = 0; i < a->positions().size(); ++i) {
    ASSERT_EQ(a->positions()[i], b->positions()[i]) << i;
  }
}

TEST(BulletBackend, BlowUpIsReportedAndRestoreClearsIt) {
  Scene scene = empty_scene(2);
  scene.body.gas_amount = 1e5;
  scene.simulation.dt = 1.0 / 50.0;
  scene.simulation.max_volume_ratio = 20.0;
  auto sim = make_bullet(scene);
  const SimSnapshot start = sim->snapshot();
  run(*sim, 500, scene.simulation.dt);
  const SimStatus status = sim->status();
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.code, SimStatusCode::kUnstable);
  EXPECT_FALSE(status.message.empty());
  EXPECT_TRUE(status.quantity == "position" || status.quantity == "velocity" ||
              status.quantity == "speed" || status.quantity == "volume_ratio")
      << status.quantity;
  // The failed step is rolled back (as natively): the state stays finite, time does not advance.
  EXPECT_EQ(status.step, sim->step_count() + 1);
  EXPECT_NEAR(sim->time(), static_cast<double>(sim->step_count()) * scene.simulation.dt, 1e-12);
  for (const Vec3& p : sim->positions()) ASSERT_TRUE(is_finite(p));
  EXPECT_TRUE(std::isfinite(sim->last_stats().volume_ratio));
  // Refuses further steps.
  const std::int64_t steps = sim->step_count();
  sim->step(scene.simulation.dt);
  EXPECT_EQ(sim->step_count(), steps);
  ASSERT_TRUE(sim->restore(start).ok());
  EXPECT_TRUE(sim->status().ok());
  EXPECT_EQ(sim->step_count(), 0);
}

TEST(BulletBackend, StatsAreConsistentWithTheState) {
  Scene scene = empty_scene(2);
  scene.body.velocity = {1.0, 0.0, 0.0};
  scene.body.gas_amount = 10.0;
  auto sim = make_bullet(scene);
  sim->step(scene.simulation.dt);
  const StepStats& stats = sim->last_stats();
  double ke = 0.0;
  for (std::size_t i = 0; i < sim->model().node_count(); ++i) {
    ke += 0.5 * sim->model().masses[i] * squared_norm(sim->velocities()[i]);
  }
  EXPECT_NEAR(stats.kinetic_energy, ke, 1e-12);
  EXPECT_NEAR(stats.kinetic_energy, 0.5, 0.01);  // ½ · 1 kg · (1 m/s)²
  EXPECT_NEAR(stats.volume, signed_volume(sim->positions(), sim->model().faces), 1e-15);
  EXPECT_NEAR(stats.pressure, 10.0 / stats.volume, 1e-9);
  EXPECT_EQ(stats.contact_count, 0);
  ASSERT_FALSE(stats.stages.empty());
  EXPECT_EQ(stats.stages.front().name, "bullet_step");
  EXPECT_GE(stats.stages.front().seconds, 0.0);
}

TEST(BulletBackend, RejectsAModelWithoutNodes) {
  Scene scene = empty_scene(2);
  SoftBodyModel empty;
  auto sim = make_bullet_simulator(scene, empty);
  ASSERT_FALSE(sim.ok());
  EXPECT_EQ(sim.diagnostics().front().key, "body");
  scene.simulation.dt = 0.0;
  auto bad_dt = make_bullet_simulator(scene, model_for(scene));
  ASSERT_FALSE(bad_dt.ok());
  EXPECT_EQ(bad_dt.diagnostics().front().key, "simulation.dt");
}

}  // namespace
}  // namespace softplan
