#pragma once
// `softplan bench`, section "view" (docs/performance.md, "Replay page"): the size of the GLB of the
// narrow_gap run with frames, and how long headless Chromium takes to show its replay page.

#include <functional>
#include <string>

#include "harness/bench_suite.hpp"

namespace softplan::bench {

void bench_view(const std::string& out_dir, const std::function<void(BenchRow)>& add);

}  // namespace softplan::bench
