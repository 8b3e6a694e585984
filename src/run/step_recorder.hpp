#pragma once
// Internal to the run layer: turns the simulator's state into a StepRecord once per step,
// keeps the run's extremes and hands the record to the observers.

#include "softplan/run/run_context.hpp"
#include "softplan/run/run_observer.hpp"
#include "softplan/sim/material_monitor.hpp"

namespace softplan::run {

// The planner's part of a record.
struct SegmentInfo {
  MilestoneId from = -1;
  MilestoneId to = -1;
  bool returning = false;
  int replans = 0;
};

class StepRecorder {
 public:
  StepRecorder(RunContext& context, Observers observers, RunStats& stats)
      : context_(context), observers_(observers), stats_(stats) {}

  // Records the simulator's current state at the run clock; `reading` is the material monitor's
  // measure of these positions (taken once by whoever stepped).
  void record(const MaterialReading& reading, const SegmentInfo& segment = {},
              const PlanView& plan = {});
  // Same, measuring the material state here.
  void record(const SegmentInfo& segment = {}, const PlanView& plan = {});

  // The roadmap's size while it grows, to every observer.
  void planning(std::size_t milestones);

  void finish(const RunResult& result);

 private:
  RunContext& context_;
  Observers observers_;
  RunStats& stats_;
};

}  // namespace softplan::run
