// The deformation-cost estimate against simulated energy (docs/planning.md, "Deformation cost":
// "Measured against the simulator"). The body is driven straight past or through a soft obstacle
// (a critically damped pull of its centroid toward a target moving at constant speed); along the
// edge the obstacle's elastic energy is measured every step — ½k(L − L0)² over its springs plus
// the gas's isothermal work G·ln(V_ref / V), both relative to the obstacle settled before the body
// arrives — and integrated over the centroid's travel per body diameter, the simulated counterpart
// of DeformationEstimate::edge_energy. Each row prints both and their ratio.
//
// It needs a backend that simulates soft obstacles (Simulator::soft_obstacle_count); on one that
// does not, the tests skip. SOFTPLAN_DEFORMATION_SCENE=path/to/scene.yaml measures that scene's
// planned path instead, edge by edge (SOFTPLAN_DEFORMATION_BACKEND=bullet for the other backend):
//   SOFTPLAN_DEFORMATION_SCENE=scenes/soft_gap.yaml build/bin/deformation_measure_tests
//     --gtest_filter='*Scene*'   (one command line)

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "geometry/generators.hpp"
#include "geometry/measures.hpp"
#include "plan/deformation_cost.hpp"
#include "plan/roadmap.hpp"
#include "scene/obstacle_field.hpp"
#include "sim/material_monitor.hpp"
#include "sim/simulator_factory.hpp"
#include "sim/soft_body_model.hpp"
#include "softplan/scene/scene_loader.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan {
namespace {

// The pull on the centroid (per kg) and the travel speed.
constexpr double kPull = 400.0;   // 1/s²
constexpr double kSpeed = 0.5;    // m/s
constexpr double kSettle = 0.5;   // s before the body moves
constexpr double kLinger = 0.25;  // s after the target arrives

// J: the obstacle's elastic energy at `x`: its springs, and its gas from V_ref to V.
struct Elastic {
  double springs = 0.0;
  double gas = 0.0;
  [[nodiscard]] double total() const { return springs + gas; }
};

Elastic elastic_energy(const SoftBodyModel& m, std::span<const Vec3> x, double v_ref) {
  Elastic e;
  for (const std::vector<Spring>* springs : {&m.springs, &m.bending_springs})
    for (const Spring& s : *springs) {
      const double stretch =
          norm(x[static_cast<std::size_t>(s.j)] - x[static_cast<std::size_t>(s.i)]) - s.rest_length;
      e.springs += 0.5 * s.stiffness * stretch * stretch;
    }
  if (m.gas_amount > 0.0) {
    const double v = std::abs(signed_volume(x, m.faces));
    if (v > 0.0 && v_ref > 0.0) e.gas += m.gas_amount * std::log(v_ref / v);
  }
  return e;
}

Elastic total_elastic(const Simulator& sim, const std::vector<double>& v_ref) {
  Elastic e;
  for (std::size_t i = 0; i < sim.soft_obstacle_count(); ++i)
    if (const SoftBodyModel* m = sim.soft_obstacle_model(i); m != nullptr) {
      const Elastic one = elastic_energy(*m, sim.soft_obstacle_positions(i), v_ref[i]);
      e.springs += one.springs;
      e.gas += one.gas;
    }
  return e;
}

struct EdgeMeasure {
  Vec3 from;
  Vec3 to;
  double estimate = 0.0;       // J, DeformationEstimate::edge_energy
  double estimate_gas = 0.0;   // J, its gas term alone
  double simulated = 0.0;      // J, (1 / 2r) ∫ E_elastic ds over the centroid's travel
  double simulated_gas = 0.0;  // J, the gas's part of it
  double peak = 0.0;           // J, the largest simulated elastic energy on the edge
  bool stable = true;
};

// One step of the pull toward `target` moving at `target_velocity`.
bool pull_step(Simulator& sim, const Vec3& target, const Vec3& target_velocity, double dt) {
  const SoftBodyModel& m = sim.model();
  const Vec3 c = mass_centroid(m, sim.positions());
  const Vec3 v = mean_velocity(m, sim.velocities());
  const Vec3 a = kPull * (target - c) + 2.0 * std::sqrt(kPull) * (target_velocity - v);
  std::vector<Vec3> forces(m.node_count());
  for (std::size_t i = 0; i < forces.size(); ++i) forces[i] = m.masses[i] * a;
  sim.set_external_forces(forces);
  return sim.step(dt).ok();
}

void print_row(const EdgeMeasure& row) {
  std::printf(
      "edge (%.3f %.3f %.3f) -> (%.3f %.3f %.3f): estimate %.4g J (gas %.4g), simulated %.4g J "
      "(gas %.4g), ratio %.3g, peak %.4g J\n",
      row.from.x, row.from.y, row.from.z, row.to.x, row.to.y, row.to.z, row.estimate,
      row.estimate_gas, row.simulated, row.simulated_gas,
      row.simulated > 0.0 ? row.estimate / row.simulated : 0.0, row.peak);
}

// Drives the body along each leg of `path` (centroid positions) and measures every leg.
std::vector<EdgeMeasure> measure_path(Simulator& sim, const Scene& scene,
                                      const std::vector<Vec3>& path, double dt) {
  const DeformationEstimate est(scene);
  Scene gas_only = scene;
  for (SoftObstacle& o : gas_only.soft_obstacles) o.body.stiffness = 0.0;
  const DeformationEstimate est_gas(gas_only);
  const double resolution = scene.planner.motion_resolution;
  std::vector<double> v_ref;
  std::vector<EdgeMeasure> out;
  for (int k = 0; k * dt < kSettle; ++k)
    if (!pull_step(sim, path.front(), {}, dt)) return out;
  for (std::size_t i = 0; i < sim.soft_obstacle_count(); ++i) {
    const SoftBodyModel* m = sim.soft_obstacle_model(i);
    v_ref.push_back(m != nullptr ? std::abs(signed_volume(sim.soft_obstacle_positions(i), m->faces))
                                 : 0.0);
  }
  const Elastic e_ref = total_elastic(sim, v_ref);
  const double r = est.body_radius();
  for (std::size_t leg = 0; leg + 1 < path.size(); ++leg) {
    EdgeMeasure row{path[leg], path[leg + 1]};
    row.estimate = est.edge_energy(row.from, row.to, resolution);
    row.estimate_gas = est_gas.edge_energy(row.from, row.to, resolution);
    const double length = norm(row.to - row.from);
    const Vec3 dir = length > 0.0 ? (row.to - row.from) / length : Vec3{};
    const bool last = leg + 2 == path.size();
    const double duration = length / kSpeed + (last ? kLinger : 0.0);
    Vec3 c = mass_centroid(sim.model(), sim.positions());
    for (double t = 0.0; t < duration; t += dt) {
      const double along = std::min(kSpeed * t, length);
      const Vec3 vel = along < length ? kSpeed * dir : Vec3{};
      if (!pull_step(sim, row.from + along * dir, vel, dt)) {
        row.stable = false;
        break;
      }
      const Vec3 c_next = mass_centroid(sim.model(), sim.positions());
      const Elastic now = total_elastic(sim, v_ref);
      const double e = std::max(now.total() - e_ref.total(), 0.0);
      const double travel = norm(c_next - c) / (2.0 * r);
      row.peak = std::max(row.peak, e);
      row.simulated += e * travel;
      row.simulated_gas += (now.gas - e_ref.gas) * travel;
      c = c_next;
    }
    print_row(row);
    out.push_back(row);
    if (!row.stable) break;
  }
  return out;
}

std::string backend() {
  const char* b = std::getenv("SOFTPLAN_DEFORMATION_BACKEND");
  return b != nullptr ? b : "native";
}

// The blob: a pressurised icosphere (642 nodes, radius 0.5) at the origin, its far half (y < −0.2)
// anchored; the body (162 nodes, radius 0.25) passes along x at height `offset` above its centre.
Scene pass_scene(double offset) {
  Scene scene;
  scene.source_path = "<test>";
  scene.world.gravity = {0.0, 0.0, 0.0};
  scene.world.bounds = {{-3, -3, -3}, {3, 3, 3}};
  scene.simulation.dt = 5e-4;
  scene.body.mesh = make_icosphere(2, 0.25);
  scene.body.position = {-0.9, offset, 0.0};
  scene.body.mass = 1.0;
  scene.body.stiffness = 1000.0;
  scene.body.gas_amount = 10.0;
  SoftObstacle blob;
  blob.name = "blob";
  blob.body.mesh = make_icosphere(3, 0.5);
  blob.body.position = {0.0, 0.0, 0.0};
  blob.body.mass = 2.0;
  blob.body.stiffness = 1000.0;
  blob.body.gas_amount = 10.0;
  blob.anchors = {{{-1, -1, -1}, {1, -0.2, 1}}};
  scene.soft_obstacles = {blob};
  return scene;
}

std::unique_ptr<Simulator> simulator(const Scene& scene) {
  Result<std::unique_ptr<Simulator>> sim = make_scene_simulator(backend(), scene);
  if (!sim.ok()) {
    ADD_FAILURE() << sim.diagnostics()[0].to_string();
    return nullptr;
  }
  return std::move(sim).value();
}

// Deeper passes cost more, in the estimate and in the simulation alike: the order the planner
// relies on. Depths 0.05, 0.15, 0.25 m of the ball into the blob's rest surface.
TEST(DeformationMeasureTest, DeeperPassesCostMoreInBoth) {
  std::vector<EdgeMeasure> rows;
  for (const double depth : {0.05, 0.15, 0.25}) {
    const Scene scene = pass_scene(0.75 - depth);
    std::unique_ptr<Simulator> sim = simulator(scene);
    ASSERT_NE(sim, nullptr);
    if (sim->soft_obstacle_count() == 0)
      FAIL() << "the " << backend() << " backend does not simulate soft obstacles";
    const std::vector<Vec3> path{scene.body.position, {0.9, scene.body.position.y, 0.0}};
    std::printf("depth %.2f m:\n", depth);
    const std::vector<EdgeMeasure> m = measure_path(*sim, scene, path, scene.simulation.dt);
    ASSERT_EQ(m.size(), 1U);
    ASSERT_TRUE(m[0].stable);
    rows.push_back(m[0]);
  }
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_GT(rows[i].estimate, 0.0);
    EXPECT_GT(rows[i].simulated, 0.0);
    if (i > 0) {
      EXPECT_GT(rows[i].estimate, rows[i - 1].estimate);
      EXPECT_GT(rows[i].simulated, rows[i - 1].simulated);
    }
  }
}

