// `softplan sweep` end to end on the built CLI: a local sweep's folder and tables, resuming (a
// finished sweep runs nothing; failed, killed or interrupted runs are retried), a run past its
// kill deadline recorded without stopping the sweep, SIGTERM, `sweep collect` on a partial sweep,
// and located errors for a bad spec.

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>

#include "support/cli.hpp"

namespace softplan {
namespace {

using test_support::run_cli;
using test_support::shell_quote;

const std::string kScenes = std::string(SOFTPLAN_SOURCE_DIR) + "/scenes/";

std::filesystem::path scratch(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("softplan-sweep-cli-" + std::to_string(getpid())) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::string write_spec(const std::filesystem::path& dir, const std::string& body) {
  const std::filesystem::path spec = dir / "spec.yaml";
  std::ofstream(spec) << "softplan_sweep: 1\nname: t\n" << body;
  return spec.string();
}

nlohmann::json read_json(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  return nlohmann::json::parse(text.str(), nullptr, false);
}

std::vector<std::string> csv_lines(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// Each run's status.json under DIR/runs, by run id.
std::map<std::string, nlohmann::json> statuses(const std::filesystem::path& dir) {
  std::map<std::string, nlohmann::json> out;
  for (const auto& entry : std::filesystem::directory_iterator(dir / "runs"))
    out[entry.path().filename().string()] = read_json(entry.path() / "status.json");
  return out;
}

// Two fast scenes (a planning scene whose roadmap never connects, a short drop) x two values of
// a scene key x two seeds.
const std::string kFastSweep = "scenes: [" + kScenes + "no_path.yaml, " + kScenes +
                               "drop_low_pressure.yaml]\noverrides:\n  simulation.max_time: "
                               "[0.05, 0.1]\nseeds: [1, 2]\n";

TEST(SweepCli, LocalSweepWritesEveryRunAndTheTables) {
  const std::filesystem::path dir = scratch("local");
  const std::string spec = write_spec(dir, kFastSweep);
  const auto r = run_cli("sweep " + shell_quote(spec) + " --out " +
                         shell_quote((dir / "out").string()) + " -j 2 --no-plots");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("8 of 8 runs finished"), std::string::npos) << r.output;
  const std::vector<std::string> rows = csv_lines(dir / "out" / "sweep.csv");
  ASSERT_EQ(rows.size(), 9U);
  for (std::size_t i = 1; i < rows.size(); ++i)
    EXPECT_NE(rows[i].find(",finished,1,"), std::string::npos) << rows[i];
  EXPECT_NE(rows[1].find(",roadmap_budget,"), std::string::npos) << "no_path's outcome is data";
  EXPECT_EQ(csv_lines(dir / "out" / "summary.csv").size(), 5U);  // 2 scenes x 2 values + header
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "ompl" / "no_path.log"));
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "ompl" / "drop_low_pressure.log"));
  for (const auto& [id, status] : statuses(dir / "out")) {
    EXPECT_TRUE(std::filesystem::exists(dir / "out" / "runs" / id / "report.json")) << id;
    EXPECT_TRUE(std::filesystem::exists(dir / "out" / "runs" / id / "inputs.json")) << id;
  }
  // The run's report is the one `softplan run` writes for the scene with that key set.
  const nlohmann::json inputs =
      read_json(dir / "out" / "runs" / statuses(dir / "out").begin()->first / "inputs.json");
  EXPECT_TRUE(inputs.at("overrides").contains("simulation.max_time")) << inputs.dump();
}

TEST(SweepCli, ResumingRunsOnlyWhatIsNotFinished) {
  const std::filesystem::path dir = scratch("resume");
  const std::string spec = write_spec(dir, kFastSweep);
  const std::string args = "sweep " + shell_quote(spec) + " --out " +
                           shell_quote((dir / "out").string()) + " -j 2 --no-plots";
  ASSERT_EQ(run_cli(args).exit_code, 0);
  const auto again = run_cli(args);
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("8 of 8 runs were already finished"), std::string::npos)
      << again.output;
  for (const auto& [id, status] : statuses(dir / "out"))
    EXPECT_EQ(status.at("attempts"), 1) << id << " ran again";
  // A run recorded as crashed is run again, once, and only it.
  const std::string crashed = statuses(dir / "out").begin()->first;
  const std::filesystem::path status_file = dir / "out" / "runs" / crashed / "status.json";
  nlohmann::json edited = read_json(status_file);
  edited["state"] = "crashed";
  std::ofstream(status_file) << edited.dump();
  ASSERT_EQ(run_cli(args).exit_code, 0);
  for (const auto& [id, status] : statuses(dir / "out")) {
    EXPECT_EQ(status.at("state"), "finished") << id;
    EXPECT_EQ(status.at("attempts"), id == crashed ? 2 : 1) << id;
  }
  // The first attempt's outputs were moved aside, not deleted.
  for (const char* file : {"report.json", "log.txt", "status.json", "inputs.json"})
    EXPECT_TRUE(std::filesystem::exists(dir / "out" / "runs" / crashed / "previous" / file))
        << file;
}

