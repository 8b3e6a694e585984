#pragma once
// The free run: a scene without a task (the drop scenes) simulated on one backend to its
// simulation.max_time, writing DIR/report.json and DIR/trajectory.csv (run_report.hpp).

#include <functional>
#include <string>

#include "softplan/scene/scene.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan::app {

struct FreeRunOptions {
  std::string backend;  // "" = scene.simulation.backend
  std::string out_dir;  // the directory for report.json and trajectory.csv (created)
  bool quiet = false;   // no summary line on stdout
  // Called after the initial state (time 0) and after every step, e.g. to record frames.
  std::function<void(const Simulator&)> on_step;
};

// Returns the process exit code (softplan/base/exit_codes.hpp): 0 when the run reached max_time,
// 5 when the simulation went unstable (the report then says step, node and quantity), 2 for a
// scene the backend cannot take (unknown backend, bad body), 1 when the output cannot be written.
int free_run(const Scene& scene, const FreeRunOptions& options);

}  // namespace softplan::app
