// The throw probe: a 642-node ball thrown at 2 m/s at a 1 m plate, 2 cm thick, as a
// box, as a closed 12-triangle mesh of the same box and as an open two-triangle sheet in its
// front face. Bullet's own triangle-mesh collision crushed the ball (min V/V0 0.17 against a
// mesh, 0.85 against the box); the mesh contacts of mesh_contacts.hpp must make the three plates
// behave alike, and like the native backend: min V/V0 within 5%, no node behind the plate's face.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "bullet_test_support.hpp"
#include "geometry/generators.hpp"
#include "sim/bullet/bullet_parameters.hpp"
#include "sim/simulator_factory.hpp"
#include "softplan/base/result.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan::testing {
namespace {

constexpr double kBallRadius = 0.17;
constexpr double kPlateFront = 0.0;  // the face the ball meets: x = 0; the plate is x in [-2, 0] cm
constexpr double kPlateThickness = 0.02;

enum class Plate { kBox, kClosedMesh, kSheet };

Obstacle plate(Plate kind) {
  Obstacle o;
  o.name = "plate";
  o.friction = 0.5;
  const Vec3 half{0.5 * kPlateThickness, 0.5, 0.5};
  const Vec3 centre{kPlateFront - half.x, 0.0, 0.0};
  if (kind == Plate::kBox) {
    o.kind = ObstacleKind::kBox;
    o.center = centre;
    o.half_extents = half;
    return o;
  }
  o.kind = ObstacleKind::kMesh;
  if (kind == Plate::kClosedMesh) {
    o.mesh = make_box(half);
    translate_mesh(o.mesh, centre);
  } else {
    o.mesh.vertices = {{kPlateFront, -0.5, -0.5},
                       {kPlateFront, 0.5, -0.5},
                       {kPlateFront, 0.5, 0.5},
                       {kPlateFront, -0.5, 0.5}};
    o.mesh.faces = {{0, 1, 2}, {0, 2, 3}};
  }
  return o;
}

struct Probe {
  double min_volume_ratio = std::numeric_limits<double>::infinity();
  double deepest = std::numeric_limits<double>::infinity();  // min over nodes and steps of x
  int contact_steps = 0;
  double final_centroid_x = 0.0;
  bool stable = true;
};

Probe throw_at(const std::string& backend, Plate kind, double speed = 2.0) {
  Scene scene = empty_scene(3, kBallRadius);
  scene.body.stiffness = 100.0;  // N/m: stable at dt 1/600 with 642 nodes of 1/642 kg
  scene.body.gas_amount = 4.0;   // J: ~190 Pa in the 0.17 m ball; it dents to V/V0 ~0.92
  scene.obstacles = {plate(kind)};
  scene.body.position = {kPlateFront + 0.3, 0.05, -0.03};  // off the plate's centre and diagonal
  scene.body.velocity = {-speed, 0.0, 0.0};
  Result<std::unique_ptr<Simulator>> made = make_simulator(backend, scene, model_for(scene));
  Probe probe;
  if (!made.ok()) {
    ADD_FAILURE() << backend << ": no simulator";
    probe.stable = false;
    return probe;
  }
  Simulator& sim = *made.value();
  const double dt = scene.simulation.dt;
  for (int n = 0; n < static_cast<int>(0.5 / dt); ++n) {
    if (!sim.step(dt).ok()) {
      ADD_FAILURE() << backend << ": " << sim.status().message;
      probe.stable = false;
      break;
    }
    probe.min_volume_ratio = std::min(probe.min_volume_ratio, sim.last_stats().volume_ratio);
    if (sim.last_stats().contact_count > 0) ++probe.contact_steps;
    for (const Vec3& p : sim.positions()) probe.deepest = std::min(probe.deepest, p.x);
  }
  probe.final_centroid_x = centroid(sim).x;
  return probe;
}

TEST(MeshContact, ThrowProbeAgreesOnBoxMeshAndSheet) {
  const Probe native_box = throw_at("native", Plate::kBox);
  const Probe bullet_box = throw_at("bullet", Plate::kBox);
  ASSERT_TRUE(native_box.stable && bullet_box.stable);
  for (const Plate kind : {Plate::kClosedMesh, Plate::kSheet}) {
    SCOPED_TRACE(kind == Plate::kSheet ? "open sheet" : "closed mesh");
    const Probe bullet = throw_at("bullet", kind);
    const Probe native = throw_at("native", kind);
    ASSERT_TRUE(bullet.stable && native.stable);
    std::printf("%-12s bullet min V/V0 %.4f (box %.4f), native %.4f (box %.4f); deepest x %.4f\n",
                kind == Plate::kSheet ? "sheet" : "closed mesh", bullet.min_volume_ratio,
                bullet_box.min_volume_ratio, native.min_volume_ratio, native_box.min_volume_ratio,
                bullet.deepest);
    EXPECT_NEAR(bullet.min_volume_ratio / bullet_box.min_volume_ratio, 1.0, 0.05);
    EXPECT_NEAR(bullet.min_volume_ratio / native.min_volume_ratio, 1.0, 0.05);
    EXPECT_GT(bullet.contact_steps, 10);
    // The ball bounced: it is moving away in front of the plate, and no node got behind its face
    // by more than the body's collision margin's slack (1 mm).
    EXPECT_GT(bullet.final_centroid_x, kBallRadius);
    EXPECT_GT(bullet.deepest, kPlateFront - 1e-3);
  }
  EXPECT_NEAR(bullet_box.min_volume_ratio / native_box.min_volume_ratio, 1.0, 0.05);
}

// Bullet sees a box only while a node is within its margin or inside it: at 50 m/s a node
// travels 8.3 cm in a step of 1/600 s, four times the box's thickness, and every node used to come
// out the far side. Sub-steps keep each node's travel within half the box's thickness.
TEST(Tunnelling, BallAt50MetresASecondStaysInFrontOfA2cmBox) {
  Scene scene = empty_scene(3, kBallRadius);
  scene.body.stiffness = 5000.0;  // N/m and J: firm enough not to turn inside out at 50 m/s
  scene.body.gas_amount = 40.0;
  scene.obstacles = {plate(Plate::kBox)};
  scene.body.position = {kPlateFront + 0.3, 0.05, -0.03};
  scene.body.velocity = {-50.0, 0.0, 0.0};
  Result<std::unique_ptr<Simulator>> made = make_simulator("bullet", scene, model_for(scene));
  ASSERT_TRUE(made.ok());
  Simulator& sim = *made.value();
  const double dt = scene.simulation.dt;
  int first_substeps = 0;
  std::size_t behind = 0;
  for (int n = 0; n < 60 && sim.step(dt).ok(); ++n) {
    if (n == 0) first_substeps = sim.last_stats().substeps;
    behind = std::max<std::size_t>(
        behind, std::count_if(sim.positions().begin(), sim.positions().end(),
                              [](const Vec3& p) { return p.x < kPlateFront - kPlateThickness; }));
  }
  ASSERT_TRUE(sim.status().ok()) << sim.status().message;
  EXPECT_EQ(behind, 0u) << "nodes came out behind the box";
  // 50 m/s · (1/600 s) / 1 cm = 8.3: nine sub-steps on the way in (after the impact the count
  // follows the body's own rebound).
  EXPECT_EQ(first_substeps, 9);
  EXPECT_GT(centroid(sim).x, kPlateFront);
}

TEST(Tunnelling, SlowStepsTakeNoSubsteps) {
  // The sub-step rule itself: travel within the limit → 1; 8.3 cm against 1 cm → 9; capped.
  EXPECT_EQ(bullet::substeps_for(1.0 / 600.0, 2.0, 9.81, 0.01, 64), 1);
  EXPECT_EQ(bullet::substeps_for(1.0 / 600.0, 50.0, 0.0, 0.01, 64), 9);
  EXPECT_EQ(bullet::substeps_for(1.0 / 600.0, 5000.0, 0.0, 0.01, 64), 64);
  EXPECT_EQ(
      bullet::substeps_for(1.0 / 600.0, 50.0, 0.0, std::numeric_limits<double>::infinity(), 64), 1);
}

}  // namespace
}  // namespace softplan::testing
