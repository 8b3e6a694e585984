#pragma once
// `softplan bench`: the whole-run figures of docs/performance.md (the original report's timing
// analysis, both backends). Micro-benchmarks live in bench/ (Google Benchmark); this measures what
// a user sees: step rate against vertex count, the largest stable dt, contact cost against obstacle
// triangles, planner, renderer and the sim-vs-render split. Every figure is a wall-clock
// measurement taken in this run; ratios are formed only between figures of the same run.

#include <string>
#include <vector>

#include "softplan/scene/scene.hpp"

namespace softplan::bench {

struct BenchOptions {
  bool quick = false;  // small sizes only: finishes in under a minute (CI checks it runs)
  std::string out_dir = "out/bench";
  bool plots = true;                  // PNG plots with gnuplot when it is on PATH
  std::vector<std::string> sections;  // only these (bench_section_names()); empty: all
};

// The floor every benchmark body rests on: a 9 × 1 × 9 m box whose top face is y = 0.
[[nodiscard]] Obstacle bench_box_floor();

// A flat 8 × 8 m floor of about `triangles` triangles (a square grid, two per cell, CCW seen from
// +y), top face y = 0: the mesh floor the contact figures rest on.
[[nodiscard]] Obstacle bench_mesh_floor(int triangles);

// The sections `--section` takes, in the order they run.
[[nodiscard]] const std::vector<std::string>& bench_section_names();

// One measured figure: section ("step", "stable_dt", "contact", ...), the configuration, the
// x value it was measured at (vertices, triangles, milestones, ...) and the value with its unit.
struct BenchRow {
  std::string section;
  std::string backend;
  std::string config;
  double x = 0.0;
  double value = 0.0;
  std::string unit;
  std::string note;
  std::string target{};  // the figure a row must reach ("≥ 0.8", "≤ 0.5 s"); empty: none
  bool target_met{false};
};

// A row's target: `text` says what it must reach, `met` whether this run's value did. The table
// and bench.csv print it beside the value with a met / missed mark (docs/performance.md,
// "Targets").
BenchRow with_target(BenchRow row, std::string text, bool met);

// "met", "missed" or "" (no target).
[[nodiscard]] std::string target_mark(const BenchRow& row);

// Runs every section, prints the table to stdout, writes DIR/bench.csv (and plots). Returns the
// rows; an empty `error` means success.
struct BenchReport {
  std::vector<BenchRow> rows;
  std::string error;
};
BenchReport run_bench_suite(const BenchOptions& options);

}  // namespace softplan::bench
