#include "softplan/run/run_result.hpp"

#include "run/report_names.hpp"
#include "run/start_result.hpp"
#include "sim/native/stable_step.hpp"
#include "softplan/scene/scene.hpp"

namespace softplan::run {

ExitCode exit_code(RunOutcome outcome) {
  switch (outcome) {
    case RunOutcome::kCompleted:
    case RunOutcome::kSuccess:
      return ExitCode::kSuccess;
    case RunOutcome::kNoSafePath:
      return ExitCode::kNoSafePath;
    case RunOutcome::kReplanBudget:
      return ExitCode::kReplanBudget;
    case RunOutcome::kUnstable:
      return ExitCode::kUnstable;
    case RunOutcome::kRoadmapBudget:
      return ExitCode::kRoadmapBudget;
    case RunOutcome::kTimeBudget:
      return ExitCode::kTimeBudget;
    case RunOutcome::kInterrupted:
      return ExitCode::kInterrupted;
    case RunOutcome::kBadInput:
      return ExitCode::kBadInput;
    case RunOutcome::kTunnelled:
      return ExitCode::kTunnelled;
  }
  return ExitCode::kInternalError;
}

int RunResult::exit_status() const {
  if (outcome != RunOutcome::kInterrupted) return to_int(exit_code(outcome));
  return interrupt_signal > 0 && interrupt_signal < 64 ? 128 + interrupt_signal
                                                       : to_int(ExitCode::kInterrupted);
}

int FailureReport::failures_for(BrokenConstraint c) const {
  switch (c) {
    case BrokenConstraint::kMaxSpringStrain:
      return removed_strain;
    case BrokenConstraint::kMinVolumeRatio:
      return removed_volume;
    case BrokenConstraint::kStall:
      return removed_stall;
    case BrokenConstraint::kTunnelled:
      return removed_tunnelled;
    case BrokenConstraint::kSoftObstacleStrain:
      return removed_soft_obstacle_strain;
    case BrokenConstraint::kSoftObstacleVolume:
      return removed_soft_obstacle_volume;
    case BrokenConstraint::kMaxPrincipalStrain:
      return removed_principal_strain;
    case BrokenConstraint::kMinElementVolumeRatio:
      return removed_element_volume;
  }
  return 0;
}

double PlanningReport::path_length() const {
  double length = 0.0;
  for (std::size_t i = 1; i < path_positions.size(); ++i)
    length += norm(path_positions[i] - path_positions[i - 1]);
  return length;
}

std::string_view outcome_name(RunOutcome outcome) { return kRunOutcomes.name(outcome); }

}  // namespace softplan::run
