#include "softplan/run/run.hpp"

namespace softplan::run {

RunResult run_scene(RunContext& context, const PlanningOptions& options, Observers observers) {
  return context.scene().task ? run_planning(context, options, observers)
                              : run_free(context, observers);
}

}  // namespace softplan::run
