// Running a sweep's runs on the process pool (sweep_runner.hpp).

#include "sweep/sweep_runner.hpp"

#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>

#include "run/report_names.hpp"
#include "run/run_directory.hpp"
#include "run/run_outputs.hpp"
#include "softplan/run/run.hpp"
#include "softplan/scene/scene_loader.hpp"
#include "sweep/process_pool.hpp"
#include "sweep/run_inputs.hpp"
#include "sweep/run_status.hpp"
#include "sweep/sweep_results.hpp"

namespace softplan::sweep {
namespace {

using Clock = std::chrono::steady_clock;

// "12/20 done (1 failed), 2 running, ETA 0:42" as a bar on a terminal or a periodic line.
class SweepProgress {
 public:
  SweepProgress(std::string name, std::size_t total, bool quiet)
      : name_(std::move(name)), total_(total), quiet_(quiet), tty_(isatty(STDERR_FILENO) != 0) {}

  void ended(bool ok) { ok ? ++ok_ : ++failed_; }
  void started() { ++running_; }
  void reaped() { --running_; }

  void tick(bool final_line = false) {
    if (quiet_ || total_ == 0) return;
    const Clock::time_point now = Clock::now();
    if (!tty_ && !final_line && now - last_ < std::chrono::seconds(10)) return;
    last_ = now;
    const std::size_t done = ok_ + failed_;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    std::string eta = "-";
    if (done > 0 && done < total_)
      eta = clock_text(elapsed / static_cast<double>(done) * static_cast<double>(total_ - done));
    char line[256];
    if (tty_) {
      constexpr int kWidth = 24;
      const int filled = static_cast<int>(kWidth * done / total_);
      std::string bar(static_cast<std::size_t>(filled), '#');
      bar.resize(kWidth, '.');
      std::snprintf(line, sizeof line, "\r%s [%s] %zu/%zu done, %zu failed, %zu running, ETA %s ",
                    name_.c_str(), bar.c_str(), done, total_, failed_, running_, eta.c_str());
      std::fputs(line, stderr);
      if (final_line) std::fputc('\n', stderr);
    } else {
      std::snprintf(line, sizeof line,
                    "%s: %zu/%zu done (%zu failed), %zu running, %s elapsed, "
                    "ETA %s\n",
                    name_.c_str(), done, total_, failed_, running_, clock_text(elapsed).c_str(),
                    eta.c_str());
      std::fputs(line, stderr);
    }
    std::fflush(stderr);
  }

 private:
  static std::string clock_text(double seconds) {
    const long long s = std::llround(seconds);
    char text[32];
    if (s >= 3600) {
      std::snprintf(text, sizeof text, "%lld:%02lld:%02lld", s / 3600, s / 60 % 60, s % 60);
    } else {
      std::snprintf(text, sizeof text, "%lld:%02lld", s / 60, s % 60);
    }
    return text;
  }

