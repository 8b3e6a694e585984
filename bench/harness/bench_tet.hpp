#pragma once
// `softplan bench`, section "tet" (docs/performance.md, "Volumetric bodies"): a tet_box of about
// 10 000 elements (E = 1 MPa, ν = 0.3, ρ = 1000 kg/m³, corotated and neo_hookean) dropped onto a
// floor: native semi-implicit at 0.9 × its stable step (estimate_stable_step), native implicit at
// 20 × and 50 × that step (simulated seconds per wall second, and their ratio against the ≥ 10 ×
// target), Bullet on the same body at the semi-implicit step (native over Bullet against the ≥ 2 ×
// target).
// --quick: a 6 × 6 × 6-cell box (1 296 elements).

#include <functional>

#include "harness/bench_suite.hpp"

namespace softplan::bench {

// Adds the section's rows through `add`; `budget` is the wall time per timed figure (s).
void bench_tet(bool quick, double budget, const std::function<void(BenchRow)>& add);

}  // namespace softplan::bench
