// `softplan bench [--quick] [--out DIR]`: whole-run performance figures (docs/performance.md).

#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>

#include "app/bench_suite.hpp"
#include "app/cli_support.hpp"

namespace softplan::app {

void register_bench_command(CLI::App& app, CommandContext& context) {
  auto options = std::make_shared<BenchOptions>();
  CLI::App* cmd = app.add_subcommand("bench", "Measure step, contact, planner and render speed");
  cmd->add_flag("--quick", options->quick, "Small sizes only (under a minute)");
  cmd->add_option("--out", options->out_dir, "Output folder for bench.csv and plots")
      ->capture_default_str();
  cmd->add_flag("!--no-plots", options->plots, "Skip the gnuplot PNGs");
  cmd->callback([options, &context] {
    const BenchReport report = run_bench_suite(*options);
    if (!report.error.empty()) {
      std::fprintf(stderr, "softplan bench: %s\n", report.error.c_str());
      context.exit_code = to_int(ExitCode::kInternalError);
    }
  });
}

}  // namespace softplan::app
