#pragma once
// `softplan bench`, section "step_contact" (docs/performance.md, "Contact"): the native step of a
// body resting on a box floor and on a 100 k-triangle mesh floor against the free flight of the
// same body, at 642 and 10 242 nodes, timed in interleaved blocks of the same run; and two soft
// balls pressed together against one alone (soft–soft contact, no target).

#include <functional>

#include "harness/bench_suite.hpp"

namespace softplan::bench {

// Adds the section's rows through `add`; `budget` is the wall time per timed figure (s).
void bench_step_contact(bool quick, double budget, const std::function<void(BenchRow)>& add);

}  // namespace softplan::bench
