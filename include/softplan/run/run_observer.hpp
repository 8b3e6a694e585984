#pragma once
/// @file
/// Observers of a run: told of each recorded state, in order, on the simulation thread.

#include <cstddef>
#include <functional>
#include <span>

#include "softplan/run/step_record.hpp"

namespace softplan::run {

class RunObserver {
 public:
  virtual ~RunObserver() = default;
  RunObserver() = default;
  RunObserver(const RunObserver&) = delete;
  RunObserver& operator=(const RunObserver&) = delete;

  virtual void on_step(const StepRecord& record) = 0;
  /// While the roadmap grows (every few hundred milestones): long growth is not silent.
  virtual void on_planning(std::size_t /*milestones*/) {}
  /// After the last record, with the result (the report is not written yet).
  virtual void on_finish(const RunResult& /*result*/) {}
};

/// A user callback as an observer.
class StepCallback final : public RunObserver {
 public:
  explicit StepCallback(std::function<void(const StepRecord&)> callback)
      : callback_(std::move(callback)) {}
  void on_step(const StepRecord& record) override {
    if (callback_) callback_(record);
  }

 private:
  std::function<void(const StepRecord&)> callback_;
};

using Observers = std::span<RunObserver* const>;

}  // namespace softplan::run
