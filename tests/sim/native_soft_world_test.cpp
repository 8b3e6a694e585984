// The native soft world: the robot and soft obstacles stepped together, two-way soft–soft contact
// (momentum, no crossing), pinned nodes, snapshots of every body, and scenes without soft
// obstacles unchanged.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "geometry/measures.hpp"
#include "geometry/triangle_bvh.hpp"
#include "sim/native/native_world.hpp"
#include "sim_test_support.hpp"

namespace softplan::test {
namespace {

// A soft obstacle of scene.body's material with `mesh` (centred at the origin) placed at `at`.
SoftObstacle soft_obstacle(const Scene& scene, std::string name, TriMesh mesh, const Vec3& at) {
  SoftObstacle o;
  o.name = std::move(name);
  o.body = scene.body;
  o.body.mesh = std::move(mesh);
  o.body.position = at;
  o.body.velocity = {};
  return o;
}

std::unique_ptr<Simulator> make_world(const Scene& scene, const SoftBodyModel& robot) {
  Result<std::unique_ptr<Simulator>> made = make_native_simulator(scene, robot);
  EXPECT_TRUE(made.ok());
  return made.ok() ? std::move(made).value() : nullptr;
}

Vec3 momentum_of(std::span<const Vec3> v, const SoftBodyModel& model) {
  Vec3 p;
  for (std::size_t i = 0; i < v.size(); ++i) p += v[i] * model.masses[i];
  return p;
}

Vec3 centroid_of(std::span<const Vec3> x) {
  Vec3 c;
  for (const Vec3& p : x) c += p;
  return c * (1.0 / static_cast<double>(x.size()));
}

// The generalised winding number of a closed mesh around p: 1 inside, 0 outside.
double winding_number(const Vec3& p, std::span<const Vec3> x, const std::vector<Face>& faces) {
  double sum = 0.0;
  for (const Face& f : faces) {
    const Vec3 a = x[f[0]] - p;
    const Vec3 b = x[f[1]] - p;
    const Vec3 c = x[f[2]] - p;
    const double la = norm(a);
    const double lb = norm(b);
    const double lc = norm(c);
    const double numerator = dot(a, cross(b, c));
    const double denominator = la * lb * lc + dot(a, b) * lc + dot(b, c) * la + dot(c, a) * lb;
    sum += 2.0 * std::atan2(numerator, denominator);
  }
  return sum / (4.0 * std::numbers::pi);
}

// How many nodes of `x` lie inside the closed mesh (y, faces).
int nodes_inside(std::span<const Vec3> x, std::span<const Vec3> y, const std::vector<Face>& faces) {
  int inside = 0;
  for (const Vec3& p : x) inside += winding_number(p, y, faces) > 0.5 ? 1 : 0;
  return inside;
}

// Whether the segment p0 → p1 passes through triangle (a, b, c) (Möller–Trumbore).
bool segment_hits_triangle(const Vec3& p0, const Vec3& p1, const Vec3& a, const Vec3& b,
                           const Vec3& c) {
  const Vec3 d = p1 - p0;
  const Vec3 e1 = b - a;
  const Vec3 e2 = c - a;
  const Vec3 h = cross(d, e2);
  const double det = dot(e1, h);
  if (std::abs(det) < 1e-18) return false;
  const double inv = 1.0 / det;
  const Vec3 s = p0 - a;
  const double u = dot(s, h) * inv;
  if (u < 0.0 || u > 1.0) return false;
  const Vec3 q = cross(s, e1);
  const double v = dot(d, q) * inv;
  if (v < 0.0 || u + v > 1.0) return false;
  const double t = dot(e2, q) * inv;
  return t >= 0.0 && t <= 1.0;
}

// Two equal free balls (level 2, 162 nodes each) 0.3 m apart, closing at 2 m/s, no gravity.
struct HeadOn {
  Scene scene = empty_scene();
  SoftBodyModel robot;
  static constexpr double kSpeed = 1.0;
  static constexpr double kRadius = 0.1;
  HeadOn() {
    scene.body.velocity = {kSpeed, 0.0, 0.0};
    scene.body.restitution = 0.0;
    scene.simulation.dt = 2e-4;
    robot = icosphere_model(scene, 2, kRadius, {-0.15, 0.0, 0.0});
    SoftObstacle other =
        soft_obstacle(scene, "other", make_icosphere(2, kRadius), {0.15, 0.0, 0.0});
    other.body.velocity = {-kSpeed, 0.0, 0.0};
    scene.soft_obstacles.push_back(other);
  }
};

TEST(NativeSoftWorld, HeadOnCollisionConservesMomentumAndNeverInterpenetrates) {
  const auto started = std::chrono::steady_clock::now();
  HeadOn setup;
  auto sim = make_world(setup.scene, setup.robot);
  ASSERT_TRUE(sim);
  ASSERT_EQ(sim->soft_obstacle_count(), 1U);
  const SoftBodyModel& robot = sim->model();
  const SoftBodyModel& other = *sim->soft_obstacle_model(0);
  const double mass = robot.total_mass;
  const double scale = 2.0 * mass * HeadOn::kSpeed;  // Σ m|v| at the start
  double worst_drift = 0.0;
  int worst_inside = 0;
  int contact_steps = 0;
  const int steps = 1500;  // 0.3 s: contact from about 0.05 s, apart again well before the end
  for (int s = 0; s < steps; ++s) {
    ASSERT_TRUE(sim->step(setup.scene.simulation.dt).ok()) << sim->status().message;
    const Vec3 total = momentum_of(sim->velocities(), robot) +
                       momentum_of(sim->soft_obstacle_velocities(0), other);
    worst_drift = std::max(worst_drift, norm(total) / scale);
    if (sim->last_stats().soft_contact_count > 0) ++contact_steps;
    if (s % 10 == 0) {
      worst_inside =
          std::max({worst_inside,
                    nodes_inside(sim->positions(), sim->soft_obstacle_positions(0), other.faces),
                    nodes_inside(sim->soft_obstacle_positions(0), sim->positions(), robot.faces)});
    }
  }
  // Internal forces and the contact impulses come in equal and opposite pairs: what is left is
  // rounding.
  EXPECT_LT(worst_drift, 1e-12);
  EXPECT_GT(contact_steps, 10);
  EXPECT_EQ(worst_inside, 0);
  // Exchanged momentum: each ball's centre-of-mass velocity after the collision. A restitution-0
  // contact of two rigid equal balls would stop both (exchange m·v); elastic balls give back
  // their stored energy (exchange up to 2·m·v). The two stay exact mirror images.
  const double v_robot = momentum_of(sim->velocities(), robot).x / mass;
  const double v_other = momentum_of(sim->soft_obstacle_velocities(0), other).x / mass;
  const double exchanged = mass * (HeadOn::kSpeed - v_robot);
  std::printf(
      "head-on: momentum drift %.3g (relative), rebound %.6f / %.6f m/s, exchanged "
      "%.6f kg m/s (m v = %.6f), %d contact steps\n",
      worst_drift, v_robot, v_other, exchanged, mass * HeadOn::kSpeed, contact_steps);
  EXPECT_NEAR(v_robot, -v_other, 1e-9);
  EXPECT_GE(exchanged, 0.99 * mass * HeadOn::kSpeed);
  EXPECT_LE(exchanged, 2.0 * mass * HeadOn::kSpeed);
  EXPECT_LT(v_robot, 0.0);  // moving apart: the contact let go
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::printf("head-on: %.2f s\n", seconds);
}

// A pillow: a flattened pressurised ellipsoid (642 nodes) over a floor, its bottom nodes
// anchored; a ball dropped on it.
struct Pillow {
  Scene scene = empty_scene();
  SoftBodyModel robot;
  static constexpr double kThickness = 0.08;  // semi-axis in y
  Pillow() {
    scene.world.gravity = {0.0, -9.81, 0.0};
    scene.simulation.dt = 2.5e-4;
    scene.simulation.drag = 6.0;
    Obstacle floor;
    floor.kind = ObstacleKind::kPlane;
    floor.name = "floor";
    floor.normal = {0.0, 1.0, 0.0};
    floor.offset = 0.0;
    scene.obstacles = {floor};
    const Vec3 at{0.0, kThickness + 0.01, 0.0};
    SoftObstacle pillow =
        soft_obstacle(scene, "pillow", make_ellipsoid(3, {0.3, kThickness, 0.3}), at);
    // Stiff and lightly pressurised, so that its rest shape is near its inflated one.
    pillow.body.stiffness = 3000.0;
    pillow.body.damping = 0.5;
    pillow.body.gas_amount = 5.0;
    pillow.anchors = {{{-1.0, 0.0, -1.0}, {1.0, at.y - 0.6 * kThickness, 1.0}}};
    scene.soft_obstacles.push_back(pillow);
    robot = icosphere_model(scene, 2, 0.1, {0.0, at.y + kThickness + 0.1 + 0.03, 0.0});
  }
};

TEST(NativeSoftWorld, BallComesToRestOnAnchoredPillow) {
  for (const Integrator integrator :
       {Integrator::kSemiImplicitEuler, Integrator::kRk4, Integrator::kImplicitEuler}) {
    Pillow setup;
    setup.scene.simulation.integrator = integrator;
    // Semi-implicit Euler to rest; the others long enough to press the pillow (pinned nodes).
    const double seconds = integrator == Integrator::kSemiImplicitEuler ? 1.5 : 0.12;
    if (integrator == Integrator::kImplicitEuler) setup.scene.simulation.dt = 1e-3;
    auto sim = make_world(setup.scene, setup.robot);
    ASSERT_TRUE(sim);
    const SoftBodyModel& pillow = *sim->soft_obstacle_model(0);
    int pinned = 0;
    for (const std::uint8_t p : pillow.pinned) pinned += p;
    ASSERT_GT(pinned, 20);
    const std::vector<Vec3> rest = pillow.rest_positions;
    const auto steps = static_cast<int>(std::lround(seconds / setup.scene.simulation.dt));
    int worst_inside = 0;
    for (int s = 0; s < steps; ++s) {
      ASSERT_TRUE(sim->step(setup.scene.simulation.dt).ok()) << sim->status().message;
      // No ball node inside the pillow (the pillow may dent, not be entered).
      if (s % 150 == 0) {
        worst_inside =
            std::max(worst_inside,
                     nodes_inside(sim->positions(), sim->soft_obstacle_positions(0), pillow.faces));
      }
    }
    const std::span<const Vec3> x = sim->soft_obstacle_positions(0);
    const std::span<const Vec3> v = sim->soft_obstacle_velocities(0);
    for (std::size_t i = 0; i < pillow.node_count(); ++i) {
      if (pillow.pinned[i] == 0) continue;
      // Bit-exact: a pinned node is never moved, by any integrator or contact.
      EXPECT_EQ(x[i].x, rest[i].x);
      EXPECT_EQ(x[i].y, rest[i].y);
      EXPECT_EQ(x[i].z, rest[i].z);
      EXPECT_EQ(norm(v[i]), 0.0);
    }
    EXPECT_EQ(worst_inside, 0);
    const Vec3 c = centroid_of(sim->positions());
    const double speed = norm(momentum_of(sim->velocities(), sim->model())) / 1.0;
    std::printf(
        "pillow (integrator %d, %.2f s): ball centroid y %.5f m, speed %.3g m/s, "
        "pillow top %.5f m at rest\n",
        static_cast<int>(integrator), seconds, c.y, speed, 2.0 * Pillow::kThickness + 0.01);
    EXPECT_GT(c.y, 0.1);  // above the floor: the pillow holds it
    if (integrator == Integrator::kSemiImplicitEuler) {
      EXPECT_LT(speed, 0.02);                     // at rest
      EXPECT_GT(c.y, Pillow::kThickness + 0.01);  // on the pillow, not through it
      EXPECT_LT(c.y, 2.0 * Pillow::kThickness + 0.01 + 0.1 + 0.01);  // resting on it
    }
  }
}

// A curtain: a 0.6 m cloth anchored along its top edge in a doorway between two boxes; the ball
// is pushed through it by an external force.
TEST(NativeSoftWorld, BallPushesThroughCurtainWithoutCrossingIt) {
  Scene scene = empty_scene();
  scene.world.gravity = {0.0, -9.81, 0.0};
  scene.simulation.dt = 2e-4;
  scene.simulation.drag = 0.5;
  Obstacle floor;
  floor.kind = ObstacleKind::kPlane;
  floor.name = "floor";
  floor.normal = {0.0, 1.0, 0.0};
  scene.obstacles.push_back(floor);
  for (const double side : {-1.0, 1.0}) {
    Obstacle post;
    post.kind = ObstacleKind::kBox;
    post.name = side < 0 ? "left" : "right";
    post.center = {side * 0.45, 0.4, 0.0};
    post.half_extents = {0.12, 0.4, 0.1};
    scene.obstacles.push_back(post);
  }
  SoftObstacle curtain = soft_obstacle(scene, "curtain", make_sheet(0.6, 0.6, 12), {0, 0.33, 0});
  curtain.body.gas_amount = 0.0;
  curtain.body.mass = 0.1;
  curtain.body.stiffness = 200.0;
  curtain.body.bending_stiffness = 0.0;
  curtain.anchors = {{{-1.0, 0.62, -0.05}, {1.0, 0.7, 0.05}}};
  scene.soft_obstacles.push_back(curtain);
  const SoftBodyModel robot = icosphere_model(scene, 2, 0.1, {0.0, 0.105, -0.3});
  auto sim = make_world(scene, robot);
  ASSERT_TRUE(sim);
  const SoftBodyModel& sheet = *sim->soft_obstacle_model(0);
  const std::size_t n = robot.node_count();
  const std::vector<Vec3> push(n, Vec3{0.0, 0.0, 6.0 / static_cast<double>(n)});
  std::vector<Vec3> before(n);
  int crossings = 0;
  int contact_steps = 0;
  const int steps = 5000;  // 1 s
  for (int s = 0; s < steps; ++s) {
    std::copy(sim->positions().begin(), sim->positions().end(), before.begin());
    sim->set_external_forces(push);
    ASSERT_TRUE(sim->step(scene.simulation.dt).ok()) << sim->status().message;
    if (sim->last_stats().soft_contact_count > 0) ++contact_steps;
    // Crossings counted independently of the stage: the node's segment over the step against
    // the sheet's triangles where they ended.
    const std::span<const Vec3> x = sim->positions();
    const std::span<const Vec3> y = sim->soft_obstacle_positions(0);
    for (std::size_t i = 0; i < n; ++i) {
      for (const Face& f : sheet.faces) {
        const Vec3& a = y[f[0]];
        if (squared_norm(a - x[i]) > 0.01) continue;  // 0.1 m: a node moves mm per step
        if (segment_hits_triangle(before[i], x[i], a, y[f[1]], y[f[2]])) ++crossings;
      }
    }
  }
  const Vec3 c = centroid_of(sim->positions());
  std::printf("curtain: ball centroid z %.3f m after 1 s, %d contact steps, %d crossings\n", c.z,
              contact_steps, crossings);
  EXPECT_GT(contact_steps, 100);
  EXPECT_EQ(crossings, 0);
  EXPECT_GT(c.z, 0.25);  // through the doorway
}

TEST(NativeSoftWorld, SnapshotRestoresEveryBodyBitExactly) {
  HeadOn setup;
  auto sim = make_world(setup.scene, setup.robot);
  ASSERT_TRUE(sim);
  const double dt = setup.scene.simulation.dt;
  for (int s = 0; s < 200; ++s) ASSERT_TRUE(sim->step(dt).ok());
  const SimSnapshot snap = sim->snapshot();
  const auto run = [&] {
    std::vector<Vec3> out;
    for (int s = 0; s < 300; ++s) EXPECT_TRUE(sim->step(dt).ok());
    out.assign(sim->positions().begin(), sim->positions().end());
    out.insert(out.end(), sim->soft_obstacle_positions(0).begin(),
               sim->soft_obstacle_positions(0).end());
    out.insert(out.end(), sim->soft_obstacle_velocities(0).begin(),
               sim->soft_obstacle_velocities(0).end());
    return out;
  };
  const std::vector<Vec3> first = run();
  ASSERT_TRUE(sim->restore(snap).ok());
  EXPECT_EQ(sim->step_count(), 200);
  const std::vector<Vec3> second = run();
  ASSERT_EQ(first.size(), second.size());
  int differing = 0;
  for (std::size_t i = 0; i < first.size(); ++i) {
    differing +=
        first[i].x != second[i].x || first[i].y != second[i].y || first[i].z != second[i].z;
  }
  EXPECT_EQ(differing, 0);

  // A single-body snapshot is refused by the world, and the world's by a single body.
  Scene alone = setup.scene;
  alone.soft_obstacles.clear();
  auto single = make_native(alone, setup.robot);
  ASSERT_TRUE(single);
  const SnapshotCheck into_world = sim->restore(single->snapshot());
  EXPECT_FALSE(into_world.ok());
  EXPECT_NE(into_world.message.find("body alone"), std::string::npos) << into_world.message;
  const SnapshotCheck into_single = single->restore(sim->snapshot());
  EXPECT_FALSE(into_single.ok());
  EXPECT_NE(into_single.message.find("soft obstacles"), std::string::npos) << into_single.message;
}

// Three bodies (the head-on pair, in contact from about step 250, and a third ball at rest beside
// them) stepped at once over the
// world's pool: the states are the same, bit for bit, at 1, 2 and 3 threads, and the world says
// how many it used.
TEST(NativeSoftWorld, BodiesSteppedAtOnceAreBitIdenticalAtAnyThreadCount) {
  HeadOn setup;
  setup.scene.soft_obstacles.push_back(
      soft_obstacle(setup.scene, "third", make_icosphere(2, HeadOn::kRadius), {0.0, 0.3, 0.0}));
  const auto run = [&](int threads) {
    Scene scene = setup.scene;
    scene.simulation.threads = threads;
    auto sim = make_world(scene, setup.robot);
    EXPECT_TRUE(sim);
    if (!sim) return std::pair<std::vector<Vec3>, int>{};
    int contact_steps = 0;
    for (int s = 0; s < 400; ++s) {
      EXPECT_TRUE(sim->step(scene.simulation.dt).ok()) << s;
      contact_steps += sim->last_stats().soft_contact_count > 0 ? 1 : 0;
    }
    EXPECT_GT(contact_steps, 10);  // the coupling ran between the parallel steps
    std::vector<Vec3> out(sim->positions().begin(), sim->positions().end());
    for (std::size_t o = 0; o < sim->soft_obstacle_count(); ++o) {
      out.insert(out.end(), sim->soft_obstacle_positions(o).begin(),
                 sim->soft_obstacle_positions(o).end());
      out.insert(out.end(), sim->soft_obstacle_velocities(o).begin(),
                 sim->soft_obstacle_velocities(o).end());
    }
    return std::pair<std::vector<Vec3>, int>{out, sim->threads()};
  };
  const auto [one, one_threads] = run(1);
  ASSERT_EQ(one.size(), 162U * 5U);
  EXPECT_EQ(one_threads, 1);
  for (const int threads : {2, 3}) {
    const auto [many, used] = run(threads);
    EXPECT_EQ(used, threads);
    ASSERT_EQ(many.size(), one.size());
    EXPECT_EQ(std::memcmp(many.data(), one.data(), one.size() * sizeof(Vec3)), 0) << threads;
  }
  // auto: 486 nodes in all, below the threshold where threads pay.
  EXPECT_EQ(run(0).second, 1);
}

// A tree refitted to moved triangles answers box queries exactly like brute force over them.
TEST(NativeSoftWorld, RefittedTreeFindsEveryOverlappingTriangle) {
  TriMesh mesh = make_icosphere(3, 0.5);
  TriangleBvh bvh(mesh.vertices, mesh.faces);
  UnitNoise noise(7);
  std::vector<Vec3> moved = mesh.vertices;
  for (Vec3& p : moved) p = p * 1.7 + Vec3{noise(), noise(), noise()} * 0.05 + Vec3{0.3, 0, 0};
  std::vector<Aabb> boxes(mesh.faces.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const Face& t = mesh.faces[f];
    boxes[f] = {component_min(moved[t[0]], component_min(moved[t[1]], moved[t[2]])),
                component_max(moved[t[0]], component_max(moved[t[1]], moved[t[2]]))};
  }
  bvh.refit(boxes);
  int missed = 0;
  int found = 0;
  for (int q = 0; q < 200; ++q) {
    const Vec3 centre = Vec3{noise(), noise(), noise()} * 0.9 + Vec3{0.3, 0, 0};
    const Vec3 half{0.05, 0.05, 0.05};
    const Vec3 lo = centre - half;
    const Vec3 hi = centre + half;
    std::vector<std::uint8_t> seen(mesh.faces.size(), 0);
    bvh.for_each_candidate(lo, hi, [&](std::int32_t t) { seen[static_cast<std::size_t>(t)] = 1; });
    for (std::size_t f = 0; f < boxes.size(); ++f) {
      const Aabb& b = boxes[f];
      const bool overlaps = b.min.x <= hi.x && b.max.x >= lo.x && b.min.y <= hi.y &&
                            b.max.y >= lo.y && b.min.z <= hi.z && b.max.z >= lo.z;
      if (overlaps) ++found;
      if (overlaps && seen[f] == 0) ++missed;
    }
  }
  EXPECT_GT(found, 100);
  EXPECT_EQ(missed, 0);
}

TEST(NativeSoftWorld, SceneWithoutSoftObstaclesIsTheSingleBody) {
  Scene scene = empty_scene();
  scene.body.velocity = {0.3, 0.0, 0.0};
  const SoftBodyModel robot = icosphere_model(scene, 1, 0.2);
  auto sim = make_native(scene, robot);
  ASSERT_TRUE(sim);
  EXPECT_EQ(sim->soft_obstacle_count(), 0U);
  EXPECT_EQ(dynamic_cast<native::NativeWorld*>(sim.get()), nullptr);
  for (int s = 0; s < 10; ++s) sim->step(1e-3);
  for (const StageTime& stage : sim->last_stats().stages) EXPECT_NE(stage.name, "soft_contacts");
}

TEST(NativeSoftWorld, WorldReportsSoftContactStage) {
  HeadOn setup;
  auto sim = make_world(setup.scene, setup.robot);
  ASSERT_TRUE(sim);
  sim->step(setup.scene.simulation.dt);
  const std::vector<StageTime>& stages = sim->last_stats().stages;
  ASSERT_FALSE(stages.empty());
  EXPECT_EQ(stages.back().name, "soft_contacts");
}

}  // namespace
}  // namespace softplan::test