  std::string name_;
  std::size_t total_;
  bool quiet_;
  bool tty_;
  std::size_t ok_ = 0, failed_ = 0, running_ = 0;
  Clock::time_point start_ = Clock::now();
  Clock::time_point last_ = Clock::now();
};

std::string signal_name(int signal) {
  const char* name = sigabbrev_np(signal);
  return name != nullptr ? std::string("SIG") + name : "signal " + std::to_string(signal);
}

std::string end_detail(const JobEnd& end, sweep::RunState state, double kill_after) {
  char text[160];
  switch (state) {
    case sweep::RunState::kKilled:
      std::snprintf(text, sizeof text, "killed after %.0f s (limits.kill_after_seconds)",
                    kill_after);
      return text;
    case sweep::RunState::kCrashed:
      return "died of " + signal_name(end.signal) + " (see log.txt)";
    case sweep::RunState::kFailed:
      return end.exit_code ? "exited " + std::to_string(*end.exit_code) + " (see log.txt)"
                           : "no report";
    case sweep::RunState::kInterrupted:
      return "interrupted";
    default:
      return "";
  }
}

// A run to do: finished ones with a sound report are skipped. A finished run whose report is
// missing, torn or not a report is done again, and said so (the summary called it failed).
bool needs_run(const std::string& folder, const sweep::PlannedRun& run) {
  if (sweep::read_run_status(folder).state != sweep::RunState::kFinished) return true;
  const std::string problem = sweep::report_problem(folder);
  if (problem.empty()) return false;
  std::printf("runs/%s finished, but its %s %s: running it again\n", run.id.c_str(),
              sweep::kReportName, problem.c_str());
  return true;
}

}  // namespace

namespace {

void print_all(const std::vector<Diagnostic>& diagnostics) {
  for (const Diagnostic& d : diagnostics) std::fprintf(stderr, "%s\n", d.to_string().c_str());
}

// The run's folder, owned by this process: an earlier attempt's files (its log and status too)
// moved to previous/, then this attempt's log opened. False with the reason on stderr.
bool claim_folder(const std::string& folder, run::RunDirectory& directory) {
  std::vector<std::string> outputs = run::run_output_names();
  outputs.insert(outputs.end(), {kRunLogName, kInputsName, sweep::kRunStatusFileName});
  std::string error;
  if (!directory.claim(folder, outputs, error)) {
    std::fprintf(stderr, "softplan sweep: %s\n", error.c_str());
    return false;
  }
  const std::string log = (std::filesystem::path(folder) / kRunLogName).string();
  if (!redirect_output(log)) {
    std::fprintf(stderr, "softplan sweep: cannot write %s: %s\n", log.c_str(),
                 std::strerror(errno));
    return false;
  }
  return true;
}

// The scene as it was planned: a scene file edited since would give results under an id that
// names other inputs.
Result<Scene> planned_scene(const sweep::PlannedRun& run, const sweep::RunInputs& inputs) {
  Result<std::string> text = read_scene_file(inputs.scene_path);
  if (!text.ok()) return Result<Scene>::failure(text.diagnostics());
  if (sweep::content_hash(text.value()) != run.scene_hash)
    return make_error(SourceLocation{inputs.scene_path, 0, 0}, "",
                      "the scene file changed since the sweep was planned; run the sweep again "
                      "to plan it anew (the edited scene gets runs of its own)");
  return sweep::load_run_scene(text.value(), inputs);
}

}  // namespace

std::string check_out_dir(const std::string& dir) {
  std::error_code ec;
  if (!std::filesystem::exists(dir, ec)) return "";
  if (!std::filesystem::is_directory(dir, ec)) return dir + " exists and is not a folder";
  if (std::filesystem::exists(std::filesystem::path(dir) / kPlanFileName, ec)) return "";
  if (std::filesystem::is_empty(dir, ec)) return "";
  return dir + " holds files but is not a sweep's folder (no " + std::string(kPlanFileName) +
         "); give another --out";
}

bool write_plan(const SweepPlan& plan, const std::string& dir, std::string& error) {
  return run::ensure_directory(dir, error) &&
         write_file_atomically((std::filesystem::path(dir) / kPlanFileName).string(),
                               plan_json(plan), error);
}

int run_planned(const sweep::PlannedRun& run, const sweep::SweepLimits& limits,
                const std::string& folder, const std::atomic<int>* interrupt) {
  run::RunDirectory directory;
  if (!claim_folder(folder, directory)) return to_int(ExitCode::kInternalError);
  const sweep::RunInputs inputs = sweep::run_inputs(run, limits);
  Result<Scene> scene = planned_scene(run, inputs);
  print_all(scene.diagnostics());
  if (!scene.ok()) return to_int(ExitCode::kBadInput);
  Result<run::RunContext> context =
      run::RunContext::create(std::move(scene).value(), sweep::run_overrides(inputs));
  print_all(context.diagnostics());
  if (!context.ok()) return to_int(ExitCode::kBadInput);
  std::string error;
  if (!write_file_atomically((std::filesystem::path(folder) / kInputsName).string(),
                             sweep::run_inputs_json(run, inputs), error)) {
    std::fprintf(stderr, "softplan: %s\n", error.c_str());
    return to_int(ExitCode::kInternalError);
  }
  if (interrupt != nullptr) context->set_interrupt(interrupt);
  run::RunResult result;
  if (!run::run_into_directory(context.value(), {}, folder, {}, result, error)) {
    std::fprintf(stderr, "softplan: %s\n", error.c_str());
    return to_int(ExitCode::kInternalError);
  }
  std::printf("%s %s seed %u: %s (%s), %.3g s simulated in %.3g s\n", run.scene.c_str(),
              run.configuration.c_str(), result.seed,
              std::string(run::kRunOutcomes.name(result.outcome)).c_str(), result.message.c_str(),
              result.stats.sim_seconds, result.stats.wall_seconds);
  return result.exit_status();
}

SweepRunCounts execute_runs(const sweep::SweepPlan& plan,
                            const std::vector<const sweep::PlannedRun*>& runs,
                            const std::string& dir, const SweepRunOptions& options) {
  SweepRunCounts counts;
  std::vector<const sweep::PlannedRun*> todo;
  for (const sweep::PlannedRun* run : runs) {
    if (needs_run(sweep::run_folder(dir, *run), *run)) {
      todo.push_back(run);
    } else {
      ++counts.skipped;
    }
  }
  SweepProgress progress(plan.name, todo.size(), options.quiet);
  const double kill_after = plan.limits.kill_deadline();
  std::map<std::size_t, int> attempts;  // job -> attempts before this one
  PoolCallbacks callbacks;
  callbacks.make_job = [&](std::size_t i) {
    const sweep::PlannedRun& run = *todo[i];
    const std::string folder = sweep::run_folder(dir, run);
    std::error_code ec;
    std::filesystem::create_directories(folder, ec);
    attempts[i] = sweep::read_run_status(folder).attempts;
    progress.started();
    PoolJob job;  // the job opens its log once it owns the folder (run_planned)
    job.body = [&run, &plan, folder, interrupt = options.interrupt] {
      return run_planned(run, plan.limits, folder, interrupt);
    };
    job.kill_after_seconds = kill_after;
    return job;
  };
  callbacks.on_end = [&](const JobEnd& end) {
    const std::string folder = sweep::run_folder(dir, *todo[end.job]);
    sweep::RunStatus status;
    const std::string report = sweep::report_problem(folder);
    status.state = sweep::classify_exit(end.exit_code, end.signal, end.killed, report.empty());
    status.exit_code = end.exit_code.value_or(-1);
    status.signal = end.signal;
    status.attempts = attempts[end.job] + 1;
    status.wall_seconds = end.wall_seconds;
    status.detail = end_detail(end, status.state, kill_after);
    // A run's own exit code without a sound report: say what is wrong with the report.
    if (status.state == sweep::RunState::kFailed && !report.empty() &&
        sweep::classify_exit(end.exit_code, end.signal, end.killed, true) ==
            sweep::RunState::kFinished)
      status.detail = std::string(sweep::kReportName) + " " + report;
    std::string error;
    if (!write_file_atomically((std::filesystem::path(folder) / sweep::kRunStatusFileName).string(),
                               sweep::run_status_json(status), error))
      std::fprintf(stderr, "softplan sweep: %s\n", error.c_str());
    switch (status.state) {
      case sweep::RunState::kFinished:
        ++counts.finished;
        break;
      case sweep::RunState::kInterrupted:
        ++counts.interrupted;
        break;
      default:
        ++counts.unfinished;
        break;
    }
    progress.reaped();
    progress.ended(status.state == sweep::RunState::kFinished);
    progress.tick();
  };
  callbacks.on_tick = [&] { progress.tick(); };
  const PoolSummary summary = run_pool(todo.size(), options.jobs, callbacks, options.interrupt);
  counts.stopped = summary.interrupted;
  progress.tick(/*final_line=*/true);
  return counts;
}

}  // namespace softplan::sweep