// A drop of 1000 s of simulated time (about 30 s of wall time here, far more under the
// sanitizers) is killed at 2 s; the 0.01 s drop beside it takes milliseconds.
const std::string kLongAndShort = "scenes: [" + kScenes +
                                  "drop_low_pressure.yaml]\noverrides:\n  simulation.max_time: "
                                  "[1000, 0.01]\n";

TEST(SweepCli, ARunPastItsKillDeadlineIsRecordedAndRetried) {
  const std::filesystem::path dir = scratch("kill");
  const std::string spec = write_spec(dir, kLongAndShort + "limits: {kill_after_seconds: 2}\n");
  const std::string args = "sweep " + shell_quote(spec) + " --out " +
                           shell_quote((dir / "out").string()) + " -j 1 --no-plots";
  const auto r = run_cli(args);
  EXPECT_EQ(r.exit_code, 1) << "a killed run fails the sweep's exit status\n" << r.output;
  EXPECT_NE(r.output.find("1 of 2 runs finished"), std::string::npos) << r.output;
  const std::vector<std::string> rows = csv_lines(dir / "out" / "sweep.csv");
  ASSERT_EQ(rows.size(), 3U);
  EXPECT_NE(rows[1].find(",killed,1,"), std::string::npos) << rows[1];
  EXPECT_NE(rows[2].find(",finished,1,"), std::string::npos) << "the sweep went on\n" << rows[2];
  EXPECT_EQ(run_cli(args).exit_code, 1);
  EXPECT_NE(csv_lines(dir / "out" / "sweep.csv")[1].find(",killed,2,"), std::string::npos)
      << "retried once more";
  EXPECT_NE(csv_lines(dir / "out" / "sweep.csv")[2].find(",finished,1,"), std::string::npos);
}

TEST(SweepCli, SigtermEndsTheSweepWithItsRunsRecorded) {
  const std::filesystem::path dir = scratch("term");
  const std::string spec = write_spec(dir, kLongAndShort);
  const std::filesystem::path out = dir / "out";
  // SIGTERM once the first (long) run has its log, i.e. is running.
  const std::string command =
      shell_quote(SOFTPLAN_CLI) + " sweep " + shell_quote(spec) + " --out " +
      shell_quote(out.string()) + " -j 1 --no-plots > " + shell_quote((dir / "log").string()) +
      " 2>&1 & pid=$!; for i in $(seq 600); do ls " + shell_quote(out.string()) +
      "/runs/*/log.txt >/dev/null 2>&1 && "
      "break; sleep 0.05; done; sleep 0.3; kill -TERM $pid; wait $pid; "
      "echo $?";
  FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  char text[64] = {};
  ASSERT_NE(std::fgets(text, sizeof text, pipe), nullptr);
  pclose(pipe);
  EXPECT_EQ(std::atoi(text), 130);
  const std::vector<std::string> rows = csv_lines(out / "sweep.csv");
  ASSERT_EQ(rows.size(), 3U);
  EXPECT_NE(rows[1].find(",interrupted,1,"), std::string::npos) << rows[1];
  EXPECT_NE(rows[2].find(",pending,0,"), std::string::npos) << "nothing starts after SIGTERM\n"
                                                            << rows[2];
  EXPECT_TRUE(std::filesystem::exists(out / "runs" / statuses(out).begin()->first / "report.json"))
      << "the interrupted run still wrote a complete report";
}

TEST(SweepCli, AnEditedSceneIsNotRunUnderItsOldId) {
  const std::filesystem::path dir = scratch("edited");
  std::filesystem::copy_file(kScenes + "no_path.yaml", dir / "scene.yaml");
  const std::string spec = write_spec(dir, "scenes: [scene.yaml]\nseeds: [1]\n");
  const std::filesystem::path out = dir / "out";
  ASSERT_EQ(run_cli("sweep " + shell_quote(spec) + " --out " + shell_quote(out.string()) +
                    " --no-plots -q")
                .exit_code,
            0);
  // The plan in sweep.json still names the old bytes; a task of it must refuse the new ones.
  std::ofstream(dir / "scene.yaml", std::ios::app) << "# edited\n";
  const auto task = run_cli("sweep " + shell_quote(spec) + " --out " + shell_quote(out.string()) +
                            " --array-task 0 --chunk 1");
  EXPECT_EQ(task.exit_code, 2) << task.output;
  EXPECT_NE(task.output.find("changed since the sweep was submitted"), std::string::npos)
      << task.output;
  // Run again locally, the edited scene is a new run in a folder of its own.
  ASSERT_EQ(run_cli("sweep " + shell_quote(spec) + " --out " + shell_quote(out.string()) +
                    " --no-plots -q")
                .exit_code,
            0);
  EXPECT_EQ(statuses(out).size(), 2U);
}

