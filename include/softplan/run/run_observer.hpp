#pragma once
/// @file
/// Observers of a run: told of each recorded state, in order, on the simulation thread.

#include <cstddef>
#include <functional>
#include <span>

#include "softplan/run/step_record.hpp"

namespace softplan::run {

/// An observer of a run (trajectory writer, frame recorder, progress line, user callback): the
/// drivers call it on the simulation thread, in order.
class RunObserver {
 public:
  virtual ~RunObserver() = default;                     ///< destroys the derived observer
  RunObserver() = default;                              ///< for the derived observers' constructors
  RunObserver(const RunObserver&) = delete;             ///< not copyable
  RunObserver& operator=(const RunObserver&) = delete;  ///< not copyable

  /// Each recorded state, record 0 (the initial state) first; the record is valid during the
  /// call only.
  virtual void on_step(const StepRecord& record) = 0;
  /// While the roadmap grows (every few hundred milestones): long growth is not silent.
  virtual void on_planning(std::size_t /*milestones*/) {}
  /// After the last record, with the result (the report is not written yet).
  virtual void on_finish(const RunResult& /*result*/) {}
};

/// A user callback as an observer.
class StepCallback final : public RunObserver {
 public:
  /// An observer that calls `callback` with every record (an empty function: does nothing).
  explicit StepCallback(std::function<void(const StepRecord&)> callback)
      : callback_(std::move(callback)) {}
  /// Calls the callback with `record`.
  void on_step(const StepRecord& record) override {
    if (callback_) callback_(record);
  }

 private:
  std::function<void(const StepRecord&)> callback_;
};

/// The observers a driver tells of each record, in this order; they must outlive the run.
using Observers = std::span<RunObserver* const>;

}  // namespace softplan::run
