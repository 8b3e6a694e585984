// The free run: a scene without a task simulated to simulation.max_time.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "run/start_result.hpp"
#include "run/step_recorder.hpp"
#include "softplan/run/run.hpp"

namespace softplan::run {

RunResult run_free(RunContext& context, Observers observers) {
  const auto t0 = std::chrono::steady_clock::now();
  RunResult result = start_result(context);
  StepRecorder recorder(context, observers, result.stats);
  Simulator& sim = context.simulator();
  recorder.record();

  const SimulationSettings& settings = context.scene().simulation;
  double dt = settings.dt;
  // Whole steps up to max_time (a last step that would overshoot by more than half is not taken).
  auto remaining = static_cast<std::int64_t>(std::llround(settings.max_time / dt));
  const auto deadline = context.wall_deadline(t0);
  bool stopped = false;
  // simulation.recovery_halvings: a checkpoint every kRecoveryCheckpointSteps steps; a guard
  // trip restores it and goes on at half the step.
  const bool recovering = settings.recovery_halvings > 0;
  SimSnapshot checkpoint;
  std::int64_t since_checkpoint = kRecoveryCheckpointSteps;
  while (remaining > 0) {
    if (context.interrupted() || std::chrono::steady_clock::now() >= deadline) {
      stopped = true;
      break;
    }
    if (recovering && since_checkpoint >= kRecoveryCheckpointSteps) {
      checkpoint = sim.snapshot();
      since_checkpoint = 0;
    }
    if (!sim.step(dt).ok()) {
      if (!recovering || result.stats.recoveries >= settings.recovery_halvings ||
          !sim.restore(checkpoint).ok())
        break;
      dt *= 0.5;
      ++result.stats.recoveries;
      remaining = std::llround((settings.max_time - sim.time()) / dt);
      since_checkpoint = 0;
      continue;
    }
    context.clock().advance(dt);
    recorder.record();
    --remaining;
    ++since_checkpoint;
  }
  result.stats.final_dt = dt;
  if (stopped) {
    result.outcome = context.interrupted() ? RunOutcome::kInterrupted : RunOutcome::kTimeBudget;
    result.interrupt_signal = context.interrupt_signal();
    result.message = context.interrupted()
                         ? "interrupted"
                         : "the wall-clock budget ran out (simulation.max_wall_seconds)";
  } else if (sim.status().ok() && result.stats.tunnelled_nodes > 0) {
    // Ran to the end, but through an obstacle: not a result to trust (material_monitor.hpp).
    char first[48];
    std::snprintf(first, sizeof first, "%g s", result.stats.first_tunnel_time);
    result.outcome = RunOutcome::kTunnelled;
    result.message = std::to_string(result.stats.tunnelled_nodes) + " of " +
                     std::to_string(result.nodes) +
                     " body nodes passed through an obstacle (the first at t = " + first +
                     "): the trajectory is not physical; a smaller simulation.dt resolves "
                     "faster motion";
  } else if (sim.status().ok()) {
    result.outcome = RunOutcome::kCompleted;
    result.message = "ran for simulation.max_time";
  } else {
    result.outcome = RunOutcome::kUnstable;
    result.instability = sim.status();
    result.message = "simulation unstable: " + sim.status().message;
  }
  result.stats.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  recorder.finish(result);
  return result;
}

}  // namespace softplan::run
