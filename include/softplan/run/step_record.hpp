#pragma once
/// @file
/// StepRecord: one recorded state of a run, measured once and handed to every observer (the
/// trajectory writer, the frame recorder, the progress line, user callbacks). Record 0 is the
/// state before the first step.

#include <cstdint>
#include <span>
#include <vector>

#include "softplan/plan/plan_records.hpp"
#include "softplan/run/run_result.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan {
class Roadmap;
}  // namespace softplan

namespace softplan::run {

/// The planner's state at a step (the roadmap overlay of `--frames`). Valid during the call only.
struct PlanView {
  const Roadmap* roadmap = nullptr;  ///< the roadmap as it stands; nullptr: no planning (free run)
  const std::vector<MilestoneId>* path = nullptr;           ///< the current planned path
  const std::vector<RemovedEdge>* removed_edges = nullptr;  ///< so far
                                                            ///< (the failed segments)
};

/// One soft obstacle at a recorded state (StepRecord::soft_obstacles), measured from its node
/// positions like the body (the same for every backend).
struct SoftObstacleState {
  Vec3 centroid;                   ///< m, mass-weighted
  double volume_ratio = 1.0;       ///< V / V0 (1 for a sheet: it encloses nothing)
  double max_spring_strain = 0.0;  ///< max over its structural springs of (L − L0)/L0
  double max_displacement = 0.0;   ///< m, its farthest node from its rest position
  double elastic_energy = 0.0;  ///< J, Σ ½ k (L − L0)² over its springs + gas work nRT ln(V0/V)
};

/// One recorded state of a run (see the file comment), in SI units; valid during the observer's
/// call only (sim and plan point into the run).
struct StepRecord {
  std::int64_t index = 0;            ///< 0 = the initial state, then one per step
  double time = 0.0;                 ///< s, the run clock (cumulative across snapshot restores)
  Vec3 centroid;                     ///< m, mass-weighted
  double volume_ratio = 1.0;         ///< V / V0 of the body now
  double max_spring_strain = 0.0;    ///< max over structural springs of (L − L0)/L0
  std::int32_t contacts = 0;         ///< vertex + edge contacts of the last step
  double kinetic_energy = 0.0;       ///< J, the whole body's
  double max_penetration = 0.0;      ///< m, the step's honest penetration (measure_penetration):
                                     ///< the deepest node inside an obstacle, or past the face it
                                     ///< entered
  std::int32_t tunnelled_nodes = 0;  ///< nodes that tunnelled through an obstacle in this step
  /// @name Segment
  /// Planning runs: the segment being followed (or driven back along); -1 when none.
  /// @{
  MilestoneId segment_from = -1;  ///< the segment's start milestone; -1: none
  MilestoneId segment_to = -1;    ///< the segment's end milestone; -1: none
  /// @}
  bool returning = false;          ///< driving back to a milestone after a broken segment
  int replans = 0;                 ///< replans so far in the run (failed segments)
  const Simulator* sim = nullptr;  ///< the body at this state (positions for frames)
  PlanView plan;                   ///< roadmap == nullptr in free runs and in record 0
  /// Each soft obstacle now, in scene order (Simulator::soft_obstacle_positions for its nodes);
  /// empty in a world without soft obstacles.
  std::span<const SoftObstacleState> soft_obstacles;
};

}  // namespace softplan::run
