#pragma once
// `softplan sweep SPEC --slurm`: an sbatch array script whose every task runs its chunk of the
// same spec into the same output folder (which must be on a filesystem the nodes share), and its
// submission with sbatch. The cluster's own configuration is its administrators'; nothing here
// writes it.

#include <optional>
#include <string>

#include "sweep/shell_command.hpp"

namespace softplan::sweep {

struct SlurmOptions {
  std::string partition;  // "" : the cluster's default
  std::string time;       // Slurm's --time ("30", "1:00:00", "2-0"); "" : the partition's limit
  int chunk = 1;          // runs per array task
  int cpus_per_task = 1;  // the task's -j
};

struct SlurmJob {
  std::string executable;  // this softplan, absolute
  std::string spec;        // absolute
  std::string out_dir;     // absolute
  std::string sweep_name;
  std::size_t runs = 0;
  std::size_t tasks = 0;
};

// "" when `time` is a Slurm time ("minutes", "M:S", "H:M:S", "D-H", "D-H:M", "D-H:M:S"), else why
// not; the same for a partition name (no blanks, quotes or shell characters).
std::string check_slurm_time(const std::string& time);
std::string check_slurm_partition(const std::string& partition);

[[nodiscard]] std::string sbatch_script(const SlurmJob& job, const SlurmOptions& options);

// Runs `sbatch --parsable SCRIPT`; the job id, or nullopt with `error` (sbatch's own message).
std::optional<std::string> submit_sbatch(const std::string& script_path, std::string& error);

}  // namespace softplan::sweep
