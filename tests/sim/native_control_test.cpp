// The Simulator interface of the native backend: determinism (bitwise and a golden hash),
// snapshot/restore, external forces, the driven node, the guard, and the repulsion mode.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <vector>

#include "sim_test_support.hpp"
#include "support/state_hash.hpp"

namespace softplan::test {
namespace {

Scene contact_scene() {
  Scene scene = empty_scene();
  scene.world.gravity = {0.0, -9.81, 0.0};
  Obstacle floor;
  floor.kind = ObstacleKind::kMesh;
  floor.name = "ramp";
  // Two triangles of a tilted ramp (normal up-ish), so friction, sliding, mesh contacts, sweeps
  // and edge contacts (along the diagonal) all take part.
  floor.mesh.vertices = {{-2, -0.3, -2}, {2, 0.1, -2}, {2, 0.1, 2}, {-2, -0.3, 2}};
  floor.mesh.faces = {{0, 2, 1}, {0, 3, 2}};
  Obstacle ball;
  ball.kind = ObstacleKind::kSphere;
  ball.center = {0.9, 0.0, 0.0};
  ball.radius = 0.3;
  scene.obstacles = {floor, ball};
  scene.body.gas_amount = 20.0;
  scene.body.bending_stiffness = 10.0;
  scene.body.velocity = {1.0, 0.0, 0.3};
  return scene;
}

std::unique_ptr<Simulator> contact_sim() {
  const Scene scene = contact_scene();
  return make_native(scene, icosphere_model(scene, 2, 0.4, {0.0, 0.5, 0.0}));
}

using test_support::state_hash;

bool bitwise_equal(std::span<const Vec3> a, std::span<const Vec3> b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size_bytes()) == 0;
}

TEST(Determinism, TwoRunsAreBitwiseEqualAndMatchTheGoldenHash) {
  auto a = contact_sim();
  auto b = contact_sim();
  int contacts = 0;
  for (int n = 0; n < 400; ++n) {
    ASSERT_TRUE(a->step(1e-3).ok()) << a->status().message;
    ASSERT_TRUE(b->step(1e-3).ok());
    contacts += a->last_stats().contact_count;
  }
  EXPECT_GT(contacts, 0);  // the run exercises the contact code
  EXPECT_TRUE(bitwise_equal(a->positions(), b->positions()));
  EXPECT_TRUE(bitwise_equal(a->velocities(), b->velocities()));
  const std::uint64_t hash = state_hash(*a);
  std::printf("golden state hash after 400 steps: 0x%016llx\n",
              static_cast<unsigned long long>(hash));
  // Golden value of this build's arithmetic (x86-64, -ffp-contract=off). A change here means the
  // numerics changed: intended changes update it, with the reason in the commit.
  // Changed when volumes came to be summed about a vertex of the body, not the origin.
  EXPECT_EQ(hash, 0xb79d02fa8ad3eed5ULL);
}

TEST(Determinism, RestoreContinuesBitExactly) {
  auto sim = contact_sim();
  for (int n = 0; n < 150; ++n) ASSERT_TRUE(sim->step(1e-3).ok());
  const SimSnapshot snap = sim->snapshot();
  for (int n = 0; n < 150; ++n) ASSERT_TRUE(sim->step(1e-3).ok());
  const std::vector<Vec3> first(sim->positions().begin(), sim->positions().end());
  const double first_time = sim->time();
  ASSERT_TRUE(sim->restore(snap).ok());
  EXPECT_EQ(sim->step_count(), 150);
  for (int n = 0; n < 150; ++n) ASSERT_TRUE(sim->step(1e-3).ok());
  EXPECT_TRUE(bitwise_equal(first, sim->positions()));
  EXPECT_EQ(first_time, sim->time());
}

// The step's own statistics agree with the backend-independent monitor.
TEST(Control, StepStatsMatchTheMaterialMonitor) {
  auto sim = contact_sim();
  for (int n = 0; n < 200; ++n) {
    ASSERT_TRUE(sim->step(1e-3).ok());
    if (n % 50 != 49) continue;
    const MaterialReading reading = measure_material(sim->model(), sim->positions());
    const StepStats& stats = sim->last_stats();
    EXPECT_NEAR(stats.max_spring_strain, reading.max_spring_strain, 1e-12);
    EXPECT_NEAR(stats.volume_ratio, reading.volume_ratio, 1e-12);
    EXPECT_NEAR(stats.pressure, sim->model().gas_amount / reading.volume, 1e-9);
    double kinetic = 0.0;
    for (std::size_t i = 0; i < sim->velocities().size(); ++i) {
      kinetic += 0.5 * sim->model().masses[i] * squared_norm(sim->velocities()[i]);
    }
    EXPECT_NEAR(stats.kinetic_energy, kinetic, 1e-12);
    ASSERT_EQ(stats.stages.size(), 10U);
    EXPECT_EQ(stats.stages.front().name, "clear_forces");
    EXPECT_EQ(stats.stages.back().name, "guard");
  }
}

TEST(Control, ExternalForcesApplyToTheNextStepOnly) {
  Scene scene = empty_scene();
  scene.body.gas_amount = 0.0;
  auto sim = make_native(scene, icosphere_model(scene, 1, 1.0));
  const std::size_t n = sim->model().node_count();
  std::vector<Vec3> push(n, Vec3{0.0, 0.0, 2.0});  // 2 N per node
  sim->set_external_forces(push);
  ASSERT_TRUE(sim->step(0.01).ok());
  // Momentum gained: Σ F·dt = n·2·0.01 along z.
  EXPECT_NEAR(linear_momentum(*sim).z, static_cast<double>(n) * 0.02, 1e-12);
  ASSERT_TRUE(sim->step(0.01).ok());
  EXPECT_NEAR(linear_momentum(*sim).z, static_cast<double>(n) * 0.02, 1e-12);
}

TEST(Control, DrivenNodeFollowsItsKinematicTrajectory) {
  for (const Integrator integrator :
       {Integrator::kSemiImplicitEuler, Integrator::kRk4, Integrator::kImplicitEuler}) {
    Scene scene = empty_scene();
    scene.world.gravity = {0.0, -9.81, 0.0};
    scene.simulation.integrator = integrator;
    auto sim = make_native(scene, icosphere_model(scene, 2, 0.5));
    const std::int32_t node = 17;
    const Vec3 start = sim->positions()[node] + Vec3{0.0, 0.1, 0.0};
    const Vec3 velocity{0.5, 0.0, 0.0};
    sim->drive_node(node, start, velocity);
    const double dt = 1e-3;
    for (int n = 0; n < 400; ++n) ASSERT_TRUE(sim->step(dt).ok()) << sim->status().message;
    const Vec3 expected = start + velocity * (400 * dt);
    EXPECT_NEAR(norm(sim->positions()[node] - expected), 0.0, 1e-12);
    EXPECT_EQ(sim->velocities()[node], velocity);
    // The rest of the body hangs from it and is dragged along: its centroid moved in +x.
    EXPECT_GT(mass_centroid(sim->model(), sim->positions()).x, 0.05);
    sim->release_driven_node();
    ASSERT_TRUE(sim->step(dt).ok());
    EXPECT_NE(sim->velocities()[node], velocity);  // free again: gravity and springs act
  }
}

TEST(Guard, NanForceIsReportedWithStepNodeAndQuantity) {
  Scene scene = empty_scene();
  auto sim = make_native(scene, icosphere_model(scene, 2, 1.0));
  for (int n = 0; n < 5; ++n) ASSERT_TRUE(sim->step(1e-3).ok());
  const SimSnapshot good = sim->snapshot();
  std::vector<Vec3> forces(sim->model().node_count());
  forces[42].y = std::numeric_limits<double>::quiet_NaN();
  sim->set_external_forces(forces);
  const SimStatus& status = sim->step(1e-3);
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.step, 6);
  EXPECT_EQ(status.node, 42);
  EXPECT_EQ(status.quantity, "velocity");
  for (const Vec3& p : sim->positions()) ASSERT_TRUE(is_finite(p));
  for (const Vec3& v : sim->velocities()) ASSERT_TRUE(is_finite(v));
  // Restoring clears the status and the simulation goes on.
  ASSERT_TRUE(sim->restore(good).ok());
  EXPECT_TRUE(sim->status().ok());
  EXPECT_TRUE(sim->step(1e-3).ok());
}

