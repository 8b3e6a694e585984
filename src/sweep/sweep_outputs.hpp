#pragma once
// The files a sweep's folder gets from its runs (docs/sweeps.md), written after a local sweep
// and by `softplan sweep collect`, also for a partial sweep:
//   sweep.csv, summary.csv, summary.md (sweep_results.hpp);
//   ompl/<scene>.log   OMPL benchmark logs (ompl_log.hpp), one experiment per scene;
//   plots/             success_rate.png and wall_time.png with gnuplot when it is on PATH (the
//                      data and script either way).

#include <string>

#include "sweep/sweep_results.hpp"

namespace softplan::sweep {

struct SweepOutputOptions {
  bool plots = true;
};

// Reads the runs' folders and writes the files; false with `error` when one cannot be written.
bool write_sweep_outputs(const sweep::SweepPlan& plan, const std::string& dir,
                         const SweepOutputOptions& options, sweep::SweepResults& results,
                         std::string& error);

// "18 of 20 runs finished; 1 failed, crashed or killed (retried by running the sweep again);
// 1 not started" and the summary table, on stdout.
void print_sweep_summary(const sweep::SweepPlan& plan, const sweep::SweepResults& results,
                         const std::string& dir);

}  // namespace softplan::sweep
