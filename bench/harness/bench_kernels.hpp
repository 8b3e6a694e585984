#pragma once
// `softplan bench`, section "kernels" (docs/performance.md, "SIMD and threaded kernels"): native
// free flight of the benchmark ball (no gravity, semi-implicit, dt 1/600 s) at 642 and 10 242
// nodes on 1 and 2 threads (vertex-steps/s, median of 3 timings), the 2-thread speed-up, and the
// spring stage alone: the scalar kernel against the structure-of-arrays one on the same springs.
// --quick: 2 562 and 10 242 nodes with a shorter budget.

#include <functional>

#include "harness/bench_suite.hpp"

namespace softplan::bench {

// Adds the section's rows through `add`; `budget` is the wall time per timed figure (s).
void bench_kernels(bool quick, double budget, const std::function<void(BenchRow)>& add);

}  // namespace softplan::bench
