#include "harness/bench_suite.hpp"

#include <malloc.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <span>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "base/output_file.hpp"
#include "geometry/generators.hpp"
#include "geometry/mesh_import.hpp"
#include "geometry/mesh_repair.hpp"
#include "harness/bench_implicit.hpp"
#include "harness/bench_kernels.hpp"
#include "harness/bench_kinodynamic.hpp"
#include "harness/bench_narrow.hpp"
#include "harness/bench_soft.hpp"
#include "harness/bench_step.hpp"
#include "harness/bench_sweep.hpp"
#include "harness/bench_tet.hpp"
#include "harness/bench_threads.hpp"
#include "harness/bench_view.hpp"
#include "harness/data_directory.hpp"
#include "harness/planning_matrix.hpp"
#include "plan/roadmap.hpp"
#include "scene/obstacle_field.hpp"
#include "sim/material_monitor.hpp"
#include "sim/native/stable_step.hpp"
#include "sim/simulator_factory.hpp"
#include "softplan/base/result.hpp"
#include "softplan/render/annotation.hpp"
#include "softplan/render/gl_context.hpp"
#include "softplan/render/image.hpp"
#include "softplan/render/renderer.hpp"
#include "softplan/run/run.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/scene/scene_loader.hpp"
#include "softplan/sim/simulator.hpp"
#include "sweep/shell_command.hpp"
#include "sweep/sweep_results.hpp"

namespace softplan::bench {

using sweep::shell_quoted;

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

constexpr double kRadius = 0.5;  // m, every benchmark body
constexpr double kMass = 1.0;    // kg

// A ball of the given subdivision level at `height` above a box floor (or in free flight), with
// a stiffness that keeps semi-implicit Euler stable at dt whatever the node count:
// ω_max² ≈ 12 k / m_node, a safe bound for an icosphere node (docs/simulator.md, "Reference
// derivations and figures"), so k = 0.1 m_node / dt² gives ω_max·dt ≈ 1.1 < 2.
Scene bench_scene(int level, double dt, bool floor, Integrator integrator) {
  Scene s;
  s.name = "bench";
  s.world.bounds = {{-5, -5, -5}, {5, 5, 5}};
  s.body.mesh = make_icosphere(level, kRadius);
  s.body.mass = kMass;
  const double node_mass = kMass / static_cast<double>(s.body.mesh.vertices.size());
  s.body.stiffness = 0.1 * node_mass / (dt * dt);
  s.body.damping = 0.0;
  s.body.gas_amount = 10.0;
  s.simulation.dt = dt;
  s.simulation.integrator = integrator;
  // Free flight without gravity: a long benchmark run would otherwise fall faster than the
  // guard's speed limit and end as "unstable"; gravity costs the step the same either way.
  if (!floor) s.world.gravity = {0, 0, 0};
  if (floor) {
    s.obstacles.push_back(bench_box_floor());
    s.body.position = {0, kRadius + 0.002, 0};
  }
  return s;
}

std::unique_ptr<Simulator> make_sim(const std::string& backend, const Scene& scene,
                                    std::string& error) {
  Result<std::unique_ptr<Simulator>> sim = make_scene_simulator(backend, scene);
  if (!sim) {
    error = sim.diagnostics().front().to_string();
    return nullptr;
  }
  return std::move(sim).value();
}

struct StepTiming {
  double seconds_per_step = 0.0;
  bool stable = true;
};

// Steps until at least `budget` seconds of wall time (and at least 5 steps) have passed.
StepTiming time_steps(Simulator& sim, double dt, double budget) {
  StepTiming t;
  int steps = 0;
  const Clock::time_point start = Clock::now();
  double elapsed = 0.0;
  while (steps < 5 || elapsed < budget) {
    if (!sim.step(dt).ok()) {
      t.stable = false;
      break;
    }
    ++steps;
    elapsed = seconds_since(start);
  }
  t.seconds_per_step = steps > 0 ? elapsed / steps : 0.0;
  return t;
}

class Bench {
 public:
  explicit Bench(const BenchOptions& options) : options_(options) {}

  void add(BenchRow row) {
    const std::string target =
        row.target.empty() ? "" : "[target " + row.target + ": " + target_mark(row) + "] ";
    std::printf("  %-10s %-7s %-30s %12.6g %14.6g %-12s %s%s\n", row.section.c_str(),
                row.backend.c_str(), row.config.c_str(), row.x, row.value, row.unit.c_str(),
                target.c_str(), row.note.c_str());
    std::fflush(stdout);
    rows_.push_back(std::move(row));
  }

  std::vector<BenchRow>& rows() { return rows_; }
  [[nodiscard]] const BenchOptions& options() const { return options_; }
  [[nodiscard]] double budget() const { return options_.quick ? 0.05 : 0.4; }

