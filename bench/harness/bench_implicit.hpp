#pragma once
// `softplan bench`, section "implicit" (docs/performance.md, "Implicit Euler"): backward Euler
// against the explicit integrators and Bullet at the stiffness of the implicit-speed targets, per
// linear solver, and the stiff-ball volume check.

#include <functional>

#include "harness/bench_suite.hpp"

namespace softplan::bench {

// Adds the section's rows through `add`; `budget` is the wall time per timed figure (s).
void bench_implicit(bool quick, double budget, const std::function<void(BenchRow)>& add);

}  // namespace softplan::bench
