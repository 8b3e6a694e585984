#pragma once
// Executing a sweep's runs (docs/sweeps.md): each in its own process from the pool
// (process_pool.hpp), into DIR/runs/<id>/ (inputs.json, log.txt, report.json, trajectory.csv,
// status.json). A run already finished is skipped; any other is run (again) once per invocation.
// Progress on stderr: a bar on a terminal, a line every 10 s otherwise.

#include <atomic>
#include <cstddef>
#include <string>
#include <vector>

#include "sweep/sweep_plan.hpp"

namespace softplan::sweep {

inline constexpr const char* kRunLogName = "log.txt";
inline constexpr const char* kInputsName = "inputs.json";

struct SweepRunOptions {
  int jobs = 1;
  bool quiet = false;  // no progress output
  const std::atomic<int>* interrupt = nullptr;
};

struct SweepRunCounts {
  std::size_t skipped = 0;     // finished before this invocation
  std::size_t finished = 0;    // finished now
  std::size_t unfinished = 0;  // failed, crashed, killed
  std::size_t interrupted = 0;
  bool stopped = false;  // the interrupt flag was set
};

// "" when `dir` is a folder a sweep may write into: absent, empty, or a sweep's own (it has
// sweep.json), else why not (the tables it writes would replace a stranger's files of the same
// names); the message ends asking for another --out.
[[nodiscard]] std::string check_out_dir(const std::string& dir);

// DIR/sweep.json (the plan), DIR made first. False with `error` naming the file and the reason.
bool write_plan(const SweepPlan& plan, const std::string& dir, std::string& error);

SweepRunCounts execute_runs(const sweep::SweepPlan& plan,
                            const std::vector<const sweep::PlannedRun*>& runs,
                            const std::string& dir, const SweepRunOptions& options);

// One run, in the calling process: the body of a pool job. Returns the run's exit status.
int run_planned(const sweep::PlannedRun& run, const sweep::SweepLimits& limits,
                const std::string& folder, const std::atomic<int>* interrupt);

}  // namespace softplan::sweep