 private:
  BenchOptions options_;
  std::vector<BenchRow> rows_;
};

// Step rate against vertex count, both backends, free flight and resting on a box floor. Same
// mesh, dt and stiffness on both backends (the Bullet backend maps k to its link parameters).
void step_scaling(Bench& bench) {
  std::printf("step rate against vertex count (vertex-steps per second)\n");
  const int max_level = bench.options().quick ? 4 : 7;
  const double dt = 1.0 / 600.0;
  for (int level = 2; level <= max_level; ++level) {
    for (const std::string backend : {"native", "bullet"}) {
      if (backend == "bullet" && level > 6) continue;  // > 1 s per step: not informative
      for (const bool floor : {false, true}) {
        std::string error;
        const Scene scene = bench_scene(level, dt, floor, Integrator::kSemiImplicitEuler);
        std::unique_ptr<Simulator> sim = make_sim(backend, scene, error);
        if (!sim) {
          bench.add({"step", backend, "error", 0, 0, "", error});
          continue;
        }
        if (floor) {  // let it settle into resting contact first
          for (int i = 0; i < 30 && sim->status().ok(); ++i) sim->step(dt);
        }
        const StepTiming t = time_steps(*sim, dt, bench.budget());
        const auto n = static_cast<double>(sim->model().node_count());
        bench.add({"step", backend, floor ? "resting" : "free", n,
                   t.seconds_per_step > 0 ? n / t.seconds_per_step : 0.0, "vertex-steps/s",
                   t.stable ? "" : "went unstable"});
      }
    }
  }
  // Integrators of the native backend at one size.
  const int level = bench.options().quick ? 3 : 5;
  for (const Integrator integrator : {Integrator::kRk4, Integrator::kImplicitEuler}) {
    std::string error;
    const Scene scene = bench_scene(level, dt, false, integrator);
    std::unique_ptr<Simulator> sim = make_sim("native", scene, error);
    if (!sim) continue;
    const StepTiming t = time_steps(*sim, dt, bench.budget());
    const auto n = static_cast<double>(sim->model().node_count());
    bench.add({"step", "native", integrator == Integrator::kRk4 ? "free rk4" : "free implicit", n,
               n / t.seconds_per_step, "vertex-steps/s", t.stable ? "" : "went unstable"});
  }
  // Resting on box and mesh floors against free flight, interleaved, with the targets.
  bench_step_contact(bench.options().quick, bench.budget(),
                     [&](BenchRow row) { bench.add(std::move(row)); });
}

// Ratio native / bullet per vertex count, from the rows just measured.
void step_ratios(Bench& bench) {
  std::vector<BenchRow> ratios;
  for (const BenchRow& a : bench.rows()) {
    if (a.section != "step" || a.backend != "native" || a.config != "free") continue;
    for (const BenchRow& b : bench.rows()) {
      if (b.section == "step" && b.backend == "bullet" && b.config == "free" && b.x == a.x &&
          b.value > 0) {
        ratios.push_back({"ratio", "both", "native/bullet free", a.x, a.value / b.value, "x", ""});
      }
    }
  }
  // Resting on a box against free flight, native, per vertex count (target >= 0.5).
  for (const BenchRow& a : bench.rows()) {
    if (a.section != "step" || a.backend != "native" || a.config != "resting") continue;
    for (const BenchRow& b : bench.rows()) {
      if (b.section == "step" && b.backend == "native" && b.config == "free" && b.x == a.x &&
          b.value > 0) {
        ratios.push_back({"ratio", "native", "resting/free", a.x, a.value / b.value, "x",
                          "not interleaved; targets: resting box / free"});
      }
    }
  }
  for (BenchRow& r : ratios) bench.add(std::move(r));
  // Log-log slope of step time against vertex count between the smallest 642-vertex figure and
  // the largest one measured, per backend: 1 is linear.
  for (const std::string backend : {"native", "bullet"}) {
    const BenchRow* lo = nullptr;
    const BenchRow* hi = nullptr;
    for (const BenchRow& r : bench.rows()) {
      if (r.section != "step" || r.backend != backend || r.config != "free" || r.value <= 0)
        continue;
      if (r.x == 642) lo = &r;
      if (hi == nullptr || r.x > hi->x) hi = &r;
    }
    if (lo == nullptr || hi == nullptr || hi->x <= lo->x) continue;
    const double t_lo = lo->x / lo->value;
    const double t_hi = hi->x / hi->value;
    const BenchRow slope{"slope",
                         backend,
                         "step time vs vertices (642 to max)",
                         hi->x,
                         std::log(t_hi / t_lo) / std::log(hi->x / lo->x),
                         "",
                         ""};
    bench.add(slope);
  }
}

// Largest stable dt at a fixed stiffness (k = 1000 N/m, 642 nodes, 1 kg, nRT 10, zero g) by
// bisection in log dt, with the instability guard plus sanity bounds on the settled shape.
bool stable_at(const std::string& backend, Integrator integrator, double dt, double sim_time) {
  Scene scene = bench_scene(3, dt, false, integrator);
  scene.world.gravity = {0, 0, 0};
  scene.body.stiffness = 1000.0;
  scene.body.damping = 0.05;
  std::string error;
  std::unique_ptr<Simulator> sim = make_sim(backend, scene, error);
  if (!sim) return false;
  const int steps = std::min(20000, static_cast<int>(std::ceil(sim_time / dt)));
  for (int i = 0; i < steps; ++i) {
    if (!sim->step(dt).ok()) return false;
    const MaterialReading m = measure_material(sim->model(), sim->positions());
    if (m.volume_ratio < 0.5 || m.volume_ratio > 3.0 || m.max_spring_strain > 1.0) return false;
  }
  return true;
}

void stable_dt(Bench& bench) {
  std::printf("largest stable dt at k = 1000 N/m, 642 nodes, 1 kg\n");
  const double sim_time = bench.options().quick ? 0.1 : 0.5;
  const int iterations = bench.options().quick ? 6 : 12;
  struct Case {
    std::string backend;
    Integrator integrator;
    const char* name;
  };
  const Case cases[] = {{"native", Integrator::kSemiImplicitEuler, "semi_implicit"},
                        {"native", Integrator::kRk4, "rk4"},
                        {"native", Integrator::kImplicitEuler, "implicit"},
                        {"bullet", Integrator::kSemiImplicitEuler, "bullet (pbd links)"}};
  std::optional<double> semi;
  for (const Case& c : cases) {
    double lo = 1e-5;
    double hi = 0.05;
    std::string note;
    if (stable_at(c.backend, c.integrator, hi, sim_time)) {
      lo = hi;
      note = "stable at the largest dt tried";
    } else if (!stable_at(c.backend, c.integrator, lo, sim_time)) {
      bench.add({"stable_dt", c.backend, c.name, 642, 0, "s", "unstable even at 1e-5 s"});
      continue;
    } else {
      for (int i = 0; i < iterations; ++i) {
        const double mid = std::sqrt(lo * hi);
        (stable_at(c.backend, c.integrator, mid, sim_time) ? lo : hi) = mid;
      }
    }
    bench.add({"stable_dt", c.backend, c.name, 642, lo, "s", note});
    if (c.integrator == Integrator::kSemiImplicitEuler && c.backend == "native") semi = lo;
    if (semi && c.backend == "native" && c.integrator != Integrator::kSemiImplicitEuler) {
      bench.add({"stable_dt", c.backend, std::string(c.name) + "/semi_implicit", 642, lo / *semi,
                 "x", ""});
    }
    // Simulated seconds per wall second at 90% of that dt.
    Scene scene = bench_scene(3, 0.9 * lo, false, c.integrator);
    scene.world.gravity = {0, 0, 0};
    scene.body.stiffness = 1000.0;
    scene.body.damping = 0.05;
    std::string error;
    if (std::unique_ptr<Simulator> sim = make_sim(c.backend, scene, error)) {
      const StepTiming t = time_steps(*sim, 0.9 * lo, bench.budget());
      bench.add({"sim_rate", c.backend, c.name, 642, 0.9 * lo / t.seconds_per_step,
                 "sim s / wall s", t.stable ? "" : "went unstable"});
    }
  }
}

}  // namespace

