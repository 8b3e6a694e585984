// Bullet backend step speed: vertex-steps per second from 642 to 40 962 nodes, free (zero
// gravity, no obstacles) and resting on a floor (a plane, which the backend turns into a large
// static box). One thread.
//   build/bin/bench_bullet --benchmark_filter=BulletStep
// items_per_second is vertex-steps per second; %bullet_step / %monitor split the step between
// Bullet itself and the backend-independent monitor (strain, volume, penetration).

#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <vector>

#include "geometry/generators.hpp"
#include "sim/bullet/bullet_parameters.hpp"
#include "sim/bullet/bullet_simulator.hpp"
#include "sim/soft_body_model.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan {
namespace {

constexpr double kDt = 1.0 / 600.0;

// Bullet's reference body (docs/backends.md, "Reference figures of raw Bullet"): R = 1 m,
// M = 1 kg, kPR = nRT = 50 J, dt = 1/600 s. The stiffness is the one the mapping turns into
// kLST = 0.5 with one position iteration at this node count, so every size measures the same
// Bullet work per node (the speed table there).
Scene reference_scene(int level, bool resting) {
  Scene scene;
  scene.simulation.dt = kDt;
  scene.body.mass = 1.0;
  scene.body.gas_amount = 50.0;
  const std::size_t n = icosphere_vertex_count(level);
  scene.body.stiffness =
      bullet::equivalent_link_stiffness(0.5, 1, 1.0 / static_cast<double>(n), n, kDt);
  scene.world.gravity = resting ? Vec3{0, -9.81, 0} : Vec3{};
  if (resting) {
    Obstacle floor;
    floor.kind = ObstacleKind::kPlane;
    floor.normal = {0, 1, 0};
    floor.offset = -1.0 - scene.simulation.contact_margin;  // the body touches it at rest
    scene.obstacles.push_back(floor);
  }
  return scene;
}

std::unique_ptr<Simulator> make(const Scene& scene, int level) {
  const TriMesh mesh = make_icosphere(level, 1.0);
  SoftBodyModel model = build_soft_body_model(mesh, scene.body);
  return std::move(make_bullet_simulator(scene, std::move(model))).value();
}

void run_steps(benchmark::State& state, Simulator& sim) {
  const std::size_t n = sim.model().node_count();
  std::vector<double> stage_seconds(sim.last_stats().stages.size(), 0.0);
  for (auto _ : state) {
    if (!sim.step(kDt).ok()) {
      state.SkipWithError(sim.status().message.c_str());
      break;
    }
    const auto& stages = sim.last_stats().stages;
    for (std::size_t k = 0; k < stages.size(); ++k) stage_seconds[k] += stages[k].seconds;
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(n));
  state.counters["vertices"] = static_cast<double>(n);
  state.counters["contacts"] = sim.last_stats().contact_count;
  double total = 0.0;
  for (const double t : stage_seconds) total += t;
  const auto& stages = sim.last_stats().stages;
  for (std::size_t k = 0; k < stages.size() && total > 0.0; ++k) {
    state.counters[std::string("%") + std::string(stages[k].name)] =
        100.0 * stage_seconds[k] / total;
  }
}

void BM_BulletStepFree(benchmark::State& state) {
  const int level = static_cast<int>(state.range(0));
  auto sim = make(reference_scene(level, false), level);
  run_steps(state, *sim);
}
// 642, 2 562, 10 242, 40 962 vertices.
BENCHMARK(BM_BulletStepFree)->DenseRange(3, 6)->Unit(benchmark::kMicrosecond);

void BM_BulletStepResting(benchmark::State& state) {
  const int level = static_cast<int>(state.range(0));
  auto sim = make(reference_scene(level, true), level);
  // Settle into contact outside the timing (0.5 s).
  for (int i = 0; i < 300 && sim->status().ok(); ++i) sim->step(kDt);
  run_steps(state, *sim);
}
BENCHMARK(BM_BulletStepResting)->DenseRange(3, 6)->Unit(benchmark::kMicrosecond);

// The same resting body on a floor that is a two-triangle mesh sheet instead of a plane: its
// contacts come from softplan's ObstacleField (src/sim/bullet/mesh_contacts.hpp), not from
// Bullet's SDF. Compare with BM_BulletStepResting of the same run.
void BM_BulletStepRestingOnMesh(benchmark::State& state) {
  const int level = static_cast<int>(state.range(0));
  Scene scene = reference_scene(level, true);
  Obstacle floor;
  floor.kind = ObstacleKind::kMesh;
  const double y = scene.obstacles[0].offset;
  floor.mesh.vertices = {{-5, y, -5}, {5, y, -5}, {5, y, 5}, {-5, y, 5}};
  floor.mesh.faces = {{0, 2, 1}, {0, 3, 2}};  // normal +y
  scene.obstacles = {floor};
  auto sim = make(scene, level);
  for (int i = 0; i < 300 && sim->status().ok(); ++i) sim->step(kDt);
  run_steps(state, *sim);
}
BENCHMARK(BM_BulletStepRestingOnMesh)->DenseRange(3, 4)->Unit(benchmark::kMicrosecond);

// The scene's physical stiffness (k = 1000 N/m) instead: the mapping raises piterations as the
// node mass falls (docs/backends.md), which is what a real scene pays.
void BM_BulletStepMappedStiffness(benchmark::State& state) {
  const int level = static_cast<int>(state.range(0));
  Scene scene = reference_scene(level, false);
  scene.body.stiffness = 1000.0;
  const TriMesh mesh = make_icosphere(level, 1.0);
  SoftBodyModel model = build_soft_body_model(mesh, scene.body);
  const bullet::BulletParameters p = bullet::map_parameters(scene, model);
  auto sim = std::move(make_bullet_simulator(scene, std::move(model))).value();
  run_steps(state, *sim);
  state.counters["piterations"] = p.links.iterations;
  state.counters["kLST"] = p.links.link_stiffness;
}
BENCHMARK(BM_BulletStepMappedStiffness)->DenseRange(3, 5)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace softplan
