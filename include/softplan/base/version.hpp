#pragma once
/// @file
/// The library's version (CMake's project version), as written into every report.

#include <string_view>

namespace softplan {

[[nodiscard]] std::string_view softplan_version();

}  // namespace softplan
