// The statistics, tables and OMPL logs of a sweep (statistics.hpp, sweep_results.hpp,
// ompl_log.hpp), on run folders written by the test.

#include "sweep/sweep_results.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "sweep/ompl_log.hpp"
#include "sweep/statistics.hpp"

namespace softplan::sweep {
namespace {

// Wilson 95 % intervals as R's prop.test(correct = FALSE) / statsmodels' proportion_confint
// (method = "wilson") give them, to 4 decimals.
TEST(Statistics, WilsonIntervalMatchesReferenceValues) {
  struct Case {
    int s, n;
    double low, high;
  };
  for (const Case c :
       {Case{5, 5, 0.5655, 1.0}, Case{0, 10, 0.0, 0.2775}, Case{8, 10, 0.4902, 0.9433},
        Case{1, 2, 0.0945, 0.9055}, Case{50, 100, 0.4038, 0.5962}}) {
    const Interval i = wilson_interval(c.s, c.n);
    EXPECT_NEAR(i.low, c.low, 5e-5) << c.s << "/" << c.n;
    EXPECT_NEAR(i.high, c.high, 5e-5) << c.s << "/" << c.n;
  }
  const Interval none = wilson_interval(0, 0);
  EXPECT_EQ(none.low, 0.0);
  EXPECT_EQ(none.high, 1.0);
}

// numpy.quantile's default (linear, type 7) on the same data.
TEST(Statistics, QuantilesInterpolateLikeType7) {
  const std::vector<double> v{4.0, 1.0, 3.0, 2.0};
  EXPECT_DOUBLE_EQ(quantile(v, 0.25), 1.75);
  EXPECT_DOUBLE_EQ(quantile(v, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(quantile(v, 0.75), 3.25);
  EXPECT_DOUBLE_EQ(quantile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(quantile(v, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(quantile({7.0}, 0.9), 7.0);
  EXPECT_TRUE(std::isnan(quantile({}, 0.5)));
  const Quartiles q = quartiles({1, 2, 3, 4, 5, 6, 7, 8, 9, 10});
  EXPECT_DOUBLE_EQ(q.median, 5.5);
  EXPECT_DOUBLE_EQ(q.q1, 3.25);
  EXPECT_DOUBLE_EQ(q.q3, 7.75);
  EXPECT_EQ(q.count, 10);
}

TEST(SweepTables, CsvFieldsAreQuotedOnlyWhenNeeded) {
  EXPECT_EQ(csv_field("prm"), "prm");
  EXPECT_EQ(csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csv_field("two\nlines"), "\"two\nlines\"");
}

// A plan of two configurations x three seeds on one scene, with folders written by hand.
class SweepFolder : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("softplan-sweep-results-" + std::to_string(getpid()));
    std::filesystem::remove_all(dir_);
    plan_.name = "t";
    plan_.axis_keys = {"planner"};
    plan_.has_seeds = true;
    for (const char* planner : {"prm", "rrt"}) {
      for (unsigned seed = 1; seed <= 3; ++seed) {
        PlannedRun run;
        run.index = plan_.runs.size();
        run.id = std::string(planner) + "-" + std::to_string(seed);
        run.scene = "../gap.yaml";
        run.scene_name = "gap";
        run.configuration = planner;
        run.axis_values = {{"planner", planner}};
        run.seed = seed;
        plan_.runs.push_back(run);
      }
    }
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  void write_run(std::size_t index, RunState state, bool success, double wall, int replans) {
    const std::filesystem::path folder = run_folder(dir_.string(), plan_.runs[index]);
    std::filesystem::create_directories(folder);
    RunStatus status;
    status.state = state;
    status.exit_code = success ? 0 : 3;
    status.attempts = 1;
    status.wall_seconds = wall + 0.01;
    std::ofstream(folder / kRunStatusFileName) << run_status_json(status);
    if (state != RunState::kFinished) return;
    std::ofstream(folder / "report.json")
        << "{\"schema_version\": 5, \"exit_code\": " << (success ? 0 : 3)
        << ", \"steps\": 100, \"outcome\": \"" << (success ? "success" : "no_safe_path")
        << "\", \"success\": " << (success ? "true" : "false") << ", \"wall_seconds\": " << wall
        << ", \"simulated_seconds\": 2.5, \"replans\": " << replans
        << ", \"max_spring_strain\": 0.1, \"message\": \"a, b\", \"seed\": "
        << *plan_.runs[index].seed << ", \"scene\": \"/abs/gap.yaml\", \"scene_name\": \"gap\", "
        << "\"roadmap\": {\"milestones\": 40, \"plan_seconds\": 0.5}, \"path\": [1, 2]}";
  }

  std::filesystem::path dir_;
  SweepPlan plan_;
};

TEST_F(SweepFolder, PartialSweepIsCollectedAndSummarised) {
  write_run(0, RunState::kFinished, true, 1.0, 0);
  write_run(1, RunState::kFinished, true, 2.0, 1);
  write_run(2, RunState::kFinished, false, 4.0, 5);
  write_run(3, RunState::kFinished, true, 0.5, 0);
  write_run(4, RunState::kCrashed, false, 0.0, 0);
  // run 5: never started
  const SweepResults results = collect_results(plan_, dir_.string());
  EXPECT_EQ(results.finished, 4U);
  EXPECT_EQ(results.unfinished, 1U);
  EXPECT_EQ(results.pending, 1U);
  const std::vector<ConfigurationSummary> rows = summarize(results);
  ASSERT_EQ(rows.size(), 2U);
  EXPECT_EQ(rows[0].configuration, "prm");
  EXPECT_EQ(rows[0].finished, 3);
  EXPECT_EQ(rows[0].successes, 2);
  EXPECT_NEAR(rows[0].success_95.low, wilson_interval(2, 3).low, 1e-12);
  EXPECT_DOUBLE_EQ(rows[0].wall_seconds.median, 2.0);
  EXPECT_DOUBLE_EQ(rows[0].wall_seconds.q1, 1.5);
  EXPECT_DOUBLE_EQ(rows[0].replans.q3, 3.0);
  EXPECT_EQ(rows[1].planned, 3);
  EXPECT_EQ(rows[1].finished, 1);

  const std::string csv = sweep_csv(plan_, results);
  std::istringstream lines(csv);
  std::string header;
  std::getline(lines, header);
  EXPECT_EQ(header.rfind("run_id,index,scene,scene_name,configuration,axis.planner,sweep_seed,"
                         "run_state,run_attempts,run_exit_code,run_wall_seconds,",
                         0),
            0U)
      << header;
  EXPECT_NE(header.find("roadmap.milestones"), std::string::npos);
  EXPECT_EQ(header.find(",path"), std::string::npos) << "arrays are not columns";
  EXPECT_EQ(header.find(",scene,", 30), std::string::npos)
      << "the report's own scene path is left out";
  EXPECT_EQ(header.find(",scene_name,", 30), std::string::npos) << "one scene_name column";
  std::string row;
  int rows_seen = 0;
  while (std::getline(lines, row)) ++rows_seen;
  EXPECT_EQ(rows_seen, 6) << "one row per planned run, also unfinished ones";
  EXPECT_NE(csv.find("\"a, b\""), std::string::npos);
  EXPECT_NE(csv.find(",crashed,"), std::string::npos);
  EXPECT_NE(csv.find(",pending,"), std::string::npos);
  EXPECT_NE(summary_markdown(rows).find("2/3 = 67 %"), std::string::npos) << summary_markdown(rows);
}

// A run recorded as finished whose report.json is not a sound report (torn by a full disk, edited,
// replaced) is not finished: the tables say so and the next `softplan sweep` runs it again
// (report_problem). NaN and Infinity are not JSON; 1e999 is JSON that nlohmann reads as inf.
TEST_F(SweepFolder, AFinishedRunWithoutASoundReportIsNotFinished) {
  write_run(0, RunState::kFinished, true, 1.0, 0);
  const std::filesystem::path folder = run_folder(dir_.string(), plan_.runs[0]);
  std::stringstream good;
  good << std::ifstream(folder / "report.json").rdbuf();
  const std::string sound = good.str();
  EXPECT_EQ(report_problem(folder.string()), "");
  const auto replaced = [&](const std::string& from, const std::string& to) {
    std::string text = sound;
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return text.replace(at, from.size(), to);
  };
  const std::vector<std::pair<std::string, std::string>> broken = {
      {"truncated", sound.substr(0, sound.size() / 2)},
      {"empty", ""},
      {"not JSON", "the run ended\n"},
      {"an array", "[1, 2, 3]"},
      {"no fields", "{}"},
      {"no exit code", replaced("\"exit_code\": 0, ", "")},
      {"unknown outcome", replaced("\"success\"", "\"victory\"")},
      {"success as text", replaced("\"success\": true", "\"success\": \"true\"")},
      {"NaN text", replaced("\"wall_seconds\": 1", "\"wall_seconds\": NaN")},
      {"Infinity text", replaced("\"simulated_seconds\": 2.5", "\"simulated_seconds\": Infinity")},
      {"NaN as a string", replaced("\"wall_seconds\": 1", "\"wall_seconds\": \"NaN\"")},
      {"a number past double",
       replaced("\"max_spring_strain\": 0.1", "\"max_spring_strain\": 1e999")},
      {"nested inf", replaced("\"plan_seconds\": 0.5", "\"plan_seconds\": -1e400")},
  };
  for (const auto& [what, text] : broken) {
    std::ofstream(folder / "report.json", std::ios::trunc) << text;
    EXPECT_NE(report_problem(folder.string()), "") << what;
    const SweepResults results = collect_results(plan_, dir_.string());
    EXPECT_EQ(results.finished, 0U) << what;
    EXPECT_EQ(results.unfinished, 1U) << what;
    const RunRecord& record = results.records[0];
    EXPECT_EQ(record.status.state, RunState::kFailed) << what;
    EXPECT_EQ(record.status.detail.rfind("report.json ", 0), 0U)
        << what << ": " << record.status.detail;
    EXPECT_TRUE(record.fields.empty()) << what;
    const std::string csv = sweep_csv(plan_, results);
    EXPECT_EQ(csv.find("nan"), std::string::npos) << what;
    EXPECT_EQ(csv.find("inf"), std::string::npos) << what;
  }
  std::filesystem::remove(folder / "report.json");
  EXPECT_EQ(report_problem(folder.string()), "is missing or unreadable");
}

// Counts the cell separators of a Markdown table row: pipes not escaped by a backslash.
int unescaped_pipes(const std::string& row) {
  int pipes = 0;
  for (std::size_t i = 0; i < row.size(); ++i) {
    if (row[i] == '\\') {
      ++i;  // the escaped character
    } else if (row[i] == '|') {
      ++pipes;
    }
  }
  return pipes;
}

// RFC 4180 records: fields split at commas outside quotes, "" a quote, line breaks in quotes kept.
std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> records(1);
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      records.back().push_back(field);
      field.clear();
    } else if (c == '\n') {
      records.back().push_back(field);
      field.clear();
      records.emplace_back();
    } else {
      field += c;
    }
  }
  if (records.back().empty()) records.pop_back();
  return records;
}

// Names land in cells: a scene's `name`, an axis value (any YAML text), a report's strings.
const std::string kAwkward = "a|b \"c\" #d,e\nf\\|g\r";

TEST_F(SweepFolder, AwkwardNamesKeepEveryTableWhole) {
  for (PlannedRun& run : plan_.runs) {
    run.scene_name = kAwkward;
    run.configuration = run.configuration + " / " + kAwkward;
    run.axis_values = {{"planner", kAwkward}};
  }
  write_run(0, RunState::kFinished, true, 1.0, 0);
  write_run(3, RunState::kFinished, true, 2.0, 0);
  const SweepResults results = collect_results(plan_, dir_.string());

  const std::string markdown = summary_markdown(summarize(results));
  std::istringstream lines(markdown);
  std::vector<std::string> rows;
  for (std::string line; std::getline(lines, line);) rows.push_back(line);
  ASSERT_EQ(rows.size(), 4U) << markdown;  // header, rule, two configurations
  for (const std::string& row : rows) EXPECT_EQ(unescaped_pipes(row), 9) << row;
  EXPECT_NE(rows[2].find("| a\\|b \"c\" #d,e f\\\\\\|g  |"), std::string::npos) << rows[2];

  const std::vector<std::vector<std::string>> csv = parse_csv(sweep_csv(plan_, results));
  ASSERT_EQ(csv.size(), 7U);
  for (const std::vector<std::string>& record : csv) EXPECT_EQ(record.size(), csv[0].size());
  EXPECT_EQ(csv[1][3], kAwkward) << "scene_name, exactly";
  EXPECT_EQ(csv[1][5], kAwkward) << "axis.planner, exactly";

  const std::vector<std::vector<std::string>> summary = parse_csv(summary_csv(summarize(results)));
  ASSERT_EQ(summary.size(), 3U);
  for (const std::vector<std::string>& record : summary)
    EXPECT_EQ(record.size(), summary[0].size());
  EXPECT_EQ(summary[1][0], kAwkward);
}

// gnuplot's data reader ends a "..." column at the next quote, escaped or not (checked with
// gnuplot 5.4: `0 "a\"b c" 5` loses its row), and a line break ends the row.
TEST(SweepTables, GnuplotDataStringsAreOneColumn) {
  const std::string label = gnuplot_data_string(kAwkward);
  EXPECT_EQ(label, "\"a|b 'c' #d,e f\\|g \"");
  EXPECT_EQ(std::count(label.begin(), label.end(), '"'), 2);
  EXPECT_EQ(label.find_first_of("\n\r"), std::string::npos);
  EXPECT_EQ(gnuplot_data_string(""), "\"\"");
}

TEST(SweepTables, MarkdownCellsEscapeWhatWouldEndThem) {
  EXPECT_EQ(markdown_cell("prm"), "prm");
  EXPECT_EQ(markdown_cell("a|b"), "a\\|b");
  EXPECT_EQ(markdown_cell("a\\"), "a\\\\");
  EXPECT_EQ(markdown_cell("two\nlines\r\n"), "two lines  ");
  EXPECT_EQ(markdown_cell(std::string("nul\0tab\t", 8)), "nul tab ");
}

TEST_F(SweepFolder, AScenesNameCannotPutItsLogOutsideTheFolder) {
  for (PlannedRun& run : plan_.runs) run.scene_name = "../../up/there";
  write_run(0, RunState::kFinished, true, 1.0, 0);
  const std::vector<OmplLog> logs =
      ompl_benchmark_logs(plan_, collect_results(plan_, dir_.string()), OmplLogHeader{});
  ASSERT_EQ(logs.size(), 1U);
  EXPECT_EQ(logs[0].file_name, "______up_there.log");
  EXPECT_EQ(logs[0].experiment, "../../up/there") << "the experiment keeps its name";
}

TEST_F(SweepFolder, OmplLogHasTheLayoutTheStatisticsScriptReads) {
  write_run(0, RunState::kFinished, true, 1.0, 0);
  write_run(1, RunState::kFinished, false, 2.0, 1);
  write_run(3, RunState::kKilled, false, 0.0, 0);
  const SweepResults results = collect_results(plan_, dir_.string());
  const std::vector<OmplLog> logs =
      ompl_benchmark_logs(plan_, results, OmplLogHeader{"my host", "2026-01-02T03:04:05", "", 9.5});
  ASSERT_EQ(logs.size(), 1U);
  EXPECT_EQ(logs[0].file_name, "gap.log");
  std::istringstream in(logs[0].text);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  ASSERT_GT(lines.size(), 20U);
  EXPECT_EQ(lines[0].rfind("softplan version ", 0), 0U);
  EXPECT_EQ(lines[1], "Experiment gap");
  EXPECT_EQ(lines[2], "Running on my_host");
  EXPECT_EQ(lines[3], "Starting at 2026-01-02T03:04:05");
  const auto at = [&](const std::string& text) {
    return std::find(lines.begin(), lines.end(), text) - lines.begin();
  };
  EXPECT_LT(at("2 planners"), static_cast<long>(lines.size()));
  EXPECT_LT(at("1 enum type"), at("2 planners"));
  const long prm = at("prm");
  ASSERT_LT(prm, static_cast<long>(lines.size()));
  EXPECT_EQ(lines[prm + 1], "1 common properties");
  EXPECT_EQ(lines[prm + 2], "planner = prm");
  EXPECT_EQ(lines[prm + 3], "16 properties for each run");
  EXPECT_EQ(lines[prm + 4], "time REAL");
  EXPECT_EQ(lines[prm + 20], "2 runs");
  const std::string& first = lines[prm + 21];
  EXPECT_EQ(first.rfind("1; 1; 1; 1; 2.5; 0; ", 0), 0U) << first;  // time, solved, success, seed
  EXPECT_EQ(first.substr(first.size() - 2), "; ");
  EXPECT_EQ(lines[prm + 23], ".");
  // The killed rrt run is an entry that did not solve, its outcome the state's enum value.
  const std::vector<std::string> outcomes = ompl_outcome_names();
  const long killed = std::find(outcomes.begin(), outcomes.end(), "killed") - outcomes.begin();
  const long rrt = at("rrt");
  EXPECT_EQ(lines[rrt + 20], "1 runs");
  EXPECT_NE(lines[rrt + 21].find("; 0; " + std::to_string(killed) + "; "), std::string::npos)
      << lines[rrt + 21];
}

}  // namespace
}  // namespace softplan::sweep
