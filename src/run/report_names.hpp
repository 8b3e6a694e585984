#pragma once
// The names report.json writes for each enumeration of a run's result (docs/schemas/
// report.schema.json checks them: tests/run/report_schema_enums_test.cpp).

#include "scene/enum_table.hpp"
#include "softplan/run/run_result.hpp"

namespace softplan::run {

// The report's spellings of RunOutcome (report.json "outcome").
inline constexpr EnumName<RunOutcome> kRunOutcomeNames[] = {
    {"completed", RunOutcome::kCompleted},        {"success", RunOutcome::kSuccess},
    {"no_safe_path", RunOutcome::kNoSafePath},    {"roadmap_budget", RunOutcome::kRoadmapBudget},
    {"replan_budget", RunOutcome::kReplanBudget}, {"unstable", RunOutcome::kUnstable},
    {"time_budget", RunOutcome::kTimeBudget},     {"interrupted", RunOutcome::kInterrupted},
    {"bad_input", RunOutcome::kBadInput},         {"tunnelled", RunOutcome::kTunnelled}};
// RunOutcome <-> name, over kRunOutcomeNames.
inline constexpr EnumTable<RunOutcome> kRunOutcomes{kRunOutcomeNames};

// The spellings of ReturnMode (the CLI's return option, report.json "return_mode").
inline constexpr EnumName<ReturnMode> kReturnModeNames[] = {{"drive", ReturnMode::kDrive},
                                                            {"restore", ReturnMode::kRestore}};
// ReturnMode <-> name, over kReturnModeNames.
inline constexpr EnumTable<ReturnMode> kReturnModes{kReturnModeNames};

// The report's name of each BrokenConstraint.
inline constexpr EnumName<BrokenConstraint> kBrokenConstraintNames[] = {
    {"max_spring_strain", BrokenConstraint::kMaxSpringStrain},
    {"min_volume_ratio", BrokenConstraint::kMinVolumeRatio},
    {"stall", BrokenConstraint::kStall},
    {"tunnelled", BrokenConstraint::kTunnelled},
    {"soft_obstacle_strain", BrokenConstraint::kSoftObstacleStrain},
    {"soft_obstacle_volume", BrokenConstraint::kSoftObstacleVolume},
    {"max_principal_strain", BrokenConstraint::kMaxPrincipalStrain},
    {"min_element_volume_ratio", BrokenConstraint::kMinElementVolumeRatio}};
// Lookup of kBrokenConstraintNames.
inline constexpr EnumTable<BrokenConstraint> kBrokenConstraints{kBrokenConstraintNames};

// The report's name of each RoadmapCacheState.
inline constexpr EnumName<RoadmapCacheState> kRoadmapCacheStateNames[] = {
    {"off", RoadmapCacheState::kOff},
    {"hit", RoadmapCacheState::kHit},
    {"miss", RoadmapCacheState::kMiss},
    {"stale", RoadmapCacheState::kStale},
    {"unusable", RoadmapCacheState::kUnusable}};
// Lookup of kRoadmapCacheStateNames.
inline constexpr EnumTable<RoadmapCacheState> kRoadmapCacheStates{kRoadmapCacheStateNames};

// The report's name of each BudgetSetting: its scene key ("" for none).
inline constexpr EnumName<BudgetSetting> kBudgetSettingNames[] = {
    {"", BudgetSetting::kNone},
    {"planner.max_milestones", BudgetSetting::kMaxMilestones},
    {"planner.max_seconds", BudgetSetting::kMaxSeconds},
    {"planner.rrt_max_iterations", BudgetSetting::kRrtMaxIterations},
    {"planner.max_replans", BudgetSetting::kMaxReplans},
    {"planner.kinodynamic.max_propagations", BudgetSetting::kMaxPropagations},
    {"simulation.max_time", BudgetSetting::kMaxTime},
    {"simulation.max_wall_seconds", BudgetSetting::kMaxWallSeconds}};
// Lookup of kBudgetSettingNames.
inline constexpr EnumTable<BudgetSetting> kBudgetSettings{kBudgetSettingNames};

// The report's spellings of KinodynamicEnd (report.json planning.kinodynamic "end").
inline constexpr EnumName<KinodynamicEnd> kKinodynamicEndNames[] = {
    {"solved", KinodynamicEnd::kSolved},
    {"max_propagations", KinodynamicEnd::kBudget},
    {"deadline", KinodynamicEnd::kDeadline},
    {"interrupted", KinodynamicEnd::kInterrupted}};
// KinodynamicEnd <-> name, over kKinodynamicEndNames.
inline constexpr EnumTable<KinodynamicEnd> kKinodynamicEnds{kKinodynamicEndNames};

// report.json's `kind`: a scene with a task, or a free run.
enum class ReportKind { kFree, kPlanning };
inline constexpr EnumName<ReportKind> kReportKindNames[] = {{"free", ReportKind::kFree},
                                                            {"planning", ReportKind::kPlanning}};
inline constexpr EnumTable<ReportKind> kReportKinds{kReportKindNames};

// report.json's `status`: whether the simulator reported numerical trouble (then `instability`
// says where).
enum class ReportStatus { kOk, kUnstable };
inline constexpr EnumName<ReportStatus> kReportStatusNames[] = {
    {"ok", ReportStatus::kOk}, {"unstable", ReportStatus::kUnstable}};
inline constexpr EnumTable<ReportStatus> kReportStatuses{kReportStatusNames};

// report.json `body.kind`: a pressurised surface or a solid of tetrahedra.
enum class ReportBodyKind { kPressure, kVolumetric };
inline constexpr EnumName<ReportBodyKind> kReportBodyKindNames[] = {
    {"pressure", ReportBodyKind::kPressure}, {"volumetric", ReportBodyKind::kVolumetric}};
inline constexpr EnumTable<ReportBodyKind> kReportBodyKinds{kReportBodyKindNames};

}  // namespace softplan::run
