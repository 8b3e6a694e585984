#pragma once
// `softplan bench`, section "threads" (docs/performance.md, "Threads"): the speed-up of
// simulation.threads 2 over 1 at 10 242 nodes (free flight, resting on a box floor, the implicit
// integrator) and `auto` against 1 thread on the small bodies, where auto must pick 1.

#include <functional>

#include "harness/bench_suite.hpp"

namespace softplan::bench {

// Adds the section's rows through `add`; `budget` is the wall time per timed figure (s).
void bench_threads(bool quick, double budget, const std::function<void(BenchRow)>& add);

}  // namespace softplan::bench
