// What every command shares on the built CLI: help text without CLI11's flag artefacts, the
// exit-code table once (top level), -q/-v, default folders under runs/, one video name, and
// validate's mesh summaries printed once.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "softplan/base/exit_codes.hpp"
#include "support/cli.hpp"

namespace softplan {
namespace {

namespace fs = std::filesystem;
using test_support::CommandResult;
using test_support::run_cli;
using test_support::run_shell;
using test_support::shell_quote;

const std::vector<std::string> kCommands{"validate", "render", "run",           "bench", "compare",
                                         "sweep",    "view",   "sweep collect", "export"};

std::string source(const std::string& relative) {
  return std::string(SOFTPLAN_SOURCE_DIR) + "/" + relative;
}

std::string cli() { return shell_quote(SOFTPLAN_CLI); }

// Only stdout (stderr dropped), and only stderr (stdout dropped), of `softplan ARGS` run in `dir`.
CommandResult stdout_of(const fs::path& dir, const std::string& args) {
  return run_shell("cd " + shell_quote(dir.string()) + " && " + cli() + " " + args +
                   " 2>/dev/null");
}
CommandResult stderr_of(const fs::path& dir, const std::string& args) {
  return run_shell("cd " + shell_quote(dir.string()) + " && " + cli() + " " + args +
                   " 2>&1 >/dev/null");
}

std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

class CliConventions : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("softplan_conventions_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    fs::create_directory_symlink(source("scenes"), dir_ / "scenes");
    // drop_high_pressure for 0.3 s: a free run of a fraction of a second, 10 frames.
    std::string scene = read_text(source("scenes/drop_high_pressure.yaml"));
    const std::size_t at = scene.find("max_time: 3.0");
    ASSERT_NE(at, std::string::npos);
    scene.replace(at, std::string("max_time: 3.0").size(), "max_time: 0.3");
    std::ofstream(dir_ / "short.yaml") << scene;
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path dir_;
};

TEST(CliHelp, NoFlagShowsTheValueItStores) {
  std::vector<std::string> all = kCommands;
  all.emplace_back("");
  for (const std::string& command : all) {
    const CommandResult r = run_cli(command + " --help");
    ASSERT_EQ(r.exit_code, 0) << command << "\n" << r.output;
    EXPECT_EQ(r.output.find("{false}"), std::string::npos) << command << "\n" << r.output;
    EXPECT_EQ(r.output.find("{true}"), std::string::npos) << command << "\n" << r.output;
  }
  EXPECT_NE(run_cli("run --help").output.find("  --no-hud  "), std::string::npos);
  EXPECT_NE(run_cli("sweep --help").output.find("  --no-plots  "), std::string::npos);
}

TEST(CliHelp, TheExitCodeTableIsTheTopLevelsAndEachCommandPointsToIt) {
  const CommandResult top = run_cli("--help");
  ASSERT_EQ(top.exit_code, 0);
  // Every code of exit_codes.hpp, once, as a row of the table.
  for (const ExitCode code : {ExitCode::kSuccess, ExitCode::kInternalError, ExitCode::kBadInput,
                              ExitCode::kNoSafePath, ExitCode::kReplanBudget, ExitCode::kUnstable,
                              ExitCode::kTimeBudget, ExitCode::kRoadmapBudget, ExitCode::kTunnelled,
                              ExitCode::kInterrupted, ExitCode::kTerminated}) {
    EXPECT_EQ(occurrences(top.output, "\n  " + std::to_string(to_int(code)) + "  "), 1u)
        << to_int(code) << "\n"
        << top.output;
  }
  for (const std::string& command : kCommands) {
    const CommandResult r = run_cli(command + " --help");
    EXPECT_EQ(r.output.find("Exit codes:\n"), std::string::npos) << command << "\n" << r.output;
    EXPECT_EQ(r.output.find("roadmap_budget"), std::string::npos) << command;
    EXPECT_EQ(occurrences(r.output, "Exit codes: see `softplan --help`."), 1u) << r.output;
  }
}

TEST_F(CliConventions, ValidatePrintsEachMeshSummaryOnce) {
  const CommandResult r = run_cli("validate " + shell_quote(source("scenes/bug_trap.yaml")) + " " +
                                  shell_quote(source("scenes/clutter_floor.yaml")));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // bug_trap's one mesh: its repairs ("1 solid, ... welded ...") are said once, on its line.
  EXPECT_EQ(occurrences(r.output, "1 solid, 0 two-sided sheets"), 1u) << r.output;
  EXPECT_EQ(occurrences(r.output, "bug_trap (") + occurrences(r.output, "bug_trap.stl:"), 1u)
      << r.output;
  std::istringstream lines(r.output);
  std::string line;
  std::vector<std::string> seen;
  while (std::getline(lines, line)) {
    if (line.find("triangles;") == std::string::npos) continue;
    for (const std::string& earlier : seen) EXPECT_NE(earlier, line) << r.output;
    seen.push_back(line);
    EXPECT_EQ(occurrences(r.output, line.substr(line.find(": ") + 2)), 1u) << r.output;
  }
  EXPECT_GE(seen.size(), 2u) << r.output;
}

TEST_F(CliConventions, QuietSilencesStdoutButNotErrorsAndVerboseTimesStages) {
  // A run with frames for render and view, a one-run sweep spec.
  ASSERT_EQ(stdout_of(dir_, "run short.yaml --frames -q --out r").output, "");
  ASSERT_TRUE(fs::exists(dir_ / "r" / "frames.bin"));
  std::ofstream(dir_ / "spec.yaml") << "softplan_sweep: 1\nscenes: [short.yaml]\n";
  const std::vector<std::string> good{"validate scenes/bug_trap.yaml",
                                      "run short.yaml --out r2",
                                      "compare short.yaml --backends native",
                                      "render r --out again",
                                      "view r",
                                      "export r --format vtk",
                                      "sweep spec.yaml -j 1 --no-plots",
                                      "bench --quick --section ratios --no-plots"};
  for (const std::string& args : good) {
    const CommandResult loud = stdout_of(dir_, args);
    ASSERT_EQ(loud.exit_code, 0) << args;
    EXPECT_NE(loud.output, "") << args;
    const CommandResult quiet = stdout_of(dir_, args + " -q");
    EXPECT_EQ(quiet.exit_code, 0) << args;
    if (args.rfind("sweep", 0) == 0) {
      // A sweep keeps its result table; its progress (stderr) is what -q leaves out.
      EXPECT_NE(quiet.output.find("1 of 1 runs finished"), std::string::npos) << quiet.output;
      // (fresh folders: a finished sweep has no runs left to show progress of)
      EXPECT_NE(stderr_of(dir_, args + " --out s1").output.find("1/1 done"), std::string::npos);
      EXPECT_EQ(stderr_of(dir_, args + " --out s2 --quiet").output, "") << args;
    } else {
      EXPECT_EQ(quiet.output, "") << args;
      EXPECT_EQ(stdout_of(dir_, args + " --quiet").output, "") << args;
    }
    const CommandResult verbose = stderr_of(dir_, args + " -v");
    EXPECT_EQ(verbose.exit_code, 0) << args;
    const std::string command = args.substr(0, args.find(' '));
    EXPECT_NE(verbose.output.find("softplan " + command + ": "), std::string::npos)
        << args << "\n"
        << verbose.output;
    EXPECT_NE(verbose.output.find(" s\n"), std::string::npos) << args << "\n" << verbose.output;
    // Both at once contradict each other: bad input.
    EXPECT_EQ(run_cli(args + " -q -v").exit_code, 2) << args;
  }
  // The errors still come, on stderr, with the exit code.
  const std::vector<std::string> bad{
      "validate none.yaml", "run none.yaml",   "compare none.yaml",       "render none",
      "view none",          "sweep none.yaml", "export none --format vtk"};
  for (const std::string& args : bad) {
    const CommandResult quiet = stderr_of(dir_, args + " -q");
    EXPECT_EQ(quiet.exit_code, 2) << args;
    EXPECT_NE(quiet.output.find("none"), std::string::npos) << args << "\n" << quiet.output;
  }
}

TEST_F(CliConventions, EveryDefaultFolderIsUnderRuns) {
  ASSERT_EQ(stdout_of(dir_, "run short.yaml -q").exit_code, 0);
  EXPECT_TRUE(fs::exists(dir_ / "runs" / "short" / "report.json"));
  ASSERT_EQ(stdout_of(dir_, "compare short.yaml --backends native -q").exit_code, 0);
  EXPECT_TRUE(fs::exists(dir_ / "runs" / "compare" / "short" / "compare.json"));
  EXPECT_TRUE(fs::exists(dir_ / "runs" / "compare" / "short" / "native" / "report.json"));
  std::ofstream(dir_ / "tiny.yaml") << "softplan_sweep: 1\nscenes: [short.yaml]\n";
  ASSERT_EQ(stdout_of(dir_, "sweep tiny.yaml -j 1 --no-plots -q").exit_code, 0);
  EXPECT_TRUE(fs::exists(dir_ / "runs" / "sweep" / "tiny" / "sweep.csv"));
  ASSERT_EQ(stdout_of(dir_, "bench --quick --section ratios --no-plots -q").exit_code, 0);
  EXPECT_TRUE(fs::exists(dir_ / "runs" / "bench" / "bench.csv"));
  for (const char* old : {"out", "sweeps"}) EXPECT_FALSE(fs::exists(dir_ / old)) << old;
}

TEST_F(CliConventions, RenderWritesRunMp4AndAcceptsAFolderWithAnEarlierVideoMp4) {
  ASSERT_EQ(stdout_of(dir_, "run short.yaml --frames --video -q --out r").exit_code, 0);
  EXPECT_TRUE(fs::exists(dir_ / "r" / "run.mp4"));
  const CommandResult render = run_cli("render " + shell_quote((dir_ / "r").string()) + " --video");
  ASSERT_EQ(render.exit_code, 0) << render.output;
  const fs::path frames = dir_ / "r" / "frames";
  ASSERT_TRUE(fs::exists(frames / "run.mp4")) << render.output;
  EXPECT_FALSE(fs::exists(frames / "video.mp4"));
  EXPECT_NE(render.output.find("run.mp4"), std::string::npos) << render.output;

  // What the previous version left: frames/video.mp4, listed in the folder's manifest.
  fs::rename(frames / "run.mp4", frames / "video.mp4");
  std::string manifest = read_text(frames / ".softplan-outputs");
  const std::size_t at = manifest.find("\nrun.mp4\n");
  ASSERT_NE(at, std::string::npos) << manifest;
  manifest.replace(at, std::string("\nrun.mp4\n").size(), "\nvideo.mp4\n");
  std::ofstream(frames / ".softplan-outputs") << manifest;
  const CommandResult again = run_cli("render " + shell_quote((dir_ / "r").string()) + " --video");
  EXPECT_EQ(again.exit_code, 0) << again.output;
  EXPECT_TRUE(fs::exists(frames / "run.mp4")) << again.output;
  // And a run into that folder accepts it too (its earlier files go to previous/).
  const CommandResult rerun = stdout_of(dir_, "run short.yaml --frames -q --out r");
  EXPECT_EQ(rerun.exit_code, 0);
  EXPECT_TRUE(fs::exists(dir_ / "r" / "frames.bin"));
}

}  // namespace
}  // namespace softplan
