#include "app/cli_support.hpp"

#include <cstdio>

namespace softplan::app {

void print_diagnostics(const std::vector<Diagnostic>& diagnostics) {
  for (const Diagnostic& d : diagnostics) std::fprintf(stderr, "%s\n", d.to_string().c_str());
}

std::string exit_code_help() {
  return "Exit codes:\n"
         "  0  success (a run reached its goal)\n"
         "  1  internal error (a bug, or the environment: output not writable, no GL context)\n"
         "  2  bad input (scene, mesh or argument invalid; the message says file:line:col)\n"
         "  3  no_safe_path: routes existed; every one broke a material limit or stalled the "
         "body\n"
         "  4  replan_budget: planner.max_replans segments failed\n"
         "  5  unstable: NaN/inf, runaway speed or energy (the report says where)\n"
         "  6  time_budget: simulation.max_time or the wall-clock budget ran out\n"
         "  7  roadmap_budget: start and goal never connected within the planner's budget\n"
         "  130  interrupted: SIGINT (the report is complete up to the interruption)\n"
         "  143  interrupted: SIGTERM (the report is complete up to the interruption)\n";
}

}  // namespace softplan::app