Obstacle bench_mesh_floor(int triangles) {
  const int n = std::max(1, static_cast<int>(std::lround(std::sqrt(triangles / 2.0))));
  Obstacle o;
  o.kind = ObstacleKind::kMesh;
  o.name = "floor";
  const double half = 4.0;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      o.mesh.vertices.push_back({-half + 2 * half * i / n, 0.0, -half + 2 * half * j / n});
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const std::int32_t a = j * (n + 1) + i;
      const std::int32_t b = a + 1;
      const std::int32_t c = a + (n + 1);
      const std::int32_t d = c + 1;
      o.mesh.faces.push_back({a, c, b});  // CCW seen from +y
      o.mesh.faces.push_back({b, c, d});
    }
  return o;
}

namespace {

// Resident set size of this process (bytes), from /proc/self/statm; 0 where unreadable. Free
// heap is handed back to the system first, so a growth measured across an allocation is that
// allocation's, not memory an earlier section freed and this one reused.
double resident_bytes() {
  malloc_trim(0);
  std::ifstream statm("/proc/self/statm");
  double pages = 0.0;
  double resident = 0.0;
  statm >> pages >> resident;
  return resident * 4096.0;
}

// Per-node contact queries (contacts within the margin plus the step's sweep) of a 642-node
// ball resting on `obstacle`, in ns per node; `found` counts the contacts (0 = nothing tested).
double contact_query_ns(const ObstacleField& field, double budget, std::size_t& found) {
  const TriMesh ball = make_icosphere(3, kRadius);
  std::vector<ObstacleHit> hits;
  int passes = 0;
  const Clock::time_point start = Clock::now();
  double elapsed = 0.0;
  while (passes < 2 || elapsed < budget) {
    for (const Vec3& v : ball.vertices) {
      hits.clear();
      // The ball rests on the floor: nodes at y in [0.002, 1.002].
      field.contacts(v + Vec3{0, kRadius + 0.002, 0}, 0.005, hits);
      found += hits.size();
      (void)field.sweep(v + Vec3{0, kRadius + 0.01, 0}, v + Vec3{0, kRadius - 0.01, 0});
    }
    ++passes;
    elapsed = seconds_since(start);
  }
  return elapsed / passes / static_cast<double>(ball.vertices.size()) * 1e9;
}

// Contact query cost and memory against obstacle triangle count (BVH; brute force at small
// sizes for scale), floors of 1 k to 1 M triangles and the mixed-size clutter floor (2 huge
// triangles + 100 000 small ones, scenes/meshes/clutter_floor.stl). Target: within 1.5x from 1 k
// to 1 M, and <= 300 B per obstacle triangle.
void contact_cost(Bench& bench) {
  std::printf("contact queries against obstacle triangles (642 nodes resting on a mesh floor)\n");
  std::vector<int> sizes{1000, 10000, 100000, 1000000};
  if (bench.options().quick) sizes = {1000, 10000, 100000};
  double smallest = 0.0;
  double largest = 0.0;
  for (const int triangles : sizes) {
    const double rss_before = resident_bytes();
    const std::vector<Obstacle> obstacles{bench_mesh_floor(triangles)};
    const auto faces = static_cast<double>(obstacles[0].mesh.faces.size());
    for (const Broadphase mode : {Broadphase::kBvh, Broadphase::kBruteForce}) {
      const bool brute = mode == Broadphase::kBruteForce;
      if (brute && triangles > 10000) continue;
      const ObstacleField field(obstacles, mode);
      std::size_t found = 0;
      const double ns = contact_query_ns(field, bench.budget(), found);
      bench.add({"contact", "native", brute ? "brute force" : "bvh", faces, ns, "ns / node",
                 found == 0 ? "no contact found" : ""});
      if (!brute) {
        if (smallest == 0.0) smallest = ns;
        largest = ns;
        const double rss = resident_bytes() - rss_before;
        bench.add({"memory", "native", "obstacle field", faces,
                   static_cast<double>(field.memory_bytes()) / faces, "B / triangle", ""});
        bench.add({"memory", "native", "mesh + field, RSS growth", faces, rss / faces,
                   "B / triangle", "scene mesh + field + list"});
      }
    }
  }
  if (smallest > 0.0) {
    bench.add({"ratio", "native", "contact query, largest/smallest mesh",
               static_cast<double>(sizes.back()), largest / smallest, "x", "target <= 1.5"});
  }
  const std::string clutter = data_directory() + "/scenes/clutter_floor.yaml";
  Result<Scene> scene = load_scene(clutter);
  if (!scene) {
    bench.add({"contact", "native", "clutter floor", 0, 0, "", "scene does not load"});
    return;
  }
  std::vector<Obstacle> mixed = scene->obstacles;
  const ObstacleField field(mixed);
  std::size_t found = 0;
  const double ns = contact_query_ns(field, bench.budget(), found);
  const auto faces = static_cast<double>(field.mesh_faces().size());
  bench.add({"contact", "native", "bvh, mixed sizes (clutter)", faces, ns, "ns / node",
             found == 0 ? "no contact found" : ""});
  bench.add({"memory", "native", "obstacle field, mixed sizes", faces,
             static_cast<double>(field.memory_bytes()) / faces, "B / triangle", ""});
}

// Seconds per step of `sim`: alone, with the blind depth-only measure the run layer had before
// the depth-only measure (max_penetration) and with the penetration monitor (measure_penetration,
// after a copy of the positions before the step). Blocks of `block` steps of the three alternate on
// the same simulator, at least `min_blocks` rounds and `budget` seconds; each figure is its mode's
// fastest block, the one least disturbed by other work on the machine.
struct MonitorTiming {
  double seconds[3] = {1e300, 1e300, 1e300};
  double deepest = 0.0;       // m, max_penetration's largest reading
  std::size_t tunnelled = 0;  // node-steps the monitor counted as tunnelled
};
MonitorTiming time_monitor(Simulator& sim, const ObstacleField& field, double dt, double margin,
                           int block, int min_blocks, double budget) {
  MonitorTiming t;
  std::vector<Vec3> before;
  PenetrationReading reading;
  PenetrationScratch scratch;
  double total = 0.0;
  for (int blocks = 0; (blocks < min_blocks || total < budget) && sim.status().ok(); ++blocks) {
    for (int mode = 0; mode < 3; ++mode) {
      const Clock::time_point start = Clock::now();
      for (int i = 0; i < block; ++i) {
        if (mode == 2) {
          const std::span<const Vec3> now = sim.positions();
          before.assign(now.begin(), now.end());
        }
        sim.step(dt);
        if (mode == 1) t.deepest = std::max(t.deepest, max_penetration(field, sim.positions()));
        if (mode == 2) {
          measure_penetration(field, before, sim.positions(), margin, reading, scratch);
          t.tunnelled += reading.tunnelled.size();
        }
      }
      const double seconds = seconds_since(start);
      t.seconds[mode] = std::min(t.seconds[mode], seconds / block);
      total += seconds;
    }
  }
  return t;
}

// What the backend-independent penetration monitor costs per step (material_monitor.hpp) on
// shipped scenes, native backend, each scene's own body and dt: drop_low_pressure's ball in
// flight (1 m above its floor plane: the candidate gather rejects everything) and resting on the
// plane after 2 s, and clutter_floor's ball resting on its mesh floor (100 002 triangles).
void monitor_cost(Bench& bench) {
  std::printf("penetration monitor per step (native): step alone, + max_penetration, + monitor\n");
  struct Case {
    std::string scene;
    std::string config;
    double settle;  // s simulated before timing
    int block;      // steps per timed block
    int min_blocks;
    double budget;  // s
  };
  const Case cases[] = {
      {"drop_low_pressure", "in flight", 0.0, 10, 10, 0.0},
      {"drop_low_pressure", "resting on a plane", 2.0, 50, 10, 3 * bench.budget()},
      {"clutter_floor", "resting on a mesh floor", 2.0, 50, 10, 3 * bench.budget()}};
  for (const Case& c : cases) {
    const std::string config = c.scene + ", " + c.config;
    Result<Scene> loaded = load_scene(data_directory() + "/scenes/" + c.scene + ".yaml");
    Result<Scene> scene = loaded ? resolve_scene_dt(loaded.value()) : loaded;  // dt: auto
    std::string error = scene ? "" : "does not load";
    std::unique_ptr<Simulator> sim = scene ? make_sim("native", scene.value(), error) : nullptr;
    if (!sim) {
      bench.add({"monitor", "native", config, 0, 0, "", error});
      continue;
    }
    const ObstacleField field(scene->obstacles);
    const double dt = scene->simulation.dt;
    for (int i = 0; i < std::lround(c.settle / dt) && sim->status().ok(); ++i) sim->step(dt);
    const MonitorTiming t = time_monitor(*sim, field, dt, scene->simulation.contact_margin, c.block,
                                         c.min_blocks, c.budget);
    const auto n = static_cast<double>(sim->model().node_count());
    const double step_us = t.seconds[0] * 1e6;
    const double old_us = t.seconds[1] * 1e6;
    const double new_us = t.seconds[2] * 1e6;
    const std::string note = std::to_string(sim->last_stats().contact_count) + " contacts" +
                             (t.tunnelled > 0 ? ", nodes tunnelled" : "") +
                             (sim->status().ok() ? "" : ", went unstable");
    bench.add({"monitor", "native", config + ": step", n, step_us, "us/step", note});
    char deepest[64];
    std::snprintf(deepest, sizeof deepest,
                  "depth only (before the penetration monitor), max %.3g m", t.deepest);
    bench.add({"monitor", "native", config + ": + max_penetration", n, old_us, "us/step", deepest});
    bench.add({"monitor", "native", config + ": + measure_penetration", n, new_us, "us/step",
               "swept segments"});
    bench.add(
        {"ratio", "native", config + ": (step + monitor)/step", n, new_us / step_us, "x", ""});
  }
}

// Writes a binary STL soup of about `triangles` triangles (a bumpy square grid, every triangle
// with its own vertices, as exporters write it).
bool write_grid_stl(const std::filesystem::path& path, int triangles) {
  const int n = std::max(1, static_cast<int>(std::lround(std::sqrt(triangles / 2.0))));
  std::ostringstream out(std::ios::binary);
  char header[80] = "softplan bench grid";
  out.write(header, sizeof header);
  const auto count = static_cast<std::uint32_t>(2 * n * n);
  out.write(reinterpret_cast<const char*>(&count), sizeof count);
  auto corner = [&](int i, int j) {
    const double x = -4.0 + 8.0 * i / n;
    const double z = -4.0 + 8.0 * j / n;
    return std::array<float, 3>{static_cast<float>(x),
                                static_cast<float>(0.05 * std::sin(3.0 * x) * std::cos(2.0 * z)),
                                static_cast<float>(z)};
  };
  auto triangle = [&](const std::array<float, 3>& a, const std::array<float, 3>& b,
                      const std::array<float, 3>& c) {
    const float normal[3] = {0, 1, 0};
    out.write(reinterpret_cast<const char*>(normal), sizeof normal);
    for (const auto* p : {&a, &b, &c}) out.write(reinterpret_cast<const char*>(p->data()), 12);
    const std::uint16_t attributes = 0;
    out.write(reinterpret_cast<const char*>(&attributes), sizeof attributes);
  };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      triangle(corner(i, j), corner(i, j + 1), corner(i + 1, j));
      triangle(corner(i + 1, j), corner(i, j + 1), corner(i + 1, j + 1));
    }
  std::string error;  // never through a link (softplan/base/output_file.hpp)
  return write_file_atomically(path.string(), out.str(), error);
}

