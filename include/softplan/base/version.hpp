#pragma once
/// @file
/// The library's version (CMake's project version), as written into every report.

#include <string_view>

namespace softplan {

/// The version string, "MAJOR.MINOR.PATCH" as CMake's project() declares it (report.json
/// "softplan_version", `softplan --version`).
[[nodiscard]] std::string_view softplan_version();

}  // namespace softplan
