// The fork-based worker pool of `softplan sweep` (process_pool.hpp): exit codes and signals come
// back per job, a job past its deadline is killed, at most `workers` run at once, the interrupt
// flag stops new jobs, and a job's output lands in its log.

#include "sweep/process_pool.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>
#include <vector>

namespace softplan::sweep {
namespace {

std::filesystem::path scratch(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("softplan-pool-" + std::to_string(getpid())) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(ProcessPool, EachJobsExitStatusComesBack) {
  std::map<std::size_t, JobEnd> ends;
  PoolCallbacks callbacks;
  callbacks.make_job = [](std::size_t i) {
    PoolJob job;
    job.body = [i] { return static_cast<int>(i) * 10; };
    return job;
  };
  callbacks.on_end = [&](const JobEnd& end) { ends[end.job] = end; };
  const PoolSummary summary = run_pool(5, 2, callbacks, nullptr);
  EXPECT_EQ(summary.started, 5U);
  EXPECT_FALSE(summary.interrupted);
  ASSERT_EQ(ends.size(), 5U);
  for (std::size_t i = 0; i < 5; ++i) {
    ASSERT_TRUE(ends[i].exit_code.has_value());
    EXPECT_EQ(*ends[i].exit_code, static_cast<int>(i) * 10);
    EXPECT_EQ(ends[i].signal, 0);
    EXPECT_FALSE(ends[i].killed);
  }
}

TEST(ProcessPool, ACrashIsOneJobsEnd) {
  std::map<std::size_t, JobEnd> ends;
  PoolCallbacks callbacks;
  callbacks.make_job = [](std::size_t i) {
    PoolJob job;
    job.body = [i] {
      if (i == 1) std::raise(SIGKILL);  // a crash no handler can intercept
      if (i == 2) throw std::runtime_error("a bug");
      return 0;
    };
    return job;
  };
  callbacks.on_end = [&](const JobEnd& end) { ends[end.job] = end; };
  run_pool(4, 2, callbacks, nullptr);
  ASSERT_EQ(ends.size(), 4U);
  EXPECT_FALSE(ends[1].exit_code.has_value());
  EXPECT_EQ(ends[1].signal, SIGKILL);
  EXPECT_FALSE(ends[1].killed) << "the pool did not kill it";
  EXPECT_EQ(ends[2].exit_code, 1) << "an exception in a job is an internal error";
  EXPECT_EQ(ends[0].exit_code, 0);
  EXPECT_EQ(ends[3].exit_code, 0);
}

TEST(ProcessPool, AJobPastItsDeadlineIsKilled) {
  std::map<std::size_t, JobEnd> ends;
  PoolCallbacks callbacks;
  callbacks.make_job = [](std::size_t i) {
    PoolJob job;
    job.body = [i] {
      if (i == 0) std::this_thread::sleep_for(std::chrono::seconds(30));
      return 0;
    };
    job.kill_after_seconds = 0.3;
    return job;
  };
  callbacks.on_end = [&](const JobEnd& end) { ends[end.job] = end; };
  run_pool(2, 2, callbacks, nullptr);
  ASSERT_EQ(ends.size(), 2U);
  EXPECT_TRUE(ends[0].killed);
  EXPECT_EQ(ends[0].signal, SIGKILL);
  EXPECT_GE(ends[0].wall_seconds, 0.3);
  EXPECT_LT(ends[0].wall_seconds, 20.0) << "killed near its deadline, not at its end";
  EXPECT_FALSE(ends[1].killed);
  EXPECT_EQ(ends[1].exit_code, 0);
}

// Each job writes when it ran; with 2 workers no three intervals overlap, with 1 none do.
TEST(ProcessPool, AtMostWorkersRunAtOnce) {
  const std::filesystem::path dir = scratch("overlap");
  for (const int workers : {1, 2}) {
    PoolCallbacks callbacks;
    callbacks.make_job = [&](std::size_t i) {
      PoolJob job;
      const std::filesystem::path file = dir / (std::to_string(workers) + "_" + std::to_string(i));
      job.body = [file] {
        using Clock = std::chrono::steady_clock;
        const auto start = Clock::now().time_since_epoch().count();
        std::this_thread::sleep_for(std::chrono::milliseconds(40));
        const auto end = Clock::now().time_since_epoch().count();
        std::ofstream(file) << start << " " << end;
        return 0;
      };
      return job;
    };
    run_pool(6, workers, callbacks, nullptr);
    std::vector<std::pair<long long, int>> events;  // (time, +1 start / -1 end)
    for (int i = 0; i < 6; ++i) {
      std::ifstream in(dir / (std::to_string(workers) + "_" + std::to_string(i)));
      long long start = 0;
      long long end = 0;
      ASSERT_TRUE(in >> start >> end) << "job " << i << " did not run";
      events.emplace_back(start, 1);
      events.emplace_back(end, -1);
    }
    std::sort(events.begin(), events.end());  // at equal times an end (-1) sorts first
    int running = 0;
    int most = 0;
    for (const auto& [time, delta] : events) most = std::max(most, running += delta);
    EXPECT_EQ(most, workers) << "workers " << workers;
  }
}

TEST(ProcessPool, TheInterruptFlagStopsNewJobs) {
  std::atomic<int> flag{0};
  std::vector<std::size_t> ended;
  PoolCallbacks callbacks;
  callbacks.make_job = [](std::size_t) {
    PoolJob job;
    job.body = [] { return 0; };
    return job;
  };
  callbacks.on_end = [&](const JobEnd& end) {
    ended.push_back(end.job);
    flag = SIGINT;
  };
  const PoolSummary summary = run_pool(10, 1, callbacks, &flag);
  EXPECT_TRUE(summary.interrupted);
  EXPECT_EQ(summary.started, 1U);
  EXPECT_EQ(ended, (std::vector<std::size_t>{0}));
}

TEST(ProcessPool, AJobsOutputGoesToItsLog) {
  const std::filesystem::path dir = scratch("log");
  PoolCallbacks callbacks;
  callbacks.make_job = [&](std::size_t) {
    PoolJob job;
    job.body = [] {
      std::printf("to stdout\n");
      std::fprintf(stderr, "to stderr\n");
      return 0;
    };
    job.log_path = (dir / "log.txt").string();
    return job;
  };
  run_pool(1, 1, callbacks, nullptr);
  std::ifstream in(dir / "log.txt");
  std::string text;
  for (std::string line; std::getline(in, line);) text += line + "\n";
  EXPECT_NE(text.find("to stdout"), std::string::npos) << text;
  EXPECT_NE(text.find("to stderr"), std::string::npos) << text;
}

}  // namespace
}  // namespace softplan::sweep
