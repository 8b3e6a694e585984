#pragma once
// Kinodynamic planning with the simulator in the loop (planner.type kinodynamic_rrt | sst |
// kpiece: OMPL's control-based RRT, SST and KPIECE1; docs/planning.md, "Physics in the loop").
//
// The planning state is a compact description of the body — its mass centroid (m) and mean
// velocity (m/s) — plus a handle to the full simulator snapshot it was reached in. A control is
// a force pattern (BodyControl) held for a whole number of propagation steps; propagating a
// state restores its snapshot and runs the scene's own backend, watching every simulator step
// with the material monitor, the honest penetration measure and the goal test. A step that
// breaks a material limit, tunnels, leaves the world bounds, runs past simulation.max_time or
// makes the simulator unstable ends the motion there: the states before it stay valid.
//
// The result is a control sequence (ControlStep): replaying it from the start snapshot on the
// same backend reproduces the planned states bit for bit (snapshots restore exactly; the forces
// are a function of the state). Deterministic for a seed unless a wall-clock deadline or an
// interrupt ends planning first. OMPL headers stay in src/plan.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "plan/roadmap.hpp"
#include "scene/moving_obstacles.hpp"
#include "scene/obstacle_field.hpp"
#include "sim/body_goal.hpp"
#include "sim/material_monitor.hpp"
#include "sim/soft_body_model.hpp"
#include "softplan/plan/plan_records.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan {

// Adds the control's per-node forces for the body at `positions` (#V, m) to `forces` (#V, N).
void add_control_forces(const SoftBodyModel& model, std::span<const Vec3> positions,
                        const BodyControl& control, std::span<Vec3> forces);

struct KinodynamicProblem {
  PlannerKind kind = PlannerKind::kKinodynamicRrt;  // traits.kinodynamic in the registry
  KinodynamicSettings settings;                     // max_force resolved (> 0)
  const ObstacleField* obstacles = nullptr;         // for the penetration measure; may be null
  const MovingObstacles* moving = nullptr;          // the same for the moving ones; may be null
  GoalSpec goal;
  MaterialLimits limits;
  double penetration_margin = 0.0;  // m, simulation.contact_margin
  Aabb bounds;                      // the centroid stays inside
  double dt = 0.0;                  // s, the simulator step
  double max_time = 0.0;            // s on the simulator's clock: a state past it is invalid
  unsigned seed = 1;
};

// Simulator steps in one propagation step: step_duration / dt, rounded, at least 1.
[[nodiscard]] int sim_steps_per_step(const KinodynamicSettings& settings, double dt);

struct KinodynamicPlan {
  KinodynamicEnd end = KinodynamicEnd::kBudget;
  std::vector<ControlStep> controls;  // from the start state; empty when no motion was kept
  int sim_steps_per_step = 1;
  // m, the planner's goal cost at the end of the plan: GoalReading::distance plus, with an
  // orientation goal, the arc the bounding radius sweeps over the orientation error.
  double goal_distance = 0.0;
  std::int64_t propagations = 0;          // propagation steps run (each restores or continues)
  std::int64_t invalid_propagations = 0;  // ... that ended at a broken limit
  std::int64_t restores = 0;              // snapshot restores (a continued chain needs none)
  std::int64_t sim_steps = 0;             // simulator steps taken while planning
  std::size_t tree_states = 0;            // states the planner kept
  std::size_t peak_snapshots = 0;         // snapshots alive at once, at most
  double seconds = 0.0;                   // wall time
  [[nodiscard]] bool solved() const { return end == KinodynamicEnd::kSolved; }
  [[nodiscard]] double duration(double dt) const;  // s of simulated time the controls take
};

// Plans from the simulator's current state (its snapshot is the start). Leaves the simulator at
// an arbitrary explored state: the caller restores the start to replay the plan.
[[nodiscard]] KinodynamicPlan plan_kinodynamic(const KinodynamicProblem& problem, Simulator& sim,
                                               const PlanningStop& stop = {});

}  // namespace softplan
