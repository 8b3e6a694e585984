#pragma once
// A sweep as OMPL benchmark logs: the text format ompl::tools::Benchmark writes, which Debian's
// `ompl_benchmark_statistics` (package ompl-demos) reads into the SQLite database Planner Arena
// (package ompl-plannerarena) shows. One experiment per scene, the configurations as its
// "planners", one entry per run that was started. That tool reads one experiment per file, so
// each scene gets its own log (docs/sweeps.md).
//
// Each run's properties: time REAL (s of wall time), solved BOOLEAN, outcome ENUM (the report's
// outcome, or the state of a run that did not finish), and the report's seed, simulated time,
// replans, path length, distance to the goal, strain, volume, penetration, steps and roadmap.

#include <string>
#include <vector>

#include "sweep/sweep_results.hpp"

namespace softplan::sweep {

struct OmplLogHeader {
  std::string host;        // one word
  std::string start_time;  // ISO 8601, "2026-12-19T23:56:30"
  std::string cpu_info;    // free text, may be empty
  double total_seconds = 0.0;
};

struct OmplLog {
  std::string experiment;  // the scene's name, spaces replaced
  std::string file_name;   // "<experiment>.log", made unique
  std::string text;
};

// One log per scene with at least one started run, in plan order.
[[nodiscard]] std::vector<OmplLog> ompl_benchmark_logs(const SweepPlan& plan,
                                                       const SweepResults& results,
                                                       const OmplLogHeader& header);

// The outcome enum's values, in order (its integer is the index).
[[nodiscard]] std::vector<std::string> ompl_outcome_names();

}  // namespace softplan::sweep
