#pragma once
// What a sweep's folder holds, read back: each planned run's status and report (also while the
// sweep is partial), and the tables written from them:
//   sweep.csv     one row per planned run: its inputs, its state, and every scalar of its
//                 report.json (nested objects flattened to dotted names: roadmap.milestones);
//   summary.csv   one row per scene x configuration (summarize);
//   summary.md    the same as a Markdown table.

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "sweep/run_status.hpp"
#include "sweep/statistics.hpp"
#include "sweep/sweep_plan.hpp"

namespace softplan::sweep {

inline constexpr const char* kPlanFileName = "sweep.json";
inline constexpr const char* kRunsDirName = "runs";

// DIR/runs/<id>.
[[nodiscard]] std::string run_folder(const std::string& dir, const PlannedRun& run);

inline constexpr const char* kReportName = "report.json";

// Why FOLDER/report.json cannot stand for a finished run, "" when it can: it is missing, larger
// than any report, not JSON (truncated, NaN text), holds a non-finite number, or lacks what
// every report has (schema_version, outcome, success, exit_code, steps, wall_seconds,
// simulated_seconds). A finished run whose report has a problem is run again.
[[nodiscard]] std::string report_problem(const std::string& folder);

// One scalar of a report: its CSV text ("" for null) and its value when it is a number or a
// boolean (1/0).
struct ReportValue {
  std::string text;
  std::optional<double> number;
};

struct RunRecord {
  const PlannedRun* run = nullptr;
  RunStatus status;
  bool has_report = false;
  std::vector<std::pair<std::string, ReportValue>> fields;  // in report order

  [[nodiscard]] const ReportValue* field(std::string_view key) const;
  [[nodiscard]] std::optional<double> number(std::string_view key) const;
  [[nodiscard]] bool finished() const { return status.state == RunState::kFinished; }
  [[nodiscard]] bool success() const;  // finished and the report says success
};

struct SweepResults {
  std::vector<RunRecord> records;  // one per planned run, in plan order
  std::size_t finished = 0;
  std::size_t pending = 0;     // never started
  std::size_t unfinished = 0;  // failed, crashed, killed or interrupted
};

// Reads DIR/runs/<id>/status.json and report.json of every run of `plan` (pointers into it).
[[nodiscard]] SweepResults collect_results(const SweepPlan& plan, const std::string& dir);

[[nodiscard]] std::string sweep_csv(const SweepPlan& plan, const SweepResults& results);

struct ConfigurationSummary {
  std::string scene_name;
  std::string configuration;
  int planned = 0;
  int finished = 0;
  int successes = 0;            // of the finished runs
  Interval success_95;          // Wilson, over the finished runs
  Quartiles wall_seconds;       // s, over the finished runs
  Quartiles simulated_seconds;  // s
  Quartiles replans;            // planning runs only
  Quartiles max_spring_strain;  // (l - l0) / l0
  [[nodiscard]] double success_rate() const {
    return finished > 0 ? static_cast<double>(successes) / finished : 0.0;
  }
};

// One row per scene x configuration, in plan order.
[[nodiscard]] std::vector<ConfigurationSummary> summarize(const SweepResults& results);
[[nodiscard]] std::string summary_csv(const std::vector<ConfigurationSummary>& rows);
[[nodiscard]] std::string summary_markdown(const std::vector<ConfigurationSummary>& rows);

// A CSV field: quoted (RFC 4180) when it holds a comma, a quote or a line break.
[[nodiscard]] std::string csv_field(std::string_view text);

// Text as one cell of a Markdown (GitHub) table: `|` and `\` escaped with a backslash, line
// breaks and other control characters turned into spaces, so that no name can end its cell or
// its row.
[[nodiscard]] std::string markdown_cell(std::string_view text);

// Text as one double-quoted column of a gnuplot data file (plots/summary.dat). gnuplot's data
// reader ends such a string at the next `"` whatever precedes it (`\"` too: it has no escapes
// there, so a backslash is kept as it is), so a `"` becomes `'` and a line break or other control
// character a space; a `#` inside the quotes, after the row's first column, starts no comment.
[[nodiscard]] std::string gnuplot_data_string(std::string_view text);

}  // namespace softplan::sweep