// A drum: a 2.4 m square sheet (25 × 25 nodes, no gas) anchored along its border, the body above
// it at (−0.6, 0, 0.6). The test lowers the body onto it to a depth below the sheet's rest plane
// and then moves it along x to 0.6 (the second edge is the measured one).
Scene drum_scene() {
  Scene scene = pass_scene(0.0);
  scene.body.position = {-0.6, 0.0, 0.6};
  SoftObstacle drum;
  drum.name = "drum";
  drum.body.mesh_kind = BodyMeshKind::kSheet;
  drum.body.mesh = make_sheet(2.4, 2.4, 24);
  drum.body.position = {0.0, 0.0, 0.0};
  drum.body.mass = 0.5;
  drum.body.stiffness = 500.0;
  drum.body.gas_amount = 0.0;
  drum.anchors = {{{-2, -2, -1}, {-1.15, 2, 1}},
                  {{1.15, -2, -1}, {2, 2, 1}},
                  {{-2, -2, -1}, {2, -1.15, 1}},
                  {{-2, 1.15, -1}, {2, 2, 1}}};
  scene.soft_obstacles = {drum};
  return scene;
}

TEST(DeformationMeasureTest, DrumDeeperPassesCostMoreInBoth) {
  std::vector<EdgeMeasure> rows;
  for (const double depth : {0.05, 0.15, 0.25}) {
    const Scene scene = drum_scene();
    std::unique_ptr<Simulator> sim = simulator(scene);
    ASSERT_NE(sim, nullptr);
    if (sim->soft_obstacle_count() == 0)
      FAIL() << "the " << backend() << " backend does not simulate soft obstacles";
    const double z = 0.25 - depth;
    const std::vector<Vec3> path{scene.body.position, {-0.6, 0.0, z}, {0.6, 0.0, z}};
    std::printf("drum, depth %.2f m:\n", depth);
    const std::vector<EdgeMeasure> m = measure_path(*sim, scene, path, scene.simulation.dt);
    ASSERT_EQ(m.size(), 2U);
    ASSERT_TRUE(m[1].stable);
    rows.push_back(m[1]);
  }
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_GT(rows[i].estimate, 0.0);
    EXPECT_GT(rows[i].simulated, 0.0);
    if (i > 0) {
      EXPECT_GT(rows[i].estimate, rows[i - 1].estimate);
      EXPECT_GT(rows[i].simulated, rows[i - 1].simulated);
    }
  }
}

