// `softplan bench [--quick] [--out DIR]`: whole-run performance figures (docs/performance.md).

#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>

#include "app/bench_suite.hpp"
#include "app/cli_support.hpp"
#include "app/planning_matrix.hpp"
#include "softplan/plan/planner_registry.hpp"
#include "softplan/scene/scene_enums.hpp"
#include "softplan/scene/scene_loader.hpp"

namespace softplan::app {

namespace {

// The sampler x planner table of docs/planning.md ("Narrow passages, measured") for each scene.
int print_planning_matrix(const std::vector<std::string>& scenes, int seeds) {
  std::printf("| scene | planner | sampler | connected | median s | max s | median milestones |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (const std::string& path : scenes) {
    Result<Scene> scene = load_scene(path);
    if (!scene || !scene->task) {
      std::fprintf(stderr, "softplan bench: %s: not a scene with a task\n", path.c_str());
      return to_int(ExitCode::kBadInput);
    }
    for (const auto& planner : kPlannerKinds.entries()) {
      const PlannerTraits& traits = builtin_planner(planner.value).traits;
      if (traits.kinodynamic) continue;  // no point-robot roadmap to measure
      for (const auto& sampler : kSamplerKinds.entries()) {
        if (!traits.multi_query && sampler.value != SamplerKind::kUniform)
          continue;  // grows no roadmap: its search draws its own states
        const PlanningCell c = plan_cell(scene.value(), planner.value, sampler.value, seeds);
        std::printf("| %s | %s | %s | %d/%d | %.3f | %.3f | %.0f |\n", c.scene.c_str(),
                    std::string(planner.name).c_str(), std::string(sampler.name).c_str(),
                    c.connected, c.seeds, c.median_seconds, c.max_seconds, c.median_milestones);
        std::fflush(stdout);
      }
    }
  }
  return 0;
}

}  // namespace

void register_bench_command(CLI::App& app, CommandContext& context) {
  auto options = std::make_shared<BenchOptions>();
  CLI::App* cmd = app.add_subcommand("bench", "Measure step, contact, planner and render speed");
  cmd->add_flag("--quick", options->quick, "Small sizes only (under a minute)");
  cmd->add_option("--out", options->out_dir, "Output folder for bench.csv and plots")
      ->capture_default_str();
  cmd->add_flag("!--no-plots", options->plots, "Skip the gnuplot PNGs");
  cmd->add_option("--section", options->sections, "Only these sections (repeatable)")
      ->check(CLI::IsMember(bench_section_names()));
  auto matrix = std::make_shared<std::vector<std::string>>();
  auto seeds = std::make_shared<int>(20);
  cmd->add_option("--planning-matrix", *matrix,
                  "Only the point-robot planning table (sampler x planner) of these scenes");
  cmd->add_option("--seeds", *seeds, "Seeds per cell of --planning-matrix")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  cmd->callback([options, matrix, seeds, &context] {
    if (!matrix->empty()) {
      context.exit_code = print_planning_matrix(*matrix, *seeds);
      return;
    }
    const BenchReport report = run_bench_suite(*options);
    if (!report.error.empty()) {
      std::fprintf(stderr, "softplan bench: %s\n", report.error.c_str());
      context.exit_code = to_int(ExitCode::kInternalError);
    }
  });
}

}  // namespace softplan::app