// Import, weld and classify a binary STL soup of 1 M triangles (target <= 2 s).
void mesh_loading(Bench& bench) {
  std::printf("mesh import: binary STL soup, weld and classify\n");
  const int triangles = bench.options().quick ? 100000 : 1000000;
  const std::filesystem::path path = std::filesystem::path(bench.options().out_dir) / "grid.stl";
  if (!write_grid_stl(path, triangles)) {
    bench.add({"import", "native", "binary STL", 0, 0, "", "cannot write " + path.string()});
    return;
  }
  const Clock::time_point start = Clock::now();
  Result<TriMesh> mesh = import_mesh(path.string());
  const double read = seconds_since(start);
  if (!mesh) {
    bench.add({"import", "native", "binary STL", 0, 0, "", "import failed"});
    return;
  }
  const auto faces = static_cast<double>(mesh->faces.size());
  Result<RepairedMesh> repaired =
      repair_obstacle_mesh(std::move(mesh).value(), MeshSides::kAuto, path.string());
  const double total = seconds_since(start);
  bench.add({"import", "native", "binary STL read", faces, read, "s wall", ""});
  bench.add({"import", "native", "binary STL read + weld + classify", faces, total, "s wall",
             repaired ? "target <= 2 s at 1 M" : "repair failed"});
  std::filesystem::remove(path);
}

