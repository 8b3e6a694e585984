#pragma once
// The state of one run of a sweep, kept in its folder as status.json by the process that ran it.
// A run is `finished` when its process ended with a run's own exit code (0, 3..8: every outcome
// of the failure taxonomy is a result) and left report.json; anything else is retried when the
// sweep runs again.

#include <optional>
#include <string>

#include "scene/enum_table.hpp"

namespace softplan::sweep {

enum class RunState {
  kPending,      // not run yet (no status.json)
  kFinished,     // the run ended and wrote its report
  kFailed,       // the process exited with an error (1: internal, 2: bad input) or no report
  kCrashed,      // the process died of a signal it did not ask for
  kKilled,       // the sweep killed it: past limits.kill_after_seconds
  kInterrupted,  // SIGINT/SIGTERM reached it (exit 130/143)
};
inline constexpr EnumName<RunState> kRunStateNames[] = {
    {"pending", RunState::kPending}, {"finished", RunState::kFinished},
    {"failed", RunState::kFailed},   {"crashed", RunState::kCrashed},
    {"killed", RunState::kKilled},   {"interrupted", RunState::kInterrupted}};
inline constexpr EnumTable<RunState> kRunStates{kRunStateNames};

inline constexpr const char* kRunStatusFileName = "status.json";

struct RunStatus {
  RunState state = RunState::kPending;
  int exit_code = -1;         // the process's exit status; -1 when it died of a signal
  int signal = 0;             // the signal that ended it, 0 when it exited
  int attempts = 0;           // processes started for this run, over every sweep invocation
  double wall_seconds = 0.0;  // s, the last attempt's, from start to reaped
  std::string detail;         // why it is not finished ("killed after 300 s", "SIGSEGV")
};

// How a process that ran a run ended -> its state. `report_written`: report.json is there.
[[nodiscard]] RunState classify_exit(std::optional<int> exit_code, int signal, bool killed,
                                     bool report_written);

[[nodiscard]] std::string run_status_json(const RunStatus& status);
// DIR/status.json; a missing or unreadable one is a pending run (attempts 0).
[[nodiscard]] RunStatus read_run_status(const std::string& dir);

}  // namespace softplan::sweep
