#pragma once
// `softplan bench`, section "kinodynamic" (docs/performance.md, "Snapshots and kinodynamic
// planning"): what the kinodynamic planners pay per propagation besides stepping — one snapshot()
// and one restore() on each backend at 642 and 10 242 nodes, as seconds and as a fraction of one
// step of the same body — and the propagation rate of a whole plan on the ledge scene.

#include <functional>

#include "harness/bench_suite.hpp"

namespace softplan::bench {

void bench_kinodynamic(bool quick, const std::function<void(BenchRow)>& add);

}  // namespace softplan::bench
