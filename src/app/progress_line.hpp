#pragma once
// A "\r"-refreshed status line on stderr for a planning run on a terminal, at most every 0.25 s
// of wall time.

#include <chrono>

#include "softplan/run/run_observer.hpp"

namespace softplan::app {

// A plain line on stderr at most every 5 s of wall time, for runs whose stderr is not a terminal
// (a log file, a batch job): a long simulation or roadmap growth is never silent.
class ProgressLog final : public run::RunObserver {
 public:
  void on_step(const run::StepRecord& record) override;
  void on_planning(std::size_t milestones) override;

 private:
  using Clock = std::chrono::steady_clock;
  [[nodiscard]] bool due();
  Clock::time_point start_ = Clock::now();
  Clock::time_point last_ = Clock::now();
};

class ProgressLine final : public run::RunObserver {
 public:
  explicit ProgressLine(const Vec3& goal) : goal_(goal) {}
  void on_step(const run::StepRecord& record) override;
  void on_finish(const run::RunResult& result) override;

 private:
  using Clock = std::chrono::steady_clock;
  Vec3 goal_;
  bool shown_ = false;
  Clock::time_point last_;
};

}  // namespace softplan::app