TEST(SweepCli, AFolderThatIsNotASweepsIsLeftAlone) {
  const std::filesystem::path dir = scratch("stranger");
  std::filesystem::create_directories(dir / "out");
  std::ofstream(dir / "out" / "summary.md") << "my notes\n";
  const std::string spec = write_spec(dir, kFastSweep);
  const auto r = run_cli("sweep " + shell_quote(spec) + " --out " +
                         shell_quote((dir / "out").string()) + " -q");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("is not a sweep's folder"), std::string::npos) << r.output;
  std::ifstream in(dir / "out" / "summary.md");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "my notes");
}

TEST(SweepCli, AwkwardFolderNamesStillGetPlots) {
  const std::filesystem::path dir = scratch("it's here");
  const std::string spec = write_spec(dir, "scenes: [" + kScenes + "no_path.yaml]\n");
  const auto r = run_cli("sweep " + shell_quote(spec) + " --out " +
                         shell_quote((dir / "o'ut").string()) + " -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  if (std::system("command -v gnuplot >/dev/null 2>&1") == 0) {
    EXPECT_TRUE(std::filesystem::exists(dir / "o'ut" / "plots" / "success_rate.png")) << r.output;
  }
}

TEST(SweepCli, CollectSaysWhatIsMissing) {
  const std::filesystem::path dir = scratch("collect");
  const std::string spec = write_spec(dir, kFastSweep);
  const std::filesystem::path out = dir / "out";
  ASSERT_EQ(run_cli("sweep " + shell_quote(spec) + " --out " + shell_quote(out.string()) +
                    " --no-plots -q")
                .exit_code,
            0);
  std::filesystem::remove_all(out / "runs" / statuses(out).begin()->first);
  const auto r = run_cli("sweep collect " + shell_quote(out.string()) + " --no-plots");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("7 of 8 runs finished; 1 not run yet"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("missing:"), std::string::npos) << r.output;
  const auto nothing = run_cli("sweep collect " + shell_quote((dir / "nowhere").string()));
  EXPECT_EQ(nothing.exit_code, 2) << nothing.output;
  EXPECT_NE(nothing.output.find("sweep.json"), std::string::npos) << nothing.output;
}

