#pragma once
// report.json: the serialisation of a RunResult, described by docs/report.schema.json. Every
// key appears once; non-finite numbers are written as null.

#include <string>

#include "softplan/run/run_result.hpp"

namespace softplan::run {

// Bumped on any change of the report's keys or their meaning. 3: tunnelled_nodes, the honest
// max_penetration (material_monitor's measure_penetration), the tunnelled outcome and constraint.
// 6: one fact per key (docs/report-keys.md maps each removed or renamed key to its replacement).
inline constexpr int kReportSchemaVersion = 6;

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

// The report as pretty-printed JSON text (2-space indent, trailing newline).
[[nodiscard]] std::string report_json(const RunResult& result);

}  // namespace softplan::run
