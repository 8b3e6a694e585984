#include "run/start_result.hpp"

#include "sim/native/stable_step.hpp"
#include "sim/soft_body_model.hpp"
#include "softplan/run/run_context.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan::run {

RunResult start_result(const RunContext& context) {
  const Scene& scene = context.scene();
  RunResult result;
  result.scene_path = scene.source_path;
  result.scene_name = scene.name;
  result.backend = std::string(context.simulator().backend_name());
  result.integrator = scene.simulation.integrator;
  result.threads = context.simulator().threads();
  result.dt = scene.simulation.dt;
  result.dt_auto = scene.simulation.dt_auto;
  result.stats.final_dt = scene.simulation.dt;
  if (const StableStepEstimate* e = context.stable_step()) {
    result.stable_dt = e->stable_dt;
    result.omega_max = e->omega_max;
  }
  result.nodes = context.model().node_count();
  result.elements = context.model().tets.size();
  result.seed = context.seed();
  result.warnings = context.warnings();
  return result;
}

}  // namespace softplan::run
