// status.json of a sweep run (run_status.hpp).

#include "sweep/run_status.hpp"

#include <csignal>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "softplan/base/exit_codes.hpp"
#include "sweep/json_file.hpp"

namespace softplan::sweep {

RunState classify_exit(std::optional<int> exit_code, int signal, bool killed, bool report_written) {
  if (killed) return RunState::kKilled;
  if (!exit_code)
    return signal == SIGINT || signal == SIGTERM ? RunState::kInterrupted : RunState::kCrashed;
  switch (static_cast<ExitCode>(*exit_code)) {
    case ExitCode::kInterrupted:
    case ExitCode::kTerminated:
      return RunState::kInterrupted;
    case ExitCode::kSuccess:
    case ExitCode::kNoSafePath:
    case ExitCode::kReplanBudget:
    case ExitCode::kUnstable:
    case ExitCode::kTimeBudget:
    case ExitCode::kRoadmapBudget:
    case ExitCode::kTunnelled:
      return report_written ? RunState::kFinished : RunState::kFailed;
    default:
      return RunState::kFailed;
  }
}

std::string run_status_json(const RunStatus& s) {
  const nlohmann::json j = {{"state", kRunStates.name(s.state)},
                            {"exit_code", s.exit_code},
                            {"signal", s.signal},
                            {"attempts", s.attempts},
                            {"wall_seconds", s.wall_seconds},
                            {"detail", s.detail}};
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

RunStatus read_run_status(const std::string& dir) {
  RunStatus status;
  const nlohmann::json j =
      detail::read_json_file((std::filesystem::path(dir) / kRunStatusFileName).string());
  if (!j.is_object()) return status;
  const std::optional<RunState> state = kRunStates.parse(j.value("state", std::string()));
  if (!state) return status;
  try {
    status.exit_code = j.value("exit_code", -1);
    status.signal = j.value("signal", 0);
    status.attempts = j.value("attempts", 0);
    status.wall_seconds = j.value("wall_seconds", 0.0);
    status.detail = j.value("detail", std::string());
    status.state = *state;
  } catch (const nlohmann::json::exception&) {
    return RunStatus{};  // a hand-edited file: the run is pending again
  }
  return status;
}

}  // namespace softplan::sweep