// Native step rate of a planning run on a third-party mesh scene against a box-slab scene with
// the same ball, gap and follower: simulated steps per second of run time outside the roadmap.
void mesh_scene_rates(Bench& bench) {
  std::printf("native step rate in a run: plate_hole (COLLADA soup) against narrow_gap (boxes)\n");
  double rates[2] = {0.0, 0.0};
  const char* names[2] = {"narrow_gap", "plate_hole"};
  for (int k = 0; k < 2; ++k) {
    Result<Scene> scene = load_scene(data_directory() + "/scenes/" + names[k] + ".yaml");
    Result<run::RunContext> context =
        scene ? run::RunContext::create(scene.value()) : Result<run::RunContext>::failure({});
    if (!context) {
      bench.add({"scene", "native", names[k], 0, 0, "", "does not load"});
      continue;
    }
    const Clock::time_point start = Clock::now();
    const run::RunResult result = run::run_scene(context.value());
    const double seconds = seconds_since(start) - result.planning->plan_seconds;
    rates[k] = static_cast<double>(result.stats.steps) / seconds;
    bench.add({"scene", "native", std::string(names[k]) + " run", 642, rates[k], "steps/s",
               result.success() ? "" : "run failed"});
  }
  if (rates[0] > 0.0) {
    bench.add({"ratio", "native", "plate_hole/narrow_gap steps/s", 642, rates[1] / rates[0], "x",
               "target >= 0.5"});
  }
}

