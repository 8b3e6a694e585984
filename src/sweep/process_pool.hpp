#pragma once
// A pool of worker processes for `softplan sweep`: each job runs in a child made by fork() (no
// exec: the child already holds the loaded program, so a trivial job costs a fork, not a program
// start), with its stdout and stderr in a log file. A child that crashes, exits with an error or
// outlives its deadline ends only its own job; the pool records how and goes on. A child gets
// SIGTERM when the pool's process dies, so that no orphan keeps running (or holds a folder's
// lock) after a killed sweep.
//
// POSIX only. The caller must be single-threaded when it calls run_pool (fork copies one thread).

#include <atomic>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>

namespace softplan::sweep {

struct PoolJob {
  std::function<int()> body;  // runs in the child; its return value is the exit status
  std::string log_path;       // the child's stdout and stderr ("" : the parent's, or the job's own)
  double kill_after_seconds = 0.0;  // SIGKILL after this long (0: never)
};

struct JobEnd {
  std::size_t job = 0;
  std::optional<int> exit_code;  // absent when a signal ended the child
  int signal = 0;
  bool killed = false;        // by the pool, past kill_after_seconds
  double wall_seconds = 0.0;  // from fork to reaped
};

struct PoolCallbacks {
  // Called in the parent just before job `i` starts; returns the job to run.
  std::function<PoolJob(std::size_t)> make_job;
  std::function<void(const JobEnd&)> on_end;
  // Called about every 50 ms while jobs run (progress output).
  std::function<void()> on_tick;
};

struct PoolSummary {
  std::size_t started = 0;
  bool interrupted = false;  // the flag was set: jobs not started were left alone
};

// Runs jobs 0..count-1 on at most `workers` children at once, in order. When `*interrupt`
// becomes nonzero no new job starts; the running children (which receive the same SIGINT from a
// terminal, or SIGTERM from the pool) are waited for.
PoolSummary run_pool(std::size_t count, int workers, const PoolCallbacks& callbacks,
                     const std::atomic<int>* interrupt);

// The number of processors this process may run on (the default -j).
int available_cores();

// Points this process's stdout and stderr at `path` (created or truncated); false when it cannot
// be opened (the streams are left as they were). For a job that opens its log itself, once it
// owns its folder.
bool redirect_output(const std::string& path);

}  // namespace softplan::sweep
