// Contacts of the native backend: resting on every obstacle kind, no tunnelling through a thin
// slab, edge-edge contact over a box edge, and the contact-free repulsion mode.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <vector>

#include "geometry/closest_point.hpp"
#include "sim_test_support.hpp"
#include "softplan/geometry/mat3.hpp"

namespace softplan::test {
namespace {

constexpr double kRadius = 0.5;

Obstacle plane_floor() {
  Obstacle o;
  o.kind = ObstacleKind::kPlane;
  o.name = "floor";
  o.normal = {0.0, 1.0, 0.0};
  o.offset = 0.0;
  return o;
}

// A square mesh floor at y = 0 of cells×cells quads (two triangles each), wound upward.
Obstacle mesh_floor(double half_size, int cells) {
  Obstacle o;
  o.kind = ObstacleKind::kMesh;
  o.name = "mesh_floor";
  const double step = 2.0 * half_size / cells;
  for (int j = 0; j <= cells; ++j) {
    for (int i = 0; i <= cells; ++i) {
      o.mesh.vertices.push_back({-half_size + i * step, 0.0, -half_size + j * step});
    }
  }
  const auto at = [&](int i, int j) { return static_cast<std::int32_t>(j * (cells + 1) + i); };
  for (int j = 0; j < cells; ++j) {
    for (int i = 0; i < cells; ++i) {
      // CCW seen from +y: (i,j) → (i,j+1) → (i+1,j) has normal +y.
      o.mesh.faces.push_back({at(i, j), at(i, j + 1), at(i + 1, j)});
      o.mesh.faces.push_back({at(i + 1, j), at(i, j + 1), at(i + 1, j + 1)});
    }
  }
  return o;
}

Obstacle box(const Vec3& centre, const Vec3& half_extents, const Vec3& rotation_deg = {}) {
  Obstacle o;
  o.kind = ObstacleKind::kBox;
  o.name = "box";
  o.center = centre;
  o.half_extents = half_extents;
  o.rotation = rotation_from_euler_deg(rotation_deg);
  return o;
}

Obstacle sphere(const Vec3& centre, double radius) {
  Obstacle o;
  o.kind = ObstacleKind::kSphere;
  o.name = "sphere";
  o.center = centre;
  o.radius = radius;
  return o;
}

Scene drop_scene(std::vector<Obstacle> obstacles) {
  Scene scene = empty_scene();
  scene.world.gravity = {0.0, -9.81, 0.0};
  scene.obstacles = std::move(obstacles);
  scene.body.gas_amount = 10.0;
  scene.simulation.drag = 5.0;
  return scene;
}

struct RestResult {
  double kinetic_energy;
  double lowest;                // min over nodes of the signed distance to the supporting surface
  double reported_penetration;  // max over steps of StepStats::max_penetration
  Vec3 centroid;
};

// Drops the ball from 0.1 m above the support and lets it settle for `seconds`.
template <class Distance>
RestResult drop_and_settle(const Scene& scene, const Vec3& start, double seconds,
                           Distance&& distance) {
  auto sim = make_native(scene, icosphere_model(scene, 2, kRadius, start));
  const double dt = 1e-3;
  RestResult out{0.0, std::numeric_limits<double>::infinity(), 0.0, {}};
  const int steps = static_cast<int>(seconds / dt);
  for (int n = 0; n < steps; ++n) {
    EXPECT_TRUE(sim->step(dt).ok()) << sim->status().message;
    out.reported_penetration =
        std::max(out.reported_penetration, sim->last_stats().max_penetration);
    for (const Vec3& p : sim->positions()) out.lowest = std::min(out.lowest, distance(p));
  }
  out.kinetic_energy = sim->last_stats().kinetic_energy;
  out.centroid = mass_centroid(sim->model(), sim->positions());
  return out;
}

void expect_rested(const RestResult& r) {
  std::printf("rest: KE %.3g lowest %.4g reported %.3g centroid (%.4f %.4f %.4f)\n",
              r.kinetic_energy, r.lowest, r.reported_penetration, r.centroid.x, r.centroid.y,
              r.centroid.z);
  // At rest: the kinetic energy of a 1 kg body is below a micro-joule (it started with 1 J of
  // potential energy above the support).
  EXPECT_LT(r.kinetic_energy, 1e-6);
  // Penetration below 1% of the radius, at every step, by the test's own measure and the
  // simulator's report.
  EXPECT_GT(r.lowest, -0.01 * kRadius);
  EXPECT_LT(r.reported_penetration, 0.01 * kRadius);
}

TEST(Contact, ComesToRestOnAPlane) {
  const RestResult r = drop_and_settle(drop_scene({plane_floor()}), {0.0, 0.6, 0.0}, 3.0,
                                       [](const Vec3& p) { return p.y; });
  expect_rested(r);
  EXPECT_GT(r.centroid.y, 0.3);  // resting on, not through
  EXPECT_NEAR(r.centroid.x, 0.0, 1e-3);
}

TEST(Contact, ComesToRestOnAMeshFloor) {
  const RestResult r = drop_and_settle(drop_scene({mesh_floor(2.0, 8)}), {0.1, 0.6, -0.2}, 3.0,
                                       [](const Vec3& p) { return p.y; });
  expect_rested(r);
  EXPECT_GT(r.centroid.y, 0.3);
}

TEST(Contact, ComesToRestOnABox) {
  const Obstacle b = box({0.0, -0.5, 0.0}, {1.0, 0.5, 1.0});
  const RestResult r = drop_and_settle(drop_scene({b}), {0.0, 0.6, 0.0}, 3.0, [&](const Vec3& p) {
    return closest_point_on_box(p, {b.center, b.half_extents, b.rotation}).signed_distance;
  });
  expect_rested(r);
  EXPECT_GT(r.centroid.y, 0.3);
}

// A ball dropped onto a big sphere slightly off-centre rolls off; it must never sink into it.
TEST(Contact, NeverSinksIntoASphere) {
  const Obstacle s = sphere({0.0, -2.0, 0.0}, 2.0);
  Scene scene = drop_scene({s});
  auto sim = make_native(scene, icosphere_model(scene, 2, kRadius, {0.05, 0.6, 0.0}));
  double lowest = std::numeric_limits<double>::infinity();
  int touching_steps = 0;
  for (int n = 0; n < 1500; ++n) {
    ASSERT_TRUE(sim->step(1e-3).ok()) << sim->status().message;
    if (sim->last_stats().contact_count > 0) ++touching_steps;
    for (const Vec3& p : sim->positions()) lowest = std::min(lowest, norm(p - s.center) - s.radius);
  }
  std::printf("sphere: touching %d lowest %.4g\n", touching_steps, lowest);
  EXPECT_GT(touching_steps, 100);
  EXPECT_GT(lowest, -0.01 * kRadius);
}

// Thrown at 50 m/s at a 2 cm slab: one step of 1/600 s travels 8.3 cm, four times the slab's
// thickness. Without continuous detection the ball passes (checked, so the test can fail).
TEST(Contact, FastBallDoesNotTunnelThroughAThinSlab) {
  const double slab_front = 0.49;
  for (const bool continuous : {true, false}) {
    Scene scene = empty_scene();
    scene.obstacles = {box({0.5, 0.0, 0.0}, {0.01, 1.0, 1.0})};
    scene.body.velocity = {50.0, 0.0, 0.0};
    scene.body.stiffness = 100.0;
    scene.body.gas_amount = 1.0;
    scene.simulation.continuous_contacts = continuous;
    scene.simulation.edge_contacts = false;
    auto sim = make_native(scene, icosphere_model(scene, 2, 0.1, {0.0, 0.0, 0.0}));
    double furthest = -std::numeric_limits<double>::infinity();
    for (int n = 0; n < 60; ++n) {
      if (!sim->step(1.0 / 600.0).ok()) break;
      for (const Vec3& p : sim->positions()) furthest = std::max(furthest, p.x);
    }
    std::printf("continuous %d: furthest %.4f status %s\n", continuous ? 1 : 0, furthest,
                sim->status().message.c_str());
    if (continuous) {
      EXPECT_TRUE(sim->status().ok()) << sim->status().message;
      EXPECT_LT(furthest, slab_front);
    } else {
      EXPECT_GT(furthest, 0.51);  // through the slab
    }
  }
}

// The same throw at a mesh wall, a single quad facing the ball: a one-sided mesh has no thickness
// at all, so only the sweep can stop a node that crosses it within one step.
TEST(Contact, FastBallDoesNotTunnelThroughAMeshWall) {
  Scene scene = empty_scene();
  Obstacle wall;
  wall.kind = ObstacleKind::kMesh;
  wall.name = "wall";
  wall.mesh.vertices = {{0.5, -1.0, -1.0}, {0.5, 1.0, -1.0}, {0.5, 1.0, 1.0}, {0.5, -1.0, 1.0}};
  // CCW seen from −x: the normal points back toward the ball.
  wall.mesh.faces = {{0, 2, 1}, {0, 3, 2}};
  ASSERT_LT(cross(wall.mesh.vertices[2] - wall.mesh.vertices[0],
                  wall.mesh.vertices[1] - wall.mesh.vertices[0])
                .x,
            0.0);
  scene.obstacles = {wall};
  scene.body.velocity = {50.0, 0.0, 0.0};
  scene.body.stiffness = 100.0;
  scene.body.gas_amount = 1.0;
  auto sim = make_native(scene, icosphere_model(scene, 2, 0.1, {0.0, 0.0, 0.0}));
  double furthest = -std::numeric_limits<double>::infinity();
  int contacts = 0;
  for (int n = 0; n < 60; ++n) {
    ASSERT_TRUE(sim->step(1.0 / 600.0).ok()) << sim->status().message;
    contacts += sim->last_stats().contact_count;
    for (const Vec3& p : sim->positions()) furthest = std::max(furthest, p.x);
  }
  EXPECT_GT(contacts, 0);
  EXPECT_LT(furthest, 0.5);
}

// Coulomb friction on a 15° incline (tan 15° = 0.27): a flat body with μ = 1 stays put (static
// friction), with μ = 0 it slides as a frictionless block, s = ½ g sin θ t².
TEST(Contact, CoulombFrictionOnAnIncline) {
  const double theta = 15.0 * std::numbers::pi / 180.0;
  const Vec3 normal{-std::sin(theta), std::cos(theta), 0.0};  // the plane y = x·tan θ
  const Vec3 downhill{-std::cos(theta), -std::sin(theta), 0.0};
  double slid[2] = {0.0, 0.0};        // over 0.5 s
  double late_slide[2] = {0.0, 0.0};  // from 0.25 s to 0.5 s, after landing and settling
  int k = 0;
  for (const double mu : {1.0, 0.0}) {
    Obstacle incline;
    incline.kind = ObstacleKind::kPlane;
    incline.normal = normal;
    incline.offset = 0.0;
    incline.friction = 1.0;
    Scene scene = empty_scene();
    scene.world.gravity = {0.0, -9.81, 0.0};
    scene.obstacles = {incline};
    scene.body.friction = mu;
    scene.body.gas_amount = 1.0;
    scene.body.damping = 0.5;
    // A flat disc-like ellipsoid with its flat side 1 mm above the incline.
    TriMesh mesh = make_ellipsoid(2, {0.4, 0.05, 0.4});
    const Mat3 tilt = rotation_from_euler_deg({0.0, 0.0, 15.0});
    transform_mesh(mesh, tilt, 1.0, normal * 0.056);
    auto sim = make_native(scene, build_soft_body_model(mesh, scene.body));
    const Vec3 start = mass_centroid(sim->model(), sim->positions());
    double at_quarter = 0.0;
    for (int n = 1; n <= 500; ++n) {
      ASSERT_TRUE(sim->step(1e-3).ok()) << sim->status().message;
      if (n == 250)
        at_quarter = dot(mass_centroid(sim->model(), sim->positions()) - start, downhill);
    }
    slid[k] = dot(mass_centroid(sim->model(), sim->positions()) - start, downhill);
    late_slide[k] = slid[k] - at_quarter;
    ++k;
  }
  const double frictionless = 0.5 * 9.81 * std::sin(theta) * 0.25;  // t = 0.5 s
  std::printf(
      "incline: slid %.4f m with mu 1 (%.4f m after 0.25 s), %.4f m with mu 0 (block: %.4f m)\n",
      slid[0], late_slide[0], slid[1], frictionless);
  // Static: only the settling of the soft body on landing, then (almost) no creep.
  EXPECT_LT(std::abs(slid[0]), 0.01);
  EXPECT_LT(std::abs(late_slide[0]), 0.002);
  // Frictionless: the block formula within 2%, and still accelerating late.
  EXPECT_NEAR(slid[1], frictionless, 0.02 * frictionless);
  EXPECT_GT(late_slide[1], 0.5 * frictionless);
}

}  // namespace
}  // namespace softplan::test