void planner(Bench& bench) {
  std::printf("planner (scenes/jumble.yaml)\n");
  Result<Scene> scene = load_scene(data_directory() + "/scenes/jumble.yaml");
  if (!scene) {
    bench.add({"planner", "-", "error", 0, 0, "", scene.diagnostics().front().to_string()});
    return;
  }
  const ObstacleField field(scene->obstacles);
  std::vector<int> counts{500, 1000, 2000, 5000};
  if (bench.options().quick) counts = {250, 500};
  for (const int count : counts) {
    Roadmap roadmap = make_scene_roadmap(scene.value(), field);
    Clock::time_point start = Clock::now();
    roadmap.grow(count);
    bench.add({"planner", "prm", "grow", static_cast<double>(count), seconds_since(start) * 1e3,
               "ms", std::to_string(roadmap.edge_count()) + " edges"});
    const Result<MilestoneId> from = roadmap.attach(scene->task->start);
    const Result<MilestoneId> to = roadmap.attach(scene->task->goal);
    if (!from || !to) continue;
    start = Clock::now();
    std::vector<MilestoneId> path = roadmap.shortest_path(from.value(), to.value());
    bench.add({"planner", "prm", "query", static_cast<double>(count), seconds_since(start) * 1e3,
               "ms", path.empty() ? "no path" : std::to_string(path.size()) + " milestones"});
    if (path.size() >= 2) {
      start = Clock::now();
      roadmap.remove_edge(path[0], path[1]);
      path = roadmap.shortest_path(from.value(), to.value());
      bench.add({"planner", "prm", "replan (remove edge + query)", static_cast<double>(count),
                 seconds_since(start) * 1e3, "ms", path.empty() ? "no path" : ""});
    }
  }
}

// Planning seconds per narrow-passage scene: the first query of a run with each
// scene's own planner, sampler and budgets, point robot only, over seeds 1..N.
void narrow_passages(Bench& bench) {
  std::printf("planning per scene (point robot, the scene's own settings)\n");
  const int seeds = bench.options().quick ? 3 : 20;
  for (const char* name : {"plate_hole", "plate_hole_sealed", "bug_trap", "office_maze"}) {
    Result<Scene> scene = load_scene(data_directory() + "/scenes/" + name + ".yaml");
    if (!scene) {
      bench.add({"passage", "-", name, 0, 0, "", "does not load"});
      continue;
    }
    const PlanningCell c =
        plan_cell(scene.value(), scene->planner.kind, scene->planner.sampler, seeds);
    const std::string connected =
        std::to_string(c.connected) + "/" + std::to_string(c.seeds) + " connected, median " +
        std::to_string(static_cast<long>(c.median_milestones)) + " milestones";
    bench.add({"passage", "-", std::string(name) + " median plan", static_cast<double>(seeds),
               c.median_seconds, "s wall", connected});
    bench.add({"passage", "-", std::string(name) + " max plan", static_cast<double>(seeds),
               c.max_seconds, "s wall", ""});
  }
}

// Renderer frame rate and PNG cost, and the original report's split of simulation against render
// time per frame as the face count grows (at the scene's 30 frames per simulated second,
// dt = 1/600).
// Frames per second of what `softplan run --frames --roadmap` draws on the simulation thread and
// its worker annotates: the body, a 500-milestone roadmap with links and a path, the colour bar
// and the heads-up line (PNG encoding excluded, as in the "draw" row).
double annotated_frame_rate(render::Renderer& renderer, const Simulator& sim, const Scene& scene,
                            double budget) {
  render::RoadmapOverlay overlay;
  const Aabb& box = scene.world.bounds;
  for (int i = 0; i < 500; ++i) {  // a fixed lattice-like spread through the bounds
    const double u = std::fmod(0.618034 * i, 1.0);
    const double v = std::fmod(0.754878 * i, 1.0);
    const double w = std::fmod(0.569840 * i, 1.0);
    overlay.milestones.push_back({box.min.x + u * (box.max.x - box.min.x),
                                  box.min.y + v * (box.max.y - box.min.y),
                                  box.min.z + w * (box.max.z - box.min.z)});
    if (i > 0) overlay.links.push_back({i - 1, i});
  }
  overlay.path = {overlay.milestones[0], overlay.milestones[1], overlay.milestones[2]};
  overlay.active = overlay.milestones[1];
  const render::FrameAnnotator annotator(scene.constraints.max_spring_strain, 480);
  render::FrameStatus status;
  status.volume_ratio = 0.98;
  status.max_strain = 0.12;
  status.replans = 1;
  status.segment_from = 3;
  status.segment_to = 4;
  render::Image image;
  int frames = 0;
  const Clock::time_point start = Clock::now();
  while (frames < 3 || seconds_since(start) < budget) {
    renderer.render_into({sim.positions(), sim.model().faces, {}}, &overlay, image);
    annotator.annotate(image, 0.1 * frames, status);
    ++frames;
  }
  return frames / seconds_since(start);
}

