#pragma once
// Process exit codes of the softplan CLI: one table, printed by `softplan --help` and the README.

namespace softplan {

enum class ExitCode : int {
  kSuccess = 0,         // the command did what was asked (a run reached its goal)
  kInternalError = 1,   // a bug or an environment failure (cannot write output, no GL context)
  kBadInput = 2,        // the scene, a mesh or a command-line argument is invalid
  kNoSafePath = 3,      // the planner found no route the body can take without breaking a limit
  kReplanBudget = 4,    // the replanning budget ran out before the goal was reached
  kUnstable = 5,        // the simulation went unstable (NaN/inf, runaway speed or energy)
  kGoalNotReached = 6,  // the follower stalled or simulated time ran out short of the goal
};

constexpr int to_int(ExitCode code) { return static_cast<int>(code); }

}  // namespace softplan
