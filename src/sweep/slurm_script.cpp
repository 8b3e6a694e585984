// The sbatch array script of a sweep and its submission (slurm_script.hpp).

#include "sweep/slurm_script.hpp"

#include <cctype>
#include <cstdio>

#include "softplan/base/version.hpp"

namespace softplan::sweep {
namespace {

bool all_digits(const std::string& s) {
  if (s.empty()) return false;
  for (const char c : s)
    if (std::isdigit(static_cast<unsigned char>(c)) == 0) return false;
  return true;
}

// "H", "H:M" or "H:M:S" (any 1-3 colon-separated numbers).
bool clock_parts(const std::string& s, std::size_t max_parts) {
  std::size_t parts = 0;
  std::size_t start = 0;
  for (;;) {
    const std::size_t colon = s.find(':', start);
    if (!all_digits(
            s.substr(start, colon == std::string::npos ? std::string::npos : colon - start)))
      return false;
    ++parts;
    if (colon == std::string::npos) return parts <= max_parts;
    start = colon + 1;
  }
}

}  // namespace

std::string check_slurm_time(const std::string& time) {
  const std::size_t dash = time.find('-');
  const bool ok = dash == std::string::npos
                      ? clock_parts(time, 3)
                      : all_digits(time.substr(0, dash)) && clock_parts(time.substr(dash + 1), 3);
  return ok ? ""
            : "expected a Slurm time limit (minutes, M:S, H:M:S, D-H, D-H:M or D-H:M:S), got `" +
                  time + "`";
}

std::string check_slurm_partition(const std::string& partition) {
  for (const char c : partition) {
    if (std::isalnum(static_cast<unsigned char>(c)) == 0 && c != '_' && c != '-' && c != '.' &&
        c != ',')
      return "expected a partition name (letters, digits, _ - . and commas), got `" + partition +
             "`";
  }
  return partition.empty() ? "expected a partition name" : "";
}

std::string sbatch_script(const SlurmJob& job, const SlurmOptions& options) {
  const std::string out = job.out_dir;
  std::string s = "#!/bin/bash\n";
  s += "# softplan sweep " + job.sweep_name + ": " + std::to_string(job.runs) + " runs in " +
       std::to_string(job.tasks) + " array tasks of up to " + std::to_string(options.chunk) +
       " (written by softplan " + std::string(softplan_version()) + ").\n";
  s += "# Each task runs its chunk of the spec into the same folder; when all are done (or any\n"
       "# time before), `softplan sweep collect` aggregates what is there.\n";
  std::string job_name = "softplan-" + job.sweep_name;
  for (char& c : job_name)
    if (std::isalnum(static_cast<unsigned char>(c)) == 0 && c != '-' && c != '_') c = '_';
  s += "#SBATCH --job-name=" + job_name + "\n";
  s += "#SBATCH --array=0-" + std::to_string(job.tasks == 0 ? 0 : job.tasks - 1) + "\n";
  s += "#SBATCH --output=" + out + "/slurm/task_%A_%a.out\n";
  s += "#SBATCH --cpus-per-task=" + std::to_string(options.cpus_per_task) + "\n";
  if (!options.partition.empty()) s += "#SBATCH --partition=" + options.partition + "\n";
  if (!options.time.empty()) s += "#SBATCH --time=" + options.time + "\n";
  s += "set -eu\n";
  s += "exec " + shell_quoted(job.executable) + " sweep " + shell_quoted(job.spec) + " --out " +
       shell_quoted(out) + " --array-task \"$SLURM_ARRAY_TASK_ID\" --chunk " +
       std::to_string(options.chunk) + " -j " + std::to_string(options.cpus_per_task) + "\n";
  return s;
}

std::optional<std::string> submit_sbatch(const std::string& script_path, std::string& error) {
  ShellResult sbatch = run_shell("sbatch --parsable " + shell_quoted(script_path) + " 2>&1");
  std::string output = sbatch.output;
  while (!output.empty() && (output.back() == '\n' || output.back() == '\r')) output.pop_back();
  if (sbatch.exit_code != 0) {
    error = output.empty() ? "sbatch failed (is Slurm installed and its controller running?)"
                           : "sbatch: " + output;
    if (sbatch.exit_code == 127)
      error = "sbatch not found on PATH (is this a Slurm cluster's login node?)";
    return std::nullopt;
  }
  // --parsable prints "jobid" or "jobid;cluster".
  const std::size_t last_line = output.rfind('\n');
  const std::string id = output.substr(last_line == std::string::npos ? 0 : last_line + 1);
  return id.substr(0, id.find(';'));
}

}  // namespace softplan::sweep
