#pragma once
// The names of report.json's top-level enumerated fields (docs/schemas/report.schema.json).

#include "softplan/scene/enum_table.hpp"

namespace softplan::run {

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

}  // namespace softplan::run