void renderer(Bench& bench) {
  std::printf("renderer (640x480, llvmpipe) and the sim/render split per frame\n");
  Result<std::unique_ptr<render::GlContext>> gl = render::create_offscreen_context(640, 480);
  if (!gl) {
    bench.add({"render", "-", "no GL context", 0, 0, "", gl.diagnostics().front().to_string()});
    return;
  }
  const double dt = 1.0 / 600.0;
  const int steps_per_frame = 20;  // 30 fps of simulated time
  const int max_level = bench.options().quick ? 4 : 6;
  for (int level = 2; level <= max_level; ++level) {
    const Scene scene = bench_scene(level, dt, true, Integrator::kSemiImplicitEuler);
    Result<render::Renderer> r = render::Renderer::create(*gl.value(), scene, {});
    std::string error;
    std::unique_ptr<Simulator> sim = make_sim("native", scene, error);
    if (!r || !sim) continue;
    const auto faces = static_cast<double>(sim->model().faces.size());
    render::Image image;
    int frames = 0;
    double draw = 0.0;
    double png = 0.0;
    double simulate = 0.0;
    while (frames < 3 || draw + png + simulate < 4 * bench.budget()) {
      Clock::time_point start = Clock::now();
      for (int i = 0; i < steps_per_frame; ++i) sim->step(dt);
      simulate += seconds_since(start);
      start = Clock::now();
      r->render_into({sim->positions(), sim->model().faces, {}}, nullptr, image);
      draw += seconds_since(start);
      start = Clock::now();
      (void)render::encode_png(image);
      png += seconds_since(start);
      ++frames;
    }
    bench.add({"render", "-", "draw", faces, frames / draw, "frames/s", ""});
    bench.add({"render", "-", "png encode", faces, png / frames * 1e3, "ms/frame", ""});
    bench.add({"render", "-", "draw + roadmap + colour bar + HUD", faces,
               annotated_frame_rate(r.value(), *sim, scene, bench.budget()), "frames/s",
               "500 milestones, target >= 60 at 10 k triangles"});
    bench.add({"split", "native", "simulate", faces, simulate / frames * 1e3, "ms/frame",
               std::to_string(steps_per_frame) + " steps"});
    bench.add({"split", "native", "render", faces, (draw + png) / frames * 1e3, "ms/frame",
               "draw + png"});
  }
}

// The narrow-gap demo end to end, exactly as a user runs it: this executable's own `run`
// command (plan + follow + report), with frames off and on. Wall time of the whole command.
void end_to_end(Bench& bench) {
  std::printf("end to end: softplan run scenes/narrow_gap.yaml\n");
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) {
    bench.add({"e2e", "native", "error", 0, 0, "", "cannot find this executable"});
    return;
  }
  const std::string scene = data_directory() + "/scenes/narrow_gap.yaml";
  for (const bool frames : {false, true}) {
    const std::filesystem::path out =
        std::filesystem::path(bench.options().out_dir) / (frames ? "e2e_frames" : "e2e");
    const std::string command = "'" + self.string() + "' run '" + scene + "' --out '" +
                                out.string() + "'" + (frames ? " --frames" : "") +
                                " > /dev/null 2>&1";
    const Clock::time_point start = Clock::now();
    const int status = std::system(command.c_str());
    const double seconds = seconds_since(start);
    bench.add({"e2e", "native", frames ? "narrow_gap, frames on" : "narrow_gap, frames off", 0,
               seconds, "s wall", status == 0 ? "" : "run failed"});
  }
}

// The same run through the run API in this process, its result read in memory (no files, no
// process): what an embedding program pays. The ratio to the CLI's frames-off row is the cost of
// the process, the scene load and the files.
void run_api(Bench& bench) {
  std::printf("end to end: run::run_scene(narrow_gap) in process\n");
  Result<Scene> scene = load_scene(data_directory() + "/scenes/narrow_gap.yaml");
  const Clock::time_point start = Clock::now();
  Result<run::RunContext> context =
      scene ? run::RunContext::create(scene.value()) : Result<run::RunContext>::failure({});
  if (!context) {
    bench.add({"e2e", "native", "error", 0, 0, "", "narrow_gap does not load"});
    return;
  }
  const run::RunResult result = run::run_scene(context.value());
  const double seconds = seconds_since(start);
  const std::string note = result.success() ? "" : "run failed";
  bench.add({"e2e", "native", "narrow_gap, run API", 0, seconds, "s wall", note});
  bench.add({"e2e", "native", "narrow_gap, run API planning", 0, result.planning->plan_seconds,
             "s wall", "roadmap growth and queries"});
  bench.add({"e2e", "native", "narrow_gap, run API steps", 0,
             static_cast<double>(result.stats.steps) / seconds, "steps/s", note});
}

// A bench file, written like every output (never through a link); a failure is said, not fatal.
void write_bench_file(const std::filesystem::path& path, const std::string& text) {
  std::string error;
  if (!write_file_atomically(path.string(), text, error))
    std::fprintf(stderr, "softplan bench: %s\n", error.c_str());
}

void write_csv(const std::vector<BenchRow>& rows, const std::filesystem::path& path) {
  std::ostringstream out;
  out << "section,backend,config,x,value,unit,note,target,target_mark\n";
  for (const BenchRow& r : rows) {
    out << r.section << ',' << r.backend << ',' << sweep::csv_field(r.config) << ',' << r.x << ','
        << r.value << ',' << r.unit << ',' << sweep::csv_field(r.note) << ','
        << sweep::csv_field(r.target) << ',' << target_mark(r) << '\n';
  }
  write_bench_file(path, out.str());
}

// The gnuplot script beside the .dat files.
constexpr const char* kBenchPlotScript =
    "set terminal pngcairo size 800,560\nset grid\nset key top left\n"
    "set output 'step_time.png'\nset logscale xy\n"
    "set title 'Step time against vertex count (free flight, dt 1/600 s, one thread)'\n"
    "set xlabel 'vertices'\nset ylabel 'seconds per step'\n"
    "plot 'step_native.dat' w lp t 'native', 'step_bullet.dat' w lp t 'bullet'\n"
    "set output 'sim_render_split.png'\n"
    "set title 'Per frame: simulation (20 steps) against rendering (draw + PNG)'\n"
    "set xlabel 'faces'\nset ylabel 'ms per frame'\n"
    "plot 'split_simulate.dat' w lp t 'simulate', 'split_render.dat' w lp t 'render'\n";

