#pragma once
// A "\r"-refreshed status line on stderr for a planning run on a terminal, at most every 0.25 s
// of wall time.

#include <chrono>

#include "softplan/run/run_observer.hpp"

namespace softplan::app {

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
