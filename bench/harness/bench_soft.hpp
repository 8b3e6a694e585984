#pragma once
// `softplan bench`, section "soft" (docs/performance.md, "Soft worlds"): the robot (642 nodes)
// pushed into an anchored soft ball on both backends, beside the robot alone, and how native's
// soft–soft contact stage grows with the obstacle's node count.

#include <functional>

#include "harness/bench_suite.hpp"

namespace softplan::bench {

// Adds the section's rows through `add`; `budget` is the wall time per timed figure (s).
void bench_soft(bool quick, double budget, const std::function<void(BenchRow)>& add);

}  // namespace softplan::bench
