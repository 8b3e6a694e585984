// The native FEM against analytic results: a cantilever under its own weight vs Euler–Bernoulli,
// a block under a uniform end load vs E·strain and ν; the implicit integrator with tets
// (momentum, statics, restores), and tet bodies resting on floors.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "sim/fem_test_support.hpp"

namespace softplan {
namespace {

using test::tet_box_model;

constexpr double kGravity = 9.81;

Scene implicit_scene(double gravity) {
  Scene scene = test::empty_scene();
  scene.world.gravity = {0.0, -gravity, 0.0};
  scene.simulation.integrator = Integrator::kImplicitEuler;
  scene.simulation.newton_iterations = 200;
  // 1e-4 m/s at dt = 1 s: a force imbalance below 1e-5 g per node.
  scene.simulation.newton_tolerance = 1e-4;
  return scene;
}

// Pins every node with x ≤ x_max (kept in `masses`, inverse mass 0).
void pin_below_x(SoftBodyModel& model, double x_max) {
  model.pinned.assign(model.node_count(), 0);
  for (std::size_t i = 0; i < model.node_count(); ++i) {
    if (model.rest_positions[i].x <= x_max) {
      model.pinned[i] = 1;
      model.inverse_masses[i] = 0.0;
    }
  }
}

// The static solution: backward Euler steps so long (dt ≫ the slowest period) that the inertia
// term is negligible; each Newton solve is then the static one (the last step moves the tip by
// less than the reported digits).
void solve_statics(Simulator& sim, int steps, double dt) {
  for (int n = 0; n < steps; ++n) ASSERT_TRUE(sim.step(dt).ok()) << sim.status().message;
}

struct BeamResult {
  double tip = 0.0;       // m, mean downward deflection of the free end's nodes
  double expected = 0.0;  // m, qL⁴/(8EI)
};

BeamResult cantilever(ElasticModel elastic, int resolution) {
  const double length = 1.0;
  const double side = 0.1;
  const double youngs = 1e8;
  const double density = 1000.0;
  SoftBodyModel model =
      tet_box_model({length, side, side}, resolution, elastic, youngs, 0.3, density);
  pin_below_x(model, -0.5 * length + 1e-9);
  auto sim = test::make_native(implicit_scene(kGravity), model);
  BeamResult r;
  if (!sim) return r;
  solve_statics(*sim, 4, 1.0);
  double sum = 0.0;
  int count = 0;
  for (std::size_t i = 0; i < model.node_count(); ++i) {
    if (model.rest_positions[i].x < 0.5 * length - 1e-9) continue;
    sum += model.rest_positions[i].y - sim->positions()[i].y;
    ++count;
  }
  r.tip = sum / count;
  const double q = density * kGravity * side * side;  // N/m
  const double inertia = side * side * side * side / 12.0;
  r.expected = q * std::pow(length, 4) / (8.0 * youngs * inertia);
  return r;
}

// Linear tets lock in bending: the coarse beam is too stiff, and refining it converges towards
// Euler–Bernoulli (measured tip errors 0.78, 0.49, 0.21 at 1, 2, 4 elements through the depth;
// both models alike at this small strain, 1.5e-3 of the length; the rest of the gap is locking
// and the clamped end).
TEST(Cantilever, ConvergesToEulerBernoulliUnderRefinement) {
  double previous_error = 1.0;
  for (const int resolution : {10, 20, 40}) {
    const BeamResult r = cantilever(ElasticModel::kCorotated, resolution);
    const double error = std::abs(r.tip - r.expected) / r.expected;
    std::printf("cantilever N=%d: tip %.5g m, Euler-Bernoulli %.5g m, error %.3f\n", resolution,
                r.tip, r.expected, error);
    EXPECT_LT(r.tip, r.expected);  // locking only ever stiffens
    EXPECT_LT(error, 0.8 * previous_error);
    previous_error = error;
  }
  EXPECT_LT(previous_error, 0.25);
}

TEST(Cantilever, NeoHookeanAgreesWithCorotatedAtSmallStrain) {
  for (const int resolution : {10, 20}) {
    const BeamResult corotated = cantilever(ElasticModel::kCorotated, resolution);
    const BeamResult neo = cantilever(ElasticModel::kNeoHookean, resolution);
    ASSERT_GT(corotated.tip, 0.0);
    EXPECT_NEAR(neo.tip, corotated.tip, 1e-3 * corotated.tip);
  }
}

// A free block under equal and opposite uniform tractions σ on its ±y faces (each boundary
// triangle's σA split over its corners, the consistent load of linear elements): linear tets
// reproduce a uniform stress exactly, so at small strain ε_y = σ/E and the free lateral faces
// contract by ν σ/E. The block is pulled, not pushed: under compressive dead loads a free body's
// upright equilibrium is unstable to rotation (the load potential is largest there), and the
// solver duly finds the block turned over, in tension.
TEST(LoadedBlock, AxialStrainIsStressOverEAndLateralIsNu) {
  for (const ElasticModel elastic : {ElasticModel::kCorotated, ElasticModel::kNeoHookean}) {
    const double side = 0.1;
    const double youngs = 1e6;
    const double poisson = 0.3;
    const double stress = 1e3;  // Pa, tensile: strain 1e-3
    SoftBodyModel model = tet_box_model({side, side, side}, 4, elastic, youngs, poisson, 1000.0);
    Scene scene = implicit_scene(0.0);
    auto sim = test::make_native(scene, model);
    ASSERT_NE(sim, nullptr);
    std::vector<Vec3> load(model.node_count());
    const double half = 0.5 * side;
    for (const Face& f : model.faces) {
      const Vec3 a = model.rest_positions[f[0]];
      const Vec3 b = model.rest_positions[f[1]];
      const Vec3 c = model.rest_positions[f[2]];
      const Vec3 area = cross(b - a, c - a) * 0.5;  // outward
      if (std::abs(std::abs(a.y) - half) > 1e-12 || std::abs(b.y - a.y) > 1e-12 ||
          std::abs(c.y - a.y) > 1e-12)
        continue;
      for (int k = 0; k < 3; ++k) load[f[k]] += area * (stress / 3.0);  // pulls outward
    }
    for (int n = 0; n < 6; ++n) {
      sim->set_external_forces(load);
      ASSERT_TRUE(sim->step(0.1).ok()) << sim->status().message;
    }
    // The strains from the faces' mean positions.
    double top = 0.0, bottom = 0.0, right = 0.0, left = 0.0;
    int n_top = 0, n_bottom = 0, n_right = 0, n_left = 0;
    for (std::size_t i = 0; i < model.node_count(); ++i) {
      const Vec3 r = model.rest_positions[i];
      const Vec3 x = sim->positions()[i];
      if (r.y > half - 1e-9) top += x.y, ++n_top;
      if (r.y < -half + 1e-9) bottom += x.y, ++n_bottom;
      if (r.x > half - 1e-9) right += x.x, ++n_right;
      if (r.x < -half + 1e-9) left += x.x, ++n_left;
    }
    const double axial = (top / n_top - bottom / n_bottom) / side - 1.0;
    const double lateral = (right / n_right - left / n_left) / side - 1.0;
    const double expected = stress / youngs;
    std::printf("block: axial %.6g (%.6g), lateral %.6g (-%.6g)\n", axial, expected, lateral,
                poisson * expected);
    // At strain 1e-3 (measured: corotated 1e-5, Neo-Hookean 7e-4 relative, its nonlinearity).
    EXPECT_NEAR(axial, expected, 2e-3 * expected);
    EXPECT_NEAR(lateral, -poisson * expected, 2e-3 * poisson * expected);
  }
}

// The same block compressed: standing on a frictionless floor with a uniform load σ on its top
// face (the floor's contact reaction is the other plate): ε_y = −σ/E, lateral +νσ/E. The axial
// strain is measured between the top face and the mid-height layer of nodes: the floor's penalty
// contact is compliant and uneven (its stiffness scales with each node's lumped mass), which
// bends the bottom layer by a few 1e-5 m.
TEST(LoadedBlock, CompressedOnAFrictionlessFloor) {
  const double side = 0.1;
  const double youngs = 1e6;
  const double poisson = 0.3;
  const double stress = 1e3;
  const BodySettings body =
      test::tet_body({side, side, side}, 4, ElasticModel::kCorotated, youngs, poisson, 1000.0);
  TetMesh placed = body.tet_mesh;
  Scene scene = implicit_scene(0.0);
  for (Vec3& v : placed.vertices) v.y += 0.5 * side + scene.simulation.contact_margin;
  const SoftBodyModel model = build_volumetric_model(placed, body);
  Obstacle floor;
  floor.kind = ObstacleKind::kPlane;
  floor.name = "floor";
  floor.friction = 0.0;
  scene.obstacles = {floor};
  scene.body.friction = 0.0;
  auto sim = test::make_native(scene, model);
  ASSERT_NE(sim, nullptr);
  std::vector<Vec3> load(model.node_count());
  const double top_y = side + scene.simulation.contact_margin;
  for (const Face& f : model.faces) {
    const Vec3 a = model.rest_positions[f[0]];
    const Vec3 b = model.rest_positions[f[1]];
    const Vec3 c = model.rest_positions[f[2]];
    if (std::abs(a.y - top_y) > 1e-12 || std::abs(b.y - top_y) > 1e-12 ||
        std::abs(c.y - top_y) > 1e-12)
      continue;
    const Vec3 area = cross(b - a, c - a) * 0.5;
    for (int k = 0; k < 3; ++k) load[f[k]] -= area * (stress / 3.0);
  }
  for (int n = 0; n < 6; ++n) {
    sim->set_external_forces(load);
    ASSERT_TRUE(sim->step(0.1).ok()) << sim->status().message;
  }
  double top = 0.0, middle = 0.0, right = 0.0, left = 0.0;
  int n_top = 0, n_middle = 0, n_right = 0, n_left = 0;
  for (std::size_t i = 0; i < model.node_count(); ++i) {
    const Vec3 r = model.rest_positions[i];
    const Vec3 x = sim->positions()[i];
    if (r.y > top_y - 1e-9) top += x.y, ++n_top;
    if (std::abs(r.y - (top_y - 0.5 * side)) < 1e-9) middle += x.y, ++n_middle;
    if (r.x > 0.5 * side - 1e-9) right += x.x, ++n_right;
    if (r.x < -0.5 * side + 1e-9) left += x.x, ++n_left;
  }
  ASSERT_GT(n_middle, 0);
  const double axial = (top / n_top - middle / n_middle) / (0.5 * side) - 1.0;
  const double lateral = (right / n_right - left / n_left) / side - 1.0;
  const double expected = stress / youngs;
  std::printf("compressed: axial %.6g (-%.6g), lateral %.6g (%.6g)\n", axial, expected, lateral,
              poisson * expected);
  // Measured: axial 1.1e-3, lateral 6e-3 relative (the bottom layer's uneven support).
  EXPECT_NEAR(axial, -expected, 1e-2 * expected);
  EXPECT_NEAR(lateral, poisson * expected, 1e-2 * poisson * expected);
}

// Linear momentum only: backward Euler itself damps a rigid spin (by 1/√(1 + (ω dt)²) a step).
TEST(Implicit, FreeBodyKeepsItsLinearMomentum) {
  for (const ElasticModel elastic : {ElasticModel::kCorotated, ElasticModel::kNeoHookean}) {
    const SoftBodyModel model =
        tet_box_model({0.2, 0.1, 0.08}, 4, elastic, 2e4, 0.3, 1000.0, 0.002);
    auto sim = test::make_native(implicit_scene(0.0), model);
    ASSERT_NE(sim, nullptr);
    std::vector<Vec3> x = model.rest_positions;
    std::vector<Vec3> v(x.size());
    const Vec3 omega{1.0, 3.0, -2.0};
    for (std::size_t i = 0; i < x.size(); ++i) {
      x[i] = Vec3{x[i].x * 1.05, x[i].y, x[i].z};
      v[i] = cross(omega, x[i]) + Vec3{0.3, -0.1, 0.2};
    }
    test::set_state(*sim, x, v);
    const Vec3 p0 = test::linear_momentum(*sim);
    const double dt = 10.0 * test::semi_implicit_stable_dt(model);
    for (int n = 0; n < 50; ++n) ASSERT_TRUE(sim->step(dt).ok()) << sim->status().message;
    EXPECT_LT(norm(test::linear_momentum(*sim) - p0), 1e-12 * norm(p0) * 10.0);
  }
}

// A restored tet body continues bit for bit (the state is the same flat arrays).
TEST(Restore, ATetBodyContinuesBitExactly) {
  for (const Integrator integrator : {Integrator::kSemiImplicitEuler, Integrator::kImplicitEuler}) {
    const SoftBodyModel model =
        tet_box_model({0.2, 0.1, 0.1}, 3, ElasticModel::kNeoHookean, 2e4, 0.3, 1000.0, 0.01);
    Scene scene = implicit_scene(kGravity);
    scene.simulation.integrator = integrator;
    scene.body.velocity = {0.5, 0.0, 0.2};
    auto sim = test::make_native(scene, model);
    ASSERT_NE(sim, nullptr);
    const double dt = 0.5 * test::semi_implicit_stable_dt(model);
    for (int n = 0; n < 20; ++n) ASSERT_TRUE(sim->step(dt).ok());
    const SimSnapshot snap = sim->snapshot();
    for (int n = 0; n < 20; ++n) ASSERT_TRUE(sim->step(dt).ok());
    const std::vector<Vec3> first(sim->positions().begin(), sim->positions().end());
    auto other = test::make_native(scene, model);
    ASSERT_TRUE(other->restore(snap).ok());
    for (int n = 0; n < 20; ++n) ASSERT_TRUE(other->step(dt).ok());
    for (std::size_t i = 0; i < first.size(); ++i) {
      ASSERT_EQ(first[i].x, other->positions()[i].x);
      ASSERT_EQ(first[i].y, other->positions()[i].y);
      ASSERT_EQ(first[i].z, other->positions()[i].z);
    }
  }
}

// A tet block dropped onto a box floor and onto a mesh floor comes to rest on its boundary nodes
// (the unchanged contact stage works on them; interior nodes never reach anything), both
// integrators.
Obstacle box_floor() {
  Obstacle o;
  o.kind = ObstacleKind::kBox;
  o.name = "box";
  o.center = {0.0, -0.5, 0.0};
  o.half_extents = {1.0, 0.5, 1.0};
  return o;
}

Obstacle mesh_floor() {
  Obstacle o;
  o.kind = ObstacleKind::kMesh;
  o.name = "mesh_floor";
  o.mesh.vertices = {{-1.0, 0.0, -1.0}, {1.0, 0.0, -1.0}, {1.0, 0.0, 1.0}, {-1.0, 0.0, 1.0}};
  o.mesh.faces = {{0, 3, 1}, {1, 3, 2}};  // wound upward
  return o;
}

TEST(Floor, ATetBlockComesToRestOnABoxAndAMeshFloor) {
  for (const Integrator integrator : {Integrator::kSemiImplicitEuler, Integrator::kImplicitEuler}) {
    for (const Obstacle& floor : {box_floor(), mesh_floor()}) {
      const double side = 0.1;
      const BodySettings body =
          test::tet_body({side, side, side}, 3, ElasticModel::kCorotated, 1e5, 0.3, 1000.0, 0.002);
      TetMesh placed = body.tet_mesh;
      for (Vec3& v : placed.vertices) v += Vec3{0.1, 0.5 * side + 0.02, -0.05};
      const SoftBodyModel model = build_volumetric_model(placed, body);
      Scene scene = test::empty_scene();
      scene.world.gravity = {0.0, -kGravity, 0.0};
      scene.obstacles = {floor};
      scene.simulation.integrator = integrator;
      scene.simulation.drag = 5.0;
      auto sim = test::make_native(scene, model);
      ASSERT_NE(sim, nullptr);
      const double dt = 0.5 * test::semi_implicit_stable_dt(model) *
                        (integrator == Integrator::kImplicitEuler ? 10.0 : 1.0);
      const int steps = static_cast<int>(1.5 / dt);
      double lowest = 1.0;
      for (int n = 0; n < steps; ++n) {
        ASSERT_TRUE(sim->step(dt).ok()) << sim->status().message;
        for (const Vec3& p : sim->positions()) lowest = std::min(lowest, p.y);
      }
      EXPECT_GT(lowest, -0.01 * side) << floor.name;
      EXPECT_LT(sim->last_stats().kinetic_energy, 1e-6) << floor.name;
      // Resting: the bottom face sits on the floor (at the contact margin), the rest above it.
      double bottom = 1.0;
      for (const Vec3& p : sim->positions()) bottom = std::min(bottom, p.y);
      EXPECT_LT(std::abs(bottom - scene.simulation.contact_margin), 0.01 * side) << floor.name;
      EXPECT_GT(mass_centroid(model, sim->positions()).y, 0.45 * side) << floor.name;
    }
  }
}

}  // namespace
}  // namespace softplan