TEST(Guard, RunawaySpeedAndVolumeAreReported) {
  Scene scene = empty_scene();
  scene.simulation.max_speed = 10.0;
  auto sim = make_native(scene, icosphere_model(scene, 2, 1.0));
  const double node_mass = sim->model().masses[0];
  std::vector<Vec3> kick(sim->model().node_count());
  kick[7] = Vec3{1.0, 0.0, 0.0} * (20.0 * node_mass / 1e-3);  // 20 m/s in one step
  sim->set_external_forces(kick);
  ASSERT_FALSE(sim->step(1e-3).ok());
  EXPECT_EQ(sim->status().node, 7);
  EXPECT_EQ(sim->status().quantity, "speed");
  EXPECT_NEAR(sim->status().value, 20.0, 1e-3);  // plus a little spring and gas force

  Scene inflated = empty_scene();
  inflated.body.gas_amount = 1e4;  // settles at V/V0 ≈ 3.2, so it passes 1.5 on the way
  inflated.simulation.max_volume_ratio = 1.5;
  auto balloon = make_native(inflated, icosphere_model(inflated, 2, 1.0));
  int n = 0;
  while (n < 5000 && balloon->step(5e-4).ok()) ++n;
  EXPECT_EQ(balloon->status().quantity, "volume_ratio");
  EXPECT_GT(balloon->status().value, 1.5);
  EXPECT_LE(balloon->last_stats().volume_ratio, 1.5);  // the reported state is the last good one
}