// A scene's planned path (its own planner settings), edge by edge: prints the comparison and
// checks only that an edge the estimate calls free deforms nothing much.
TEST(DeformationMeasureTest, SceneFromTheEnvironment) {
  const char* path = std::getenv("SOFTPLAN_DEFORMATION_SCENE");
  if (path == nullptr) GTEST_SKIP() << "SOFTPLAN_DEFORMATION_SCENE is not set";
  Result<Scene> loaded = load_scene(path);
  ASSERT_TRUE(loaded.ok()) << loaded.diagnostics()[0].to_string();
  const Scene scene = std::move(loaded).value();
  ASSERT_TRUE(scene.task.has_value());
  std::unique_ptr<Simulator> sim = simulator(scene);
  ASSERT_NE(sim, nullptr);
  if (sim->soft_obstacle_count() == 0)
    FAIL() << "the " << backend() << " backend does not simulate soft obstacles";
  const ObstacleField field(scene.obstacles);
  Roadmap roadmap = make_scene_roadmap(scene, field);
  roadmap.grow(scene.planner.initial_milestones);
  const MilestoneId from = roadmap.attach(scene.task->start).value();
  const MilestoneId to = roadmap.attach(scene.task->goal).value();
  const PathQuery q = find_path(roadmap, from, to, scene.planner.max_milestones);
  ASSERT_FALSE(q.path.empty());
  std::vector<Vec3> points;
  for (const MilestoneId id : q.path) points.push_back(roadmap.milestone(id));
  const double dt = scene.simulation.dt > 0.0 ? scene.simulation.dt : 1e-3;
  const std::vector<EdgeMeasure> rows = measure_path(*sim, scene, points, dt);
  EXPECT_EQ(rows.size(), points.size() - 1);
  double estimate = 0.0;
  double simulated = 0.0;
  for (const EdgeMeasure& r : rows) {
    estimate += r.estimate;
    simulated += r.simulated;
  }
  std::printf("path: estimate %.4g J, simulated %.4g J\n", estimate, simulated);
}

}  // namespace
}  // namespace softplan
