#pragma once
/// @file
/// What a planner hands to a run's result: milestone ids and roadmap edges, the planner's
/// counters and the controls of a kinodynamic plan. Plain values, no planner behind them.

#include <cstdint>

#include "softplan/geometry/vec3.hpp"

namespace softplan {

/// Index of a roadmap milestone (0 = the start, 1 = the goal when the goal is a point).
using MilestoneId = std::int32_t;

/// An undirected roadmap edge between two milestones.
struct RoadmapEdge {
  MilestoneId a = -1;  ///< the smaller id: a < b
  MilestoneId b = -1;  ///< the larger id
};

/// What the point-robot planner has tried so far (report.json's planning.planner).
struct RoadmapCounters {
  std::int64_t sampler_calls = 0;     ///< valid-state sampler calls (each up to its own attempts)
  std::int64_t milestones_grown = 0;  ///< milestones added by growing the roadmap
  std::int64_t motion_checks = 0;     ///< straight-line edge checks
  std::int64_t rrt_queries = 0;       ///< RRT-Connect queries run
};

/// One force pattern on the whole body: a total force spread by mass, a squeeze across the
/// force's direction, a torque about the centroid.
struct BodyControl {
  Vec3 force;            ///< N
  double squeeze = 0.0;  ///< N, ≥ 0
  Vec3 torque;           ///< N·m
};

/// One control of a kinodynamic plan, held for `steps` propagation steps.
struct ControlStep {
  BodyControl control;  ///< the forces applied
  int steps = 0;        ///< propagation steps it is held for
};

/// Why a kinodynamic planner stopped.
enum class KinodynamicEnd {
  kSolved,       ///< an exact solution: the goal test passed at the end of the last control
  kBudget,       ///< planner.kinodynamic.max_propagations ran out; the closest state is returned
  kDeadline,     ///< the deadline passed; the closest state is returned
  kInterrupted,  ///< the run's interrupt flag was set
};

}  // namespace softplan