// Writes the data files and a gnuplot script, and runs gnuplot when it is on PATH.
void write_plots(const std::vector<BenchRow>& rows, const std::filesystem::path& dir) {
  auto series = [&](const std::string& file, auto&& keep) {
    std::ostringstream out;
    for (const BenchRow& r : rows)
      if (keep(r)) out << r.x << ' ' << r.value << '\n';
    write_bench_file(dir / file, out.str());
  };
  for (const std::string backend : {"native", "bullet"}) {  // seconds per step
    std::ostringstream out;
    for (const BenchRow& r : rows) {
      if (r.section == "step" && r.backend == backend && r.config == "free" && r.value > 0) {
        out << r.x << ' ' << r.x / r.value << '\n';
      }
    }
    write_bench_file(dir / ("step_" + backend + ".dat"), out.str());
  }
  series("split_simulate.dat",
         [](const BenchRow& r) { return r.section == "split" && r.config == "simulate"; });
  series("split_render.dat",
         [](const BenchRow& r) { return r.section == "split" && r.config == "render"; });
  write_bench_file(dir / "plots.gp", kBenchPlotScript);
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) {
    std::printf("gnuplot not found: wrote %s/plots.gp and the .dat files, no PNG plots\n",
                dir.string().c_str());
    return;
  }
  // Quoted whatever the folder's name holds (a quote, `$`, a leading `-`).
  const std::string cmd = "cd -- " + shell_quoted(dir.string()) + " && gnuplot plots.gp";
  if (std::system(cmd.c_str()) != 0) std::printf("gnuplot failed; see %s/plots.gp\n", dir.c_str());
}

void view_section(Bench& bench) {
  bench_view(bench.options().out_dir, [&](BenchRow row) { bench.add(std::move(row)); });
}

void sweep_section(Bench& bench) {
  bench_sweep(bench.options().quick, bench.options().out_dir,
              [&](BenchRow row) { bench.add(std::move(row)); });
}

void kinodynamic_section(Bench& bench) {
  bench_kinodynamic(bench.options().quick, [&](BenchRow row) { bench.add(std::move(row)); });
}

void soft_section(Bench& bench) {
  bench_soft(bench.options().quick, bench.budget(),
             [&](BenchRow row) { bench.add(std::move(row)); });
}

void implicit_section(Bench& bench) {
  bench_implicit(bench.options().quick, bench.budget(),
                 [&](BenchRow row) { bench.add(std::move(row)); });
}

void tet_section(Bench& bench) {
  bench_tet(bench.options().quick, bench.budget(),
            [&](BenchRow row) { bench.add(std::move(row)); });
}

void threads_section(Bench& bench) {
  bench_threads(bench.options().quick, bench.budget(),
                [&](BenchRow row) { bench.add(std::move(row)); });
}

void kernels_section(Bench& bench) {
  bench_kernels(bench.options().quick, bench.budget(),
                [&](BenchRow row) { bench.add(std::move(row)); });
}

void narrow_section(Bench& bench) {
  bench_narrow(bench.options().quick, [&](BenchRow row) { bench.add(std::move(row)); });
}

using Section = std::pair<std::string, void (*)(Bench&)>;
const std::vector<Section>& sections() {
  static const std::vector<Section> all{
      {"step", step_scaling},         {"ratios", step_ratios},
      {"stable_dt", stable_dt},       {"implicit", implicit_section},
      {"contact", contact_cost},      {"monitor", monitor_cost},
      {"mesh_loading", mesh_loading}, {"mesh_scenes", mesh_scene_rates},
      {"planner", planner},           {"narrow_passages", narrow_passages},
      {"renderer", renderer},         {"end_to_end", end_to_end},
      {"run_api", run_api},           {"sweep", sweep_section},
      {"view", view_section},         {"kinodynamic", kinodynamic_section},
      {"soft", soft_section},         {"tet", tet_section},
      {"threads", threads_section},   {"kernels", kernels_section},
      {"narrow", narrow_section}};
  return all;
}

}  // namespace

BenchRow with_target(BenchRow row, std::string text, bool met) {
  row.target = std::move(text);
  row.target_met = met;
  return row;
}

std::string target_mark(const BenchRow& row) {
  if (row.target.empty()) return "";
  return row.target_met ? "met" : "missed";
}

Obstacle bench_box_floor() {
  Obstacle ground;
  ground.kind = ObstacleKind::kBox;
  ground.name = "floor";
  ground.center = {0, -0.5, 0};
  ground.half_extents = {4.5, 0.5, 4.5};
  return ground;
}

const std::vector<std::string>& bench_section_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const Section& s : sections()) out.push_back(s.first);
    return out;
  }();
  return names;
}

BenchReport run_bench_suite(const BenchOptions& options) {
  BenchReport report;
  std::error_code ec;
  std::filesystem::create_directories(options.out_dir, ec);
  if (ec) {
    report.error = "cannot create output folder " + options.out_dir + ": " + ec.message();
    return report;
  }
  Bench bench(options);
  std::printf("  %-10s %-7s %-30s %12s %14s %-12s %s\n", "section", "backend", "config", "x",
              "value", "unit", "note");
  for (const auto& [name, run] : sections()) {
    if (options.sections.empty() || std::find(options.sections.begin(), options.sections.end(),
                                              name) != options.sections.end()) {
      run(bench);
    }
  }
  const std::filesystem::path dir(options.out_dir);
  write_csv(bench.rows(), dir / "bench.csv");
  // The plots are of the step and split sections; without them there is nothing to draw.
  const bool plotted = std::any_of(bench.rows().begin(), bench.rows().end(),
                                   [](const BenchRow& r) { return r.section == "step"; });
  if (options.plots && plotted) write_plots(bench.rows(), dir);
  std::printf("wrote %s\n", (dir / "bench.csv").string().c_str());
  report.rows = std::move(bench.rows());
  return report;
}

}  // namespace softplan::bench
