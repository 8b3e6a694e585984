#pragma once
// `softplan bench`, section "sweep" (docs/performance.md, "Sweeps"): the process pool's
// throughput at -j 2 against -j 1 on a CPU-bound sweep, the cost per run of the pool and its
// bookkeeping on a sweep of trivial runs, and resuming a finished sweep. Each sweep runs as
// `softplan sweep` in a process of its own (a fresh, single-threaded parent, as a user gets).

#include <functional>
#include <string>

#include "harness/bench_suite.hpp"

namespace softplan::bench {

void bench_sweep(bool quick, const std::string& out_dir, const std::function<void(BenchRow)>& add);

}  // namespace softplan::bench
