// `softplan bench [--quick] [--out DIR]`: whole-run performance figures (docs/performance.md).
// The measuring lives in the bench harness (bench/harness); this only reads the arguments.

#include <fcntl.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>

#include "app/cli_support.hpp"
#include "harness/bench_suite.hpp"
#include "harness/planning_matrix.hpp"

namespace softplan::app {
namespace {

// --quiet: the harness prints its tables as it measures, on stdout; this command is the whole
// process, so its stdout goes to /dev/null (errors come back in the report, for stderr).
void silence_stdout() {
  std::fflush(stdout);
  const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
  if (null < 0) return;
  ::dup2(null, STDOUT_FILENO);
  ::close(null);
}

}  // namespace

void register_bench_command(CLI::App& app, CommandContext& context) {
  auto options = std::make_shared<bench::BenchOptions>();
  options->out_dir = "runs/bench";  // every command's default folder is under runs/
  auto verbosity = std::make_shared<Verbosity>();
  CLI::App* cmd = app.add_subcommand("bench", "Measure step, contact, planner and render speed");
  cmd->add_flag("--quick", options->quick, "Small sizes only (under a minute)");
  cmd->add_option("--out", options->out_dir, "Output folder for bench.csv and plots")
      ->capture_default_str();
  cmd->add_flag("!--no-plots", options->plots, "Skip the gnuplot PNGs");
  cmd->add_option("--section", options->sections, "Only these sections (repeatable)")
      ->check(CLI::IsMember(bench::bench_section_names()));
  auto matrix = std::make_shared<std::vector<std::string>>();
  auto seeds = std::make_shared<int>(20);
  cmd->add_option("--planning-matrix", *matrix,
                  "Only the point-robot planning table (sampler x planner) of these scenes");
  cmd->add_option("--seeds", *seeds, "Seeds per cell of --planning-matrix")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  add_verbosity_flags(*cmd, *verbosity);
  cmd->callback([options, matrix, seeds, verbosity, &context] {
    if (verbosity->quiet) silence_stdout();
    StageClock clock("bench", *verbosity);
    if (!matrix->empty()) {
      context.exit_code = bench::print_planning_matrix(*matrix, *seeds);
      clock.stage("planning matrix");
      return;
    }
    const bench::BenchReport report = bench::run_bench_suite(*options);
    clock.stage("all sections");
    if (!report.error.empty()) {
      std::fprintf(stderr, "softplan bench: %s\n", report.error.c_str());
      context.exit_code = to_int(ExitCode::kInternalError);
    }
  });
}

}  // namespace softplan::app
