#pragma once
/// @file
/// Process exit codes of the softplan CLI: one table, printed by `softplan --help` and the README.

namespace softplan {

/// The exit status of every softplan command (RunResult::exit_status maps a run's outcome to it).
enum class ExitCode : int {
  kSuccess = 0,        ///< the command did what was asked (a run reached its goal)
  kInternalError = 1,  ///< a bug or an environment failure (cannot write output, no GL context)
  kBadInput = 2,       ///< the scene, a mesh or a command-line argument is invalid
  kNoSafePath = 3,     ///< routes existed; every one broke a material limit or stalled the body
  kReplanBudget = 4,   ///< planner.max_replans failed segments before the goal was reached
  kUnstable = 5,       ///< the simulation went unstable (NaN/inf, runaway speed or energy)
  kTimeBudget = 6,     ///< simulated or wall-clock time ran out short of the goal
  kRoadmapBudget = 7,  ///< start and goal never connected within the roadmap's budget
  kTunnelled = 8,      ///< a free run's body passed through an obstacle (report: tunnelled_nodes)
  kInterrupted = 130,  ///< SIGINT (128 + 2); the report is complete up to the interruption
  kTerminated = 143,   ///< SIGTERM (128 + 15)
};

/// The code as the integer a process exits with (std::exit, main's return value).
constexpr int to_int(ExitCode code) { return static_cast<int>(code); }

}  // namespace softplan
