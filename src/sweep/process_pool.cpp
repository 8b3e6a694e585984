// The fork-based worker pool (process_pool.hpp).

#include "sweep/process_pool.hpp"

#include <fcntl.h>
#include <sched.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <exception>
#include <thread>
#include <vector>

namespace softplan::sweep {
namespace {

using Clock = std::chrono::steady_clock;

struct Child {
  pid_t pid = -1;
  std::size_t job = 0;
  Clock::time_point started;
  double kill_after = 0.0;
  bool killed = false;
};

// In the child: point stdout and stderr at the job's log, run it, leave without running the
// parent's atexit handlers or destructors (they belong to the parent's copy of the state).
[[noreturn]] void run_child(const PoolJob& job, pid_t parent) {
  // The parent may have died between fork() and prctl(): then nobody would send the signal.
  ::prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (::getppid() != parent) ::_exit(128 + SIGTERM);
  if (!job.log_path.empty()) redirect_output(job.log_path);
  int code = 1;
  try {
    code = job.body();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "softplan sweep: internal error in a run: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "softplan sweep: internal error in a run\n");
  }
  std::fflush(stdout);
  std::fflush(stderr);
  ::_exit(code);
}

enum class Started { kYes, kLater, kFailed };

// Starts job `index`. A fork refused for want of resources (EAGAIN, ENOMEM) while other children
// run is tried again once one of them ends; with none running, the job fails.
Started start(std::size_t index, const PoolCallbacks& callbacks, std::vector<Child>& running) {
  const PoolJob job = callbacks.make_job(index);
  std::fflush(stdout);  // the child must not write the parent's buffered output again
  std::fflush(stderr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid == 0) run_child(job, parent);
  if (pid < 0) {
    const int error = errno;
    if ((error == EAGAIN || error == ENOMEM) && !running.empty()) return Started::kLater;
    std::fprintf(stderr, "softplan sweep: cannot start a run: fork: %s\n", std::strerror(error));
    JobEnd end;
    end.job = index;
    end.exit_code = 1;
    if (callbacks.on_end) callbacks.on_end(end);
    return Started::kFailed;
  }
  running.push_back(Child{pid, index, Clock::now(), job.kill_after_seconds, false});
  return Started::kYes;
}

void kill_overdue(std::vector<Child>& running) {
  const Clock::time_point now = Clock::now();
  for (Child& c : running) {
    if (c.killed || c.kill_after <= 0.0) continue;
    if (std::chrono::duration<double>(now - c.started).count() > c.kill_after) {
      ::kill(c.pid, SIGKILL);
      c.killed = true;
    }
  }
}

// Reaps every child that has ended; true when at least one did.
bool reap(std::vector<Child>& running, const PoolCallbacks& callbacks) {
  bool any = false;
  for (;;) {
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, WNOHANG);
    if (pid <= 0) return any;
    for (std::size_t i = 0; i < running.size(); ++i) {
      if (running[i].pid != pid) continue;
      JobEnd end;
      end.job = running[i].job;
      if (WIFEXITED(status)) end.exit_code = WEXITSTATUS(status);
      if (WIFSIGNALED(status)) end.signal = WTERMSIG(status);
      // A child that ended by itself just before its deadline was not killed, though the pool
      // may have sent the signal before reaping it.
      end.killed = running[i].killed && WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
      end.wall_seconds = std::chrono::duration<double>(Clock::now() - running[i].started).count();
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(i));
      if (callbacks.on_end) callbacks.on_end(end);
      any = true;
      break;
    }
  }
}

}  // namespace

bool redirect_output(const std::string& path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return false;
  std::fflush(stdout);
  std::fflush(stderr);
  ::dup2(fd, STDOUT_FILENO);
  ::dup2(fd, STDERR_FILENO);
  ::close(fd);
  return true;
}

int available_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  const long online = sysconf(_SC_NPROCESSORS_ONLN);
  return online > 0 ? static_cast<int>(online) : 1;
}

PoolSummary run_pool(std::size_t count, int workers, const PoolCallbacks& callbacks,
                     const std::atomic<int>* interrupt) {
  PoolSummary summary;
  std::vector<Child> running;
  std::size_t next = 0;
  bool forwarded = false;
  auto tick = Clock::now();
  const auto stop_requested = [&] { return interrupt != nullptr && interrupt->load() != 0; };
  while (next < count || !running.empty()) {
    while (!stop_requested() && next < count &&
           running.size() < static_cast<std::size_t>(std::max(1, workers))) {
      const Started started = start(next, callbacks, running);
      if (started == Started::kLater) break;
      if (started == Started::kYes) ++summary.started;
      ++next;
    }
    if (stop_requested()) {
      summary.interrupted = true;
      next = count;  // nothing more starts
      // A SIGTERM sent to this process alone does not reach the children: pass it on, once.
      if (!forwarded) {
        for (const Child& c : running) ::kill(c.pid, SIGTERM);
        forwarded = true;
      }
    }
    const bool reaped = reap(running, callbacks);
    // Deadlines and progress every pass: a stream of short jobs must not starve them.
    kill_overdue(running);
    if (callbacks.on_tick && Clock::now() - tick > std::chrono::milliseconds(50)) {
      callbacks.on_tick();
      tick = Clock::now();
    }
    if (!reaped) std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  return summary;
}

}  // namespace softplan::sweep
