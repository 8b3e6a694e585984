#include "app/free_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "app/cli_support.hpp"
#include "app/run_report.hpp"
#include "softplan/scene/obstacle_field.hpp"
#include "softplan/sim/material_monitor.hpp"

namespace softplan::app {

int free_run(const Scene& scene, const FreeRunOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string backend = options.backend.empty() ? scene.simulation.backend : options.backend;
  Result<std::unique_ptr<Simulator>> made = make_scene_simulator(backend, scene);
  print_diagnostics(made.diagnostics());
  if (!made.ok()) return to_int(ExitCode::kBadInput);
  Simulator& sim = *made.value();

  RunSummary summary = start_summary(scene, sim);

  std::string error;
  TrajectoryWriter trajectory;
  if (!trajectory.open(options.out_dir, {}, error)) {
    std::fprintf(stderr, "softplan: %s\n", error.c_str());
    return to_int(ExitCode::kInternalError);
  }
  const ObstacleField field(scene.obstacles);
  const auto record = [&] {
    MaterialReading reading;
    const TrajectorySample sample = sample_simulator(sim, sim.time(), &reading);
    trajectory.write(sample);
    summary.min_volume_ratio = std::min(summary.min_volume_ratio, reading.volume_ratio);
    summary.max_spring_strain = std::max(summary.max_spring_strain, reading.max_spring_strain);
    summary.max_penetration =
        std::max(summary.max_penetration, max_penetration(field, sim.positions()));
    summary.final_volume_ratio = reading.volume_ratio;
    summary.final_centroid = sample.centroid;
    summary.final_kinetic_energy = sample.kinetic_energy;
    if (options.on_step) options.on_step(sim);
  };
  summary.min_volume_ratio = measure_material(sim.model(), sim.positions()).volume_ratio;
  record();

  const double dt = scene.simulation.dt;
  // Whole steps up to max_time (a last step that would overshoot by more than half is not taken).
  const auto steps = static_cast<std::int64_t>(std::llround(scene.simulation.max_time / dt));
  for (std::int64_t n = 0; n < steps; ++n) {
    if (!sim.step(dt).ok()) break;
    record();
  }
  summary.steps = sim.step_count();
  summary.sim_seconds = sim.time();
  if (!sim.status().ok()) {
    summary.status = "unstable";
    summary.instability = sim.status();
  }
  summary.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const bool trajectory_ok = trajectory.close(error);
  if (!trajectory_ok || !write_report(options.out_dir, report_json(summary), error)) {
    std::fprintf(stderr, "softplan: %s\n", error.c_str());
    return to_int(ExitCode::kInternalError);
  }
  if (!options.quiet) {
    std::printf(
        "%s: %s on %s (%s), %lld steps, %.3g s simulated in %.3g s; V/V0 final %.4f, "
        "min %.4f; max strain %.4f; report in %s\n",
        scene.source_path.c_str(), summary.status.c_str(), summary.backend.c_str(),
        summary.integrator.c_str(), static_cast<long long>(summary.steps), summary.sim_seconds,
        summary.wall_seconds, summary.final_volume_ratio, summary.min_volume_ratio,
        summary.max_spring_strain, options.out_dir.c_str());
  }
  if (!sim.status().ok()) {
    std::fprintf(stderr, "softplan: simulation unstable: %s (quantity %s)\n",
                 sim.status().message.c_str(), sim.status().quantity.c_str());
    return to_int(ExitCode::kUnstable);
  }
  return to_int(ExitCode::kSuccess);
}

}  // namespace softplan::app
