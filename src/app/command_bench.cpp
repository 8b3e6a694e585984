// `softplan bench [--quick] [--out DIR]`: whole-run performance figures (docs/performance.md).
// The measuring lives in the bench harness (bench/harness); this only reads the arguments.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>

#include "app/cli_support.hpp"
#include "harness/bench_suite.hpp"
#include "harness/planning_matrix.hpp"

namespace softplan::app {

void register_bench_command(CLI::App& app, CommandContext& context) {
  auto options = std::make_shared<bench::BenchOptions>();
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
  cmd->callback([options, matrix, seeds, &context] {
    if (!matrix->empty()) {
      context.exit_code = bench::print_planning_matrix(*matrix, *seeds);
      return;
    }
    const bench::BenchReport report = bench::run_bench_suite(*options);
    if (!report.error.empty()) {
      std::fprintf(stderr, "softplan bench: %s\n", report.error.c_str());
      context.exit_code = to_int(ExitCode::kInternalError);
    }
  });
}

}  // namespace softplan::app
