#pragma once
// Internal to the run layer: the result's fields that describe a run before it starts.

#include "softplan/run/run_context.hpp"
#include "softplan/run/run_result.hpp"

namespace softplan::run {

RunResult start_result(const RunContext& context);

}  // namespace softplan::run