TEST(SweepCli, BadSpecsAreLocatedErrors) {
  const std::filesystem::path dir = scratch("bad");
  const std::string spec =
      write_spec(dir, "scenes: [" + kScenes + "narrow_gap.yaml]\nplanners: [prm, rtt]\n");
  const auto r =
      run_cli("sweep " + shell_quote(spec) + " --out " + shell_quote((dir / "out").string()));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("spec.yaml:4:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("unknown planner `rtt`"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "out")) << "nothing is written for a bad spec";
  const auto flags = run_cli("sweep " + shell_quote(spec) + " --dry-run");
  EXPECT_EQ(flags.exit_code, 2);
  EXPECT_NE(flags.output.find("--dry-run needs --slurm"), std::string::npos) << flags.output;
  const auto time = run_cli("sweep " + shell_quote(spec) + " --slurm --time soon");
  EXPECT_EQ(time.exit_code, 2);
  EXPECT_NE(time.output.find("Slurm time limit"), std::string::npos) << time.output;
}

// A tiny planning scene whose run ends (time_budget, exit 6: a result) in milliseconds.
const std::string kTinyScene =
    std::string(SOFTPLAN_SOURCE_DIR) + "/tests/reliability/cases/time_runs_out.yaml";

// A run whose status says finished but whose report.json is torn, not a report or holds NaN
// text is not finished: the next invocation says so and runs it again (before, it was skipped as
// finished while the summary said "run the sweep again to retry").
TEST(SweepCli, AFinishedRunWithACorruptReportIsRunAgainAndSaysSo) {
  const std::filesystem::path dir = scratch("corrupt-report");
  const std::string spec = write_spec(dir, "scenes: [" + kTinyScene + "]\nseeds: [1, 2]\n");
  const std::filesystem::path out = dir / "out";
  const std::string args =
      "sweep " + shell_quote(spec) + " --out " + shell_quote(out.string()) + " -j 2 --no-plots";
  ASSERT_EQ(run_cli(args).exit_code, 0);
  const std::string id = statuses(out).begin()->first;
  const std::filesystem::path report = out / "runs" / id / "report.json";
  std::stringstream sound;
  sound << std::ifstream(report).rdbuf();
  int attempts = 1;
  for (const std::string& broken :
       {sound.str().substr(0, sound.str().size() / 3), std::string("{}"),
        std::string("{\"outcome\": \"time_budget\", \"wall_seconds\": NaN}")}) {
    std::ofstream(report, std::ios::trunc) << broken;
    const auto collected = run_cli("sweep collect " + shell_quote(out.string()) + " --no-plots");
    EXPECT_NE(collected.output.find("1 of 2 runs finished; 1 failed"), std::string::npos)
        << collected.output;
    const auto again = run_cli(args);
    ASSERT_EQ(again.exit_code, 0) << again.output;
    EXPECT_NE(again.output.find("runs/" + id + " finished, but its report.json"), std::string::npos)
        << again.output;
    EXPECT_NE(again.output.find(": running it again"), std::string::npos) << again.output;
    EXPECT_NE(again.output.find("1 of 2 runs were already finished"), std::string::npos)
        << again.output;
    EXPECT_NE(again.output.find("2 of 2 runs finished"), std::string::npos) << again.output;
    ++attempts;
    for (const auto& [run, status] : statuses(out)) {
      EXPECT_EQ(status.at("state"), "finished") << run;
      EXPECT_EQ(status.at("attempts"), run == id ? attempts : 1) << run;
    }
    EXPECT_TRUE(read_json(report).is_object()) << "a sound report again";
  }
}

// Count the cell separators of a Markdown row: pipes a backslash does not escape.
int unescaped_pipes(const std::string& row) {
  int pipes = 0;
  for (std::size_t i = 0; i < row.size(); ++i) {
    if (row[i] == '\\') {
      ++i;
    } else if (row[i] == '|') {
      ++pipes;
    }
  }
  return pipes;
}

// Scene names (here set by an override of `name`, so also an axis value) with a pipe, quotes, a
// hash and a line break keep summary.md's rows and plots/summary.dat's columns whole.
TEST(SweepCli, AwkwardNamesKeepTheTablesWhole) {
  const std::filesystem::path dir = scratch("awkward");
  const std::string spec =
      write_spec(dir, "scenes: [" + kTinyScene +
                          "]\noverrides:\n  name: [\"a|b \\\"c\\\" #d\", \"e\\nf\\\\|g\"]\n");
  const std::filesystem::path out = dir / "out";
  const auto r =
      run_cli("sweep " + shell_quote(spec) + " --out " + shell_quote(out.string()) + " -j 2 -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::vector<std::string> markdown = csv_lines(out / "summary.md");
  ASSERT_EQ(markdown.size(), 4U);  // header, rule, one row per name
  for (const std::string& row : markdown) EXPECT_EQ(unescaped_pipes(row), 9) << row;
  EXPECT_EQ(markdown[2].rfind("| a\\|b \"c\" #d | ", 0), 0U) << markdown[2];
  EXPECT_EQ(markdown[3].rfind("| e f\\\\\\|g | ", 0), 0U) << markdown[3];
  const std::vector<std::string> data = csv_lines(out / "plots" / "summary.dat");
  ASSERT_EQ(data.size(), 3U);  // the comment and one row per configuration
  for (std::size_t i = 1; i < data.size(); ++i) {
    const std::string& row = data[i];
    EXPECT_EQ(std::count(row.begin(), row.end(), '"'), 2) << row;
    // After the quoted label: the six numbers.
    std::istringstream numbers(row.substr(row.rfind('"') + 1));
    int count = 0;
    for (std::string word; numbers >> word; ++count)
      EXPECT_NE(word.find_first_of("0123456789N"), std::string::npos) << row;
    EXPECT_EQ(count, 6) << row;
  }
  EXPECT_EQ(csv_lines(out / "summary.csv").size(), 4U) << "the quoted line break adds a line";
}

TEST(SweepCli, SlurmDryRunPrintsAnArrayScript) {
  const std::filesystem::path dir = scratch("dry");
  const std::string spec = write_spec(dir, kFastSweep);
  const auto r = run_cli("sweep " + shell_quote(spec) +
                         " --slurm --chunk 3 --partition batch "
                         "--time 0:30:00 --dry-run --out " +
                         shell_quote((dir / "out").string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("#SBATCH --array=0-2\n"), std::string::npos) << r.output;  // 8 runs / 3
  EXPECT_NE(r.output.find("#SBATCH --partition=batch\n"), std::string::npos);
  EXPECT_NE(r.output.find("#SBATCH --time=0:30:00\n"), std::string::npos);
  EXPECT_NE(r.output.find("--array-task \"$SLURM_ARRAY_TASK_ID\" --chunk 3"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir / "out")) << "a dry run writes nothing";
}

}  // namespace
}  // namespace softplan
