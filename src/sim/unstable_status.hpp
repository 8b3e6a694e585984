#pragma once
// Internal: the status both backends report when a step goes wrong, worded the same way.

#include <cstdint>
#include <string>

#include "softplan/sim/step_stats.hpp"

namespace softplan {

// A value as an unstable status quotes it ("%g": six significant digits).
[[nodiscard]] std::string status_number(double value);

// kUnstable in step `step` (node -1: not node-specific): the message is "step N, node i: what".
[[nodiscard]] SimStatus unstable_status(std::int64_t step, std::int32_t node, std::string quantity,
                                        double value, const std::string& what);

}  // namespace softplan
