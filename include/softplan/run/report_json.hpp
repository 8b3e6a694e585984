#pragma once
/// @file
/// report.json: the serialisation of a RunResult, described by docs/report.schema.json. Every
/// key appears once; non-finite numbers are written as null.

#include <string>

#include "softplan/run/run_result.hpp"

namespace softplan::run {

/// Bumped on any change of the report's keys or their meaning. 3: tunnelled_nodes, the honest
/// max_penetration (material_monitor's measure_penetration), the tunnelled outcome and constraint.
/// 6: one fact per key (docs/report-keys.md maps each removed or renamed key to its replacement).
/// 7: "build", the source revision and the OMPL, Bullet and Assimp versions of the program.
/// 10: "threads", the threads one step used.
inline constexpr int kReportSchemaVersion = 10;

/// The report as pretty-printed JSON text (2-space indent, trailing newline).
[[nodiscard]] std::string report_json(const RunResult& result);

}  // namespace softplan::run