TEST(Guard, BadTimeStepIsRefused) {
  Scene scene = empty_scene();
  auto sim = make_native(scene, icosphere_model(scene, 1, 1.0));
  EXPECT_FALSE(sim->step(0.0).ok());
  EXPECT_EQ(sim->status().quantity, "dt");
  EXPECT_EQ(sim->step_count(), 0);
}

// Contact-free mode: the plane pushes with k·(margin − d) inside the margin. The ball rests with
// its lowest nodes inside the margin, where the repulsion carries the weight.
TEST(Repulsion, BallRestsOnTheRepulsionField) {
  Scene scene = empty_scene();
  scene.world.gravity = {0.0, -9.81, 0.0};
  Obstacle floor;
  floor.kind = ObstacleKind::kPlane;
  scene.obstacles = {floor};
  scene.simulation.contact_mode = ContactMode::kRepulsion;
  scene.simulation.contact_margin = 0.02;
  scene.simulation.repulsion_stiffness = 2000.0;
  scene.simulation.drag = 5.0;
  auto sim = make_native(scene, icosphere_model(scene, 2, 0.5, {0.0, 0.55, 0.0}));
  for (int n = 0; n < 3000; ++n) ASSERT_TRUE(sim->step(1e-3).ok()) << sim->status().message;
  double lowest = std::numeric_limits<double>::infinity();
  double repulsion = 0.0;
  for (const Vec3& p : sim->positions()) {
    lowest = std::min(lowest, p.y);
    if (p.y < 0.02) repulsion += 2000.0 * (0.02 - p.y);
  }
  EXPECT_GT(sim->last_stats().contact_count, 0);
  EXPECT_LT(sim->last_stats().kinetic_energy, 1e-6);
  EXPECT_GT(lowest, 0.0);   // held above the surface
  EXPECT_LT(lowest, 0.02);  // but inside the margin: no projection in this mode
  // At rest the field carries the weight: Σ k (margin − d) = M g within 0.1%.
  EXPECT_NEAR(repulsion, 9.81, 0.01);
}

}  // namespace
}  // namespace softplan::test
