#pragma once
// Path followers: how the planner's point path becomes forces on a simulated soft body (the
// original report's "Path Following"). Each follower is a small class behind one interface; it
// only decides the per-node external forces (or the driven node) for the next step.
// follow_segment() runs
// the simulation, watches the material constraints and the goal, and detects stalls — the same
// for every follower.
//
// A path is followed one segment at a time (milestone `from` -> milestone `to`), so the
// planning loop can tell which roadmap edge broke a constraint.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "scene/moving_obstacles.hpp"
#include "scene/obstacle_field.hpp"
#include "sim/body_goal.hpp"
#include "sim/material_monitor.hpp"
#include "sim/soft_body_model.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan {

struct PathSegment {
  Vec3 from;             // m, the milestone the segment starts at
  Vec3 to;               // m, the milestone it ends at
  bool is_last = false;  // `to` is the goal: the segment ends with the goal test, not on arrival
};

// Per-step view the followers get: the centroid and its velocity are mass-weighted.
struct BodyView {
  std::span<const Vec3> positions;   // #V, m
  std::span<const Vec3> velocities;  // #V, m/s
  std::span<const double> masses;    // #V, kg
  double total_mass = 0.0;           // kg
  Vec3 centroid;                     // m
  Vec3 centroid_velocity;            // m/s
};

class Follower {
 public:
  virtual ~Follower() = default;
  Follower() = default;
  Follower(const Follower&) = delete;
  Follower& operator=(const Follower&) = delete;

  [[nodiscard]] virtual FollowerKind kind() const = 0;

  // Starts a segment. Called with the simulator so that the drag follower can pick its node.
  virtual void begin_segment(Simulator& sim, const PathSegment& segment) = 0;

  // Writes this step's external forces (N, #V entries, zeroed by the caller) and/or drives a
  // node through `sim`. dt is the step about to be taken (s).
  virtual void compute(Simulator& sim, const BodyView& body, double dt, std::span<Vec3> forces) = 0;

  // True when an intermediate segment is done (the next milestone may take over). The drag
  // follower is done when its driven point has reached `to`; the force followers when the
  // centroid is within the activation radius of `to` or has passed it.
  [[nodiscard]] virtual bool segment_done(const BodyView& body) const = 0;

  // Stops driving anything (the drag follower releases its node).
  virtual void end_segment(Simulator& sim) = 0;
};

// The followers as parts: one constant table (src/follow/follower.cpp), name -> factory and
// what the follower does to the body. A follower is its class plus one entry there (and its
// name in kFollowerKindNames, which the loader reads).
struct FollowerTraits {
  bool drives_node = false;      // moves one node kinematically (Simulator::drive_node)
  bool pulls_each_node = false;  // pulls every node toward the target (deforms the body)
};
struct FollowerEntry {
  std::string_view name;  // follower.type, as the scene file spells it
  FollowerKind id;
  FollowerTraits traits;
  std::unique_ptr<Follower> (*make)(const FollowerSettings& settings);
};
[[nodiscard]] std::span<const FollowerEntry> builtin_followers();
// The entry of `id` (hybrid for an id the table does not hold).
[[nodiscard]] const FollowerEntry& builtin_follower(FollowerKind id);

// The follower of settings.kind (builtin_follower(kind).make).
std::unique_ptr<Follower> make_follower(const FollowerSettings& settings);

// Ends a follower that makes no progress: progress is a distance that should shrink (to the
// segment's end, or to the goal); when it has not shrunk by `distance` within `time` seconds,
// the follower is stalled.
class StallDetector {
 public:
  StallDetector(double time, double distance) : time_(time), distance_(distance) {}
  void reset() { started_ = false; }
  // Returns true when stalled.
  bool update(double now, double remaining);

 private:
  double time_;
  double distance_;
  bool started_ = false;
  double ref_time_ = 0.0;
  double ref_remaining_ = 0.0;
};

enum class SegmentOutcome {
  kArrived,      // intermediate segment done
  kGoalReached,  // the goal test passed (any segment may reach it)
  kViolated,     // a material constraint broke, or a node tunnelled (SegmentResult::violation)
  kStalled,      // no progress within the stall time
  kUnstable,     // the simulator reported numerical trouble
  kTimeUp,       // simulated time reached the limit
  kStopped,      // FollowLimits::stop said so (wall-clock budget, interrupt)
};

struct FollowLimits {
  double assist_force = 0.0;  // N, follower.force: the orientation assist's scale (0: none)
  MaterialLimits material;
  bool check_material = true;  // false while driving back to a milestone (a step in which a
                               // node tunnelled still ends the segment: kViolated, kTunnelled)
  // When set, every step's node segments are swept against these obstacles
  // (measure_penetration, `penetration_margin` its margin) into SegmentResult::reading.penetration,
  // and a node that tunnelled is a violation (kTunnelled). Null: no penetration is measured.
  const ObstacleField* obstacles = nullptr;
  const MovingObstacles* moving = nullptr;  // with `obstacles`: judged in their frames too
  double penetration_margin = 0.0;          // m
  // The scene's soft obstacles, whose limits judge the simulator's (SoftWorldWatch) while
  // check_material is on; a node that crossed a soft surface is a violation (kTunnelled) either
  // way. Ignored for a simulator without soft obstacles.
  std::span<const SoftObstacle> soft_obstacles;
  double max_time = 5.0;          // s, absolute simulated time at which following stops
  double stall_time = 3.0;        // s
  double stall_distance = 0.01;   // m
  double arrive_tolerance = 0.0;  // m; > 0: a segment also ends when the centroid is this close
                                  // to `to` (used when driving back to a milestone)
  std::function<bool()> stop;     // polled before every step; true ends the segment (kStopped)
};

// The followers' orientation assist (task.goal_orientation): on the last segment, within this
// many body radii of the goal, a torque turns the body axis toward the goal direction
// (orientation_torque).
inline constexpr double kOrientationAssistRadii = 3.0;

// The assist's torque (N·m): a critically damped rotational spring, τ = K (a × t) − C ω with
// K = force · R (the follower's force at the body's bounding radius R), C = 2 √(K I) for the
// isotropic I of add_torque, a the current body axis, t the goal direction (flipped toward a for
// a symmetric axis) and ω the body's angular velocity.
[[nodiscard]] Vec3 orientation_torque(const GoalOrientation& orientation,
                                      const SoftBodyModel& model, std::span<const Vec3> positions,
                                      std::span<const Vec3> velocities, const Vec3& centroid,
                                      double force);

struct SegmentResult {
  SegmentOutcome outcome = SegmentOutcome::kArrived;
  MaterialViolation violation = MaterialViolation::kNone;
  MaterialReading reading;  // at the end (at the violation when kViolated)
  Vec3 centroid;            // m, at the end
  std::int64_t steps = 0;   // steps taken in this segment
};

// Called after every step with the reading of that step (trajectory output, progress line).
using StepObserver = std::function<void(const Simulator&, const MaterialReading&)>;

// Steps `sim` with `follower` on `segment` until one of the SegmentOutcome conditions. The
// material reading is measure_material() on the backend's positions every step, with the step's
// measure_penetration() when FollowLimits::obstacles is set.
SegmentResult follow_segment(Simulator& sim, Follower& follower, const PathSegment& segment,
                             const GoalSpec& goal, const FollowLimits& limits, double dt,
                             const StepObserver& observer = {});

}  // namespace softplan
