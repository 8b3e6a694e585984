#pragma once
// Internal to the run layer: turns the simulator's state into a StepRecord once per step,
// keeps the run's extremes and hands the record to the observers.

#include <cstdint>
#include <vector>

#include "follow/soft_world_watch.hpp"
#include "sim/material_monitor.hpp"
#include "softplan/run/run_context.hpp"
#include "softplan/run/run_observer.hpp"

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
      : context_(context),
        observers_(observers),
        stats_(stats),
        world_(context.scene().soft_obstacles, context.scene().simulation.contact_margin) {}

  // Records the simulator's current state at the run clock; `reading` is the material monitor's
  // measure of these positions, its penetration that of the step just taken (measured once by
  // whoever stepped: follow_segment with FollowLimits::obstacles).
  void record(const MaterialReading& reading, const SegmentInfo& segment = {},
              const PlanView& plan = {});
  // Same, measuring here: the material state, and the penetration of the step from the positions
  // of the previous record() call when the simulator took exactly one step since (a free run);
  // of the state alone otherwise (the first record, a restored snapshot).
  void record(const SegmentInfo& segment = {}, const PlanView& plan = {});

  // The roadmap's size while it grows, to every observer.
  void planning(std::size_t milestones);

  // Adds the warnings only the whole run shows (sub-stepping), then tells the observers.
  void finish(RunResult& result);

 private:
  RunContext& context_;
  Observers observers_;
  RunStats& stats_;
  std::vector<Vec3> previous_;           // positions at the last record() call
  std::int64_t previous_step_ = -1;      // the simulator's step count then
  double previous_time_ = 0.0;           // the simulator's clock then (s)
  std::vector<std::uint8_t> tunnelled_;  // per node: tunnelled at least once in the run
  PenetrationScratch scratch_;
  // The soft obstacles (a world with any): measured here when the reading does not hold them.
  SoftWorldWatch world_;
  std::vector<SoftObstacleReading> world_readings_;
  std::vector<SoftObstacleState> world_states_;  // StepRecord::soft_obstacles of the last record
  // Per obstacle, the lowest elastic energy it has held so far (J): energy_absorbed is the largest
  // rise above it.
  std::vector<double> energy_floor_;

  // Each soft obstacle's extremes (RunStats::soft_obstacles) with this state's readings.
  // Also fills world_states_.
  void world_extremes(const MaterialReading& reading);
  // A volumetric body's worst elements (RunStats::max_principal_strain, min_element_volume_ratio)
  // with this state's reading (the first reading sets them).
  void element_extremes(const MaterialReading& reading);
};

}  // namespace softplan::run
