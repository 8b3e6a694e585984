// `softplan sweep SPEC [--out DIR] [-j N]`: the runs of a sweep spec (docs/sweeps.md) on a pool
// of local processes, then its tables, plots and OMPL benchmark logs; `--slurm` writes (and
// submits) an sbatch array script instead, whose tasks run `--array-task I --chunk K`; and
// `softplan sweep collect DIR` aggregates a sweep's folder, also a partial one.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>

#include "app/cli_support.hpp"
#include "app/interrupt_guard.hpp"
#include "run/run_directory.hpp"
#include "run/run_outputs.hpp"
#include "sweep/process_pool.hpp"
#include "sweep/slurm_script.hpp"
#include "sweep/sweep_outputs.hpp"
#include "sweep/sweep_plan.hpp"
#include "sweep/sweep_results.hpp"
#include "sweep/sweep_runner.hpp"
#include "sweep/sweep_spec.hpp"

namespace softplan::app {
using run::ensure_directory;
using run::RunDirectory;
namespace {

using sweep::available_cores;
using sweep::check_out_dir;
using sweep::check_slurm_partition;
using sweep::check_slurm_time;
using sweep::execute_runs;
using sweep::print_sweep_summary;
using sweep::sbatch_script;
using sweep::shell_quoted;
using sweep::SlurmJob;
using sweep::SlurmOptions;
using sweep::submit_sbatch;
using sweep::SweepOutputOptions;
using sweep::SweepRunCounts;
using sweep::SweepRunOptions;
using sweep::this_executable;
using sweep::write_plan;
using sweep::write_sweep_outputs;

struct SweepArgs {
  std::string spec_path;
  std::string out_dir;  // "" = runs/sweep/<spec name>
  int jobs = 0;         // 0 = every core
  bool plots = true;
  Verbosity verbosity;
  bool slurm = false;
  bool dry_run = false;
  SlurmOptions slurm_options;
  int array_task = -1;  // >= 0: run this array task's chunk only
  std::string collect_dir;
};

std::string sweep_dir(const SweepArgs& args, const sweep::SweepPlan& plan) {
  return args.out_dir.empty() ? (std::filesystem::path("runs") / "sweep" / plan.name).string()
                              : args.out_dir;
}

// Slurm refuses array indices past MaxArraySize - 1; 1001 is its default.
constexpr std::size_t kMaxArrayTasks = 1000;

int exit_for(const SweepRunCounts& counts) {
  if (counts.stopped || counts.interrupted > 0) return to_int(ExitCode::kInterrupted);
  return counts.unfinished > 0 ? to_int(ExitCode::kInternalError) : to_int(ExitCode::kSuccess);
}

int aggregate(const sweep::SweepPlan& plan, const std::string& dir, bool plots) {
  sweep::SweepResults results;
  std::string error;
  if (!write_sweep_outputs(plan, dir, SweepOutputOptions{plots}, results, error)) {
    std::fprintf(stderr, "softplan sweep: %s\n", error.c_str());
    return to_int(ExitCode::kInternalError);
  }
  print_sweep_summary(plan, results, dir);
  return to_int(ExitCode::kSuccess);
}

// An array task: its chunk of the plan that `--slurm` recorded in DIR/sweep.json.
int run_array_task(const SweepArgs& args, const sweep::SweepPlan& plan, const std::string& dir) {
  const std::string plan_path = (std::filesystem::path(dir) / sweep::kPlanFileName).string();
  Result<sweep::SweepPlan> recorded = sweep::read_plan_json(plan_path);
  print_diagnostics(recorded.diagnostics());
  if (!recorded.ok()) return to_int(ExitCode::kBadInput);
  if (recorded->spec_hash != plan.spec_hash) {
    std::fprintf(stderr,
                 "softplan sweep: %s: the spec or its scenes changed since the sweep was "
                 "submitted (plan %s, now %s); submit it again\n",
                 plan_path.c_str(), recorded->spec_hash.c_str(), plan.spec_hash.c_str());
    return to_int(ExitCode::kBadInput);
  }
  const auto chunk = static_cast<std::size_t>(args.slurm_options.chunk);
  const auto task = static_cast<std::size_t>(args.array_task);
  if (task >= sweep::chunk_count(plan, chunk)) {
    std::fprintf(stderr, "softplan sweep: --array-task %d: the plan has %zu tasks of %zu runs\n",
                 args.array_task, sweep::chunk_count(plan, chunk), chunk);
    return to_int(ExitCode::kBadInput);
  }
  const InterruptGuard interrupt;
  SweepRunOptions options{args.jobs > 0 ? args.jobs : 1, args.verbosity.quiet, interrupt.flag()};
  const SweepRunCounts counts =
      execute_runs(plan, sweep::chunk_runs(plan, task, chunk), dir, options);
  std::printf("array task %d: %zu runs finished, %zu already done, %zu failed\n", args.array_task,
              counts.finished, counts.skipped, counts.unfinished);
  return exit_for(counts);
}

int submit_slurm(const SweepArgs& args, const sweep::SweepPlan& plan, const std::string& dir) {
  const std::filesystem::path out = std::filesystem::absolute(dir).lexically_normal();
  SlurmJob job;
  job.executable = this_executable();
  job.spec = std::filesystem::absolute(args.spec_path).lexically_normal().string();
  job.out_dir = out.string();
  job.sweep_name = plan.name;
  job.runs = plan.runs.size();
  job.tasks = sweep::chunk_count(plan, static_cast<std::size_t>(args.slurm_options.chunk));
  SlurmOptions options = args.slurm_options;
  if (args.jobs > 0) options.cpus_per_task = args.jobs;
  // sbatch reads `#SBATCH --output=PATH` up to the first blank and expands % in it.
  if (job.out_dir.find_first_of(" \t\n%") != std::string::npos) {
    std::fprintf(stderr,
                 "softplan sweep: --slurm: the output folder %s holds a blank or %%, which "
                 "sbatch cannot take in --output; give another --out\n",
                 job.out_dir.c_str());
    return to_int(ExitCode::kBadInput);
  }
  if (job.tasks > kMaxArrayTasks) {
    std::fprintf(stderr,
                 "softplan sweep: --slurm: %zu array tasks are more than Slurm's default "
                 "MaxArraySize allows (%zu); use --chunk %zu or more\n",
                 job.tasks, kMaxArrayTasks, (job.runs + kMaxArrayTasks - 1) / kMaxArrayTasks);
    return to_int(ExitCode::kBadInput);
  }
  const std::string script = sbatch_script(job, options);
  if (args.dry_run) {
    std::fputs(script.c_str(), stdout);
    return to_int(ExitCode::kSuccess);
  }
  if (const std::string bad = check_out_dir(out.string()); !bad.empty()) {
    std::fprintf(stderr, "softplan sweep: %s\n", bad.c_str());
    return to_int(ExitCode::kBadInput);
  }
  std::string error;
  const std::string script_path = (out / "sweep.sbatch").string();
  if (!write_plan(plan, out.string(), error) ||
      !ensure_directory((out / "slurm").string(), error) ||
      !write_file_atomically(script_path, script, error)) {
    std::fprintf(stderr, "softplan sweep: %s\n", error.c_str());
    return to_int(ExitCode::kInternalError);
  }
  const std::optional<std::string> id = submit_sbatch(script_path, error);
  if (!id) {
    std::fprintf(stderr, "softplan sweep: %s (the script is %s)\n", error.c_str(),
                 script_path.c_str());
    return to_int(ExitCode::kInternalError);
  }
  write_file_atomically((out / "slurm" / "job_id").string(), *id + "\n", error);
  std::printf(
      "submitted job %s: %zu runs in %zu array tasks; when they are done: softplan "
      "sweep collect %s\n",
      id->c_str(), job.runs, job.tasks, shell_quoted(out.string()).c_str());
  return to_int(ExitCode::kSuccess);
}

int run_local(const SweepArgs& args, const sweep::SweepPlan& plan, const std::string& dir) {
  if (const std::string bad = check_out_dir(dir); !bad.empty()) {
    std::fprintf(stderr, "softplan sweep: %s\n", bad.c_str());
    return to_int(ExitCode::kBadInput);
  }
  RunDirectory lock;  // one local sweep per folder at a time (the runs' own folders lock too)
  std::string error;
  if (!lock.claim(dir, {}, error) || !write_plan(plan, dir, error)) {
    std::fprintf(stderr, "softplan sweep: %s\n", error.c_str());
    return to_int(ExitCode::kInternalError);
  }
  StageClock clock("sweep", args.verbosity);
  const InterruptGuard interrupt;
  SweepRunOptions options{args.jobs > 0 ? args.jobs : available_cores(), args.verbosity.quiet,
                          interrupt.flag()};
  const SweepRunCounts counts = execute_runs(
      plan,
      [&] {
        std::vector<const sweep::PlannedRun*> all;
        for (const sweep::PlannedRun& run : plan.runs) all.push_back(&run);
        return all;
      }(),
      dir, options);
  clock.stage("runs");
  if (counts.skipped > 0)
    std::printf("%zu of %zu runs were already finished (kept)\n", counts.skipped, plan.runs.size());
  const int aggregated = aggregate(plan, dir, args.plots);
  clock.stage("tables and plots");
  const int code = exit_for(counts);
  return code != to_int(ExitCode::kSuccess) ? code : aggregated;
}

int sweep_command(const SweepArgs& args) {
  if (args.spec_path.empty()) {
    std::fprintf(stderr,
                 "softplan sweep: expected a sweep spec (softplan sweep SPEC.yaml) or "
                 "`softplan sweep collect DIR`\n");
    return to_int(ExitCode::kBadInput);
  }
  Result<sweep::SweepSpec> spec = sweep::load_sweep_spec(args.spec_path);
  print_diagnostics(spec.diagnostics(), args.verbosity);
  if (!spec.ok()) return to_int(ExitCode::kBadInput);
  Result<sweep::SweepPlan> plan = sweep::plan_sweep(spec.value());
  print_diagnostics(plan.diagnostics(), args.verbosity);
  if (!plan.ok()) return to_int(ExitCode::kBadInput);
  const std::string dir = sweep_dir(args, plan.value());
  if (args.array_task >= 0) return run_array_task(args, plan.value(), dir);
  if (args.slurm) return submit_slurm(args, plan.value(), dir);
  return run_local(args, plan.value(), dir);
}

int collect_command(const SweepArgs& args) {
  Result<sweep::SweepPlan> plan = sweep::read_plan_json(
      (std::filesystem::path(args.collect_dir) / sweep::kPlanFileName).string());
  print_diagnostics(plan.diagnostics());
  if (!plan.ok()) return to_int(ExitCode::kBadInput);
  // The folder's lock: two writers of the tables at once would tear them. A local sweep holds it
  // until it has aggregated; a cluster's tasks never take it.
  RunDirectory lock;
  std::string error;
  if (!lock.claim(args.collect_dir, {}, error)) {
    std::fprintf(stderr, "softplan sweep collect: %s\n", error.c_str());
    return to_int(ExitCode::kInternalError);
  }
  return aggregate(plan.value(), args.collect_dir, args.plots);
}

// The flags that only mean something with --slurm, or in an array task.
std::string check_combination(const SweepArgs& args, const CLI::App& cmd) {
  const bool chunk_given = cmd.count("--chunk") > 0;
  if (args.array_task >= 0 && args.slurm) return "--array-task runs one task; it is not --slurm";
  if (!args.slurm) {
    for (const char* flag : {"--partition", "--time", "--dry-run"})
      if (cmd.count(flag) > 0) return std::string(flag) + " needs --slurm";
    if (chunk_given && args.array_task < 0) return "--chunk needs --slurm or --array-task";
  }
  return "";
}

void add_slurm_options(CLI::App* cmd, SweepArgs& args) {
  cmd->add_flag("--slurm", args.slurm,
                "Write DIR/sweep.sbatch, an sbatch array script (one task per --chunk runs), and "
                "submit it with sbatch; DIR must be on a filesystem the nodes share");
  cmd->add_option("--partition", args.slurm_options.partition, "Slurm partition (with --slurm)")
      ->check([](const std::string& p) { return check_slurm_partition(p); });
  cmd->add_option("--time", args.slurm_options.time,
                  "Slurm time limit of each array task, e.g. 30 or 1:00:00 (with --slurm)")
      ->check([](const std::string& t) { return check_slurm_time(t); });
  cmd->add_option("--chunk", args.slurm_options.chunk, "Runs per array task (default 1)")
      ->transform(whole_number(1, 1000000));
  cmd->add_flag("--dry-run", args.dry_run, "With --slurm: print the script, submit nothing");
  cmd->add_option("--array-task", args.array_task,
                  "Run only array task I's chunk of --chunk runs (what the sbatch script runs)")
      ->transform(whole_number(0, std::numeric_limits<int>::max()));
}

}  // namespace

void register_sweep_command(CLI::App& app, CommandContext& context) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* cmd = app.add_subcommand(
      "sweep",
      "Run a sweep spec's runs (scenes x backends x planners x ... x seeds) on local processes or "
      "a Slurm cluster; writes DIR/sweep.csv, summary.md, ompl/*.log and plots/");
  cmd->add_option("spec", args->spec_path, "Sweep spec YAML file (docs/sweeps.md)");
  cmd->add_option("--out", args->out_dir, "Output folder (default: runs/sweep/<spec name>)");
  cmd->add_option("-j,--jobs", args->jobs, "Runs at once (default: every core)")
      ->transform(whole_number(1, 4096));
  cmd->add_flag("!--no-plots", args->plots, "Skip the gnuplot PNGs");
  // The result table is what a sweep is run for (and what scripts read from its stdout).
  add_verbosity_flags(*cmd, args->verbosity, "the final summary table");
  add_slurm_options(cmd, *args);
  CLI::App* collect = cmd->add_subcommand(
      "collect", "Aggregate a sweep's folder (also a partial one) into its tables and logs");
  collect->add_option("dir", args->collect_dir, "The sweep's output folder")->required();
  collect->add_flag("!--no-plots", args->plots, "Skip the gnuplot PNGs");
  collect->callback([args, &context] { context.exit_code = collect_command(*args); });
  cmd->require_subcommand(0, 1);
  cmd->callback([args, cmd, &context] {
    if (cmd->got_subcommand("collect")) return;
    if (const std::string bad = check_combination(*args, *cmd); !bad.empty()) {
      std::fprintf(stderr, "softplan sweep: %s\n", bad.c_str());
      context.exit_code = to_int(ExitCode::kBadInput);
      return;
    }
    context.exit_code = sweep_command(*args);
  });
}

}  // namespace softplan::app
