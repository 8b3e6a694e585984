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
         "  3  no safe path (no route left in the roadmap within the milestone budget)\n"
         "  4  replanning budget exhausted\n"
         "  5  simulation unstable (NaN/inf, runaway speed or energy; the report says where)\n"
         "  6  goal not reached (follower stalled or simulated time ran out)\n";
}

}  // namespace softplan::app
