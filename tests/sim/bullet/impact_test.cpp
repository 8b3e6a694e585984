// A ball thrown at 50 m/s at a 2 cm obstacle turned inside out on Bullet on every
// obstacle kind. Bullet's contact solve bounced the impacting front nodes back at up to the throw
// speed (restitution 0…1 from node to node), into the oncoming rear; impact_contacts.hpp stops
// them instead. The ball is the issue's: 162 nodes, R 0.17 m, 1 kg, k 100 N/m, nRT 10 J, zero
// gravity, dt 1/600 s, thrown along +x at an obstacle whose face is the plane x = 0.

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "bullet_test_support.hpp"
#include "geometry/generators.hpp"
#include "sim/bullet/bullet_parameters.hpp"
#include "softplan/base/result.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan::testing {
namespace {

constexpr double kRadius = 0.17;
constexpr double kThickness = 0.02;  // box, mesh slab

enum class Target { kPlane, kBox, kMesh, kSphere };

Obstacle target(Target kind) {
  Obstacle o;
  o.name = "target";
  const Vec3 half{0.5 * kThickness, 0.5, 0.5};
  const Vec3 centre{half.x, 0.0, 0.0};  // the face the ball meets is x = 0
  switch (kind) {
    case Target::kPlane:
      o.kind = ObstacleKind::kPlane;
      o.normal = {-1, 0, 0};
      o.offset = 0.0;
      break;
    case Target::kBox:
      o.kind = ObstacleKind::kBox;
      o.center = centre;
      o.half_extents = half;
      break;
    case Target::kMesh:
      o.kind = ObstacleKind::kMesh;
      o.mesh = make_box(half);
      translate_mesh(o.mesh, centre);
      break;
    case Target::kSphere:
      // As large as the ball: a smaller sphere slips between its nodes (edges ~5 cm).
      o.kind = ObstacleKind::kSphere;
      o.center = {kRadius, 0.0, 0.0};
      o.radius = kRadius;
      break;
  }
  return o;
}

const char* name_of(Target kind) {
  switch (kind) {
    case Target::kPlane:
      return "plane";
    case Target::kBox:
      return "box";
    case Target::kMesh:
      return "mesh";
    case Target::kSphere:
      return "sphere";
  }
  return "?";
}

Scene thrown_ball(Target kind, double speed) {
  Scene scene = empty_scene(2, kRadius);
  scene.body.stiffness = 100.0;
  scene.body.gas_amount = 10.0;
  scene.simulation.max_speed = 1000.0;
  scene.body.position = {-kRadius - 0.05, 0.0, 0.0};
  scene.body.velocity = {speed, 0.0, 0.0};
  scene.obstacles = {target(kind)};
  return scene;
}

struct Throw {
  bool stable = true;
  std::string message;
  double min_volume_ratio = 1.0;
  double fastest_rebound = 0.0;  // m/s, the fastest any node moved back (−x) in a contact step
  std::vector<Diagnostic> warnings;
};

Throw throw_ball(Target kind, double speed, int steps) {
  const Scene scene = thrown_ball(kind, speed);
  Result<std::unique_ptr<Simulator>> made = make_bullet_simulator(scene, model_for(scene));
  EXPECT_TRUE(made.ok());
  Throw t;
  if (!made.ok()) return t;
  t.warnings = made.diagnostics();
  Simulator& sim = *made.value();
  for (int n = 0; n < steps; ++n) {
    if (!sim.step(scene.simulation.dt).ok()) break;
    t.min_volume_ratio = std::min(t.min_volume_ratio, sim.last_stats().volume_ratio);
    if (sim.last_stats().contact_count == 0) continue;
    for (const Vec3& v : sim.velocities()) t.fastest_rebound = std::max(t.fastest_rebound, -v.x);
  }
  t.stable = sim.status().ok();
  t.message = sim.status().message;
  return t;
}

bool says(const std::vector<Diagnostic>& warnings, const std::string& fragment) {
  return std::any_of(warnings.begin(), warnings.end(), [&](const Diagnostic& d) {
    return d.message.find(fragment) != std::string::npos;
  });
}

// The mechanism: in the steps with contacts, no node of the body flies back from the obstacle at
// anything like the throw speed (before: up to 43 m/s of 50, and the body turned inside out in
// its 7th step on the box).
TEST(Impacts, ImpactingNodesAreStoppedNotBounced) {
  for (const Target kind : {Target::kPlane, Target::kBox, Target::kMesh}) {
    SCOPED_TRACE(name_of(kind));
    const Throw t = throw_ball(kind, 30.0, 8);
    ASSERT_TRUE(t.stable) << t.message;
    EXPECT_LT(t.fastest_rebound, 0.25 * 30.0);  // measured 4.3 (plane, mesh), 6.0 (box)
  }
}

// The reported instance on the box (sub-steps), and every obstacle kind at 30 m/s (before:
// unstable on the plane and the mesh, V/V0 < 0): the body is crushed and comes back right side
// out, without a warning below the impact limit.
TEST(Impacts, ThrownBallStaysRightSideOutOnEveryObstacleKind) {
  const Throw box = throw_ball(Target::kBox, 50.0, 30);
  EXPECT_TRUE(box.stable) << box.message;
  EXPECT_GT(box.min_volume_ratio, 0.0);
  for (const Target kind : {Target::kPlane, Target::kBox, Target::kMesh, Target::kSphere}) {
    SCOPED_TRACE(name_of(kind));
    const Throw t = throw_ball(kind, 30.0, 30);
    EXPECT_TRUE(t.stable) << t.message;
    EXPECT_GT(t.min_volume_ratio, 0.0);
    EXPECT_LT(t.min_volume_ratio, 0.5);  // it did hit
    EXPECT_FALSE(says(t.warnings, "times its gas's nRT")) << name_of(kind);
  }
}

// Beyond the measured limit (½Mv² > 45·nRT) the result depends on the step: the factory says so
// before the run, and a body that does turn inside out is reported unstable, never completed.
TEST(Impacts, ImpactBeyondTheLimitIsWarnedAndNeverReportedFine) {
  for (const Target kind : {Target::kPlane, Target::kBox, Target::kMesh}) {
    SCOPED_TRACE(name_of(kind));
    const Throw t = throw_ball(kind, 50.0, 30);
    EXPECT_TRUE(says(t.warnings, "kinetic energy is 125 times its gas's nRT"));
    if (t.stable) {
      EXPECT_GT(t.min_volume_ratio, 0.0);
    } else {
      EXPECT_NE(t.message.find("Bullet backend"), std::string::npos) << t.message;
    }
  }
}

}  // namespace
}  // namespace softplan::testing
