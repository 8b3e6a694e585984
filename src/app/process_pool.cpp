// The fork-based worker pool (process_pool.hpp).

#include "app/process_pool.hpp"

#include <fcntl.h>
#include <sched.h>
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

namespace softplan::app {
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
[[noreturn]] void run_child(const PoolJob& job) {
  if (!job.log_path.empty()) {
    const int fd = ::open(job.log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd >= 0) {
      std::fflush(stdout);
      std::fflush(stderr);
      ::dup2(fd, STDOUT_FILENO);
      ::dup2(fd, STDERR_FILENO);
      ::close(fd);
    }
  }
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

bool start(std::size_t index, const PoolCallbacks& callbacks, std::vector<Child>& running) {
  const PoolJob job = callbacks.make_job(index);
  std::fflush(stdout);  // the child must not write the parent's buffered output again
  std::fflush(stderr);
  const pid_t pid = ::fork();
  if (pid == 0) run_child(job);
  if (pid < 0) {
    std::fprintf(stderr, "softplan sweep: cannot start a run: fork: %s\n", std::strerror(errno));
    JobEnd end;
    end.job = index;
    end.exit_code = 1;
    if (callbacks.on_end) callbacks.on_end(end);
    return false;
  }
  running.push_back(Child{pid, index, Clock::now(), job.kill_after_seconds, false});
  return true;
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
      end.killed = running[i].killed;
      end.wall_seconds =
          std::chrono::duration<double>(Clock::now() - running[i].started).count();
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(i));
      if (callbacks.on_end) callbacks.on_end(end);
      any = true;
      break;
    }
  }
}

}  // namespace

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
      if (start(next, callbacks, running)) ++summary.started;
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
    if (reap(running, callbacks)) continue;
    kill_overdue(running);
    if (callbacks.on_tick && Clock::now() - tick > std::chrono::milliseconds(50)) {
      callbacks.on_tick();
      tick = Clock::now();
    }
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  return summary;
}

}  // namespace softplan::app
