#pragma once
// `softplan bench`, section "narrow" (docs/planning.md, "The default planner"): the default
// planner on the two shipped traps, bug_trap and long_tunnel_trap. Each scene's planner map is
// put back to the defaults (PlannerSettings{}) except its clearance, and the first query of a run
// (the initial roadmap, start and goal attached, the direct segment tried, then find_path) is
// timed over seeds 1..20 (5 with --quick). A seed that never connects counts as an infinite time.
// The value is the thread's CPU time (its wall time on an idle core: the machine these figures
// come from is shared), the wall time is in the note.
// Rows: median and 95th percentile (targets ≤ 0.5 s and ≤ 2 s), and, without --quick, the same
// figures for the candidates the default was chosen from.

#include <functional>

#include "harness/bench_suite.hpp"

namespace softplan::bench {

void bench_narrow(bool quick, const std::function<void(BenchRow)>& add);

}  // namespace softplan::bench
