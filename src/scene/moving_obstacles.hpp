#pragma once
// MovingObstacles: the obstacles of a scene that have a `motion` (obstacle_motion.hpp), each in
// its own ObstacleField at the pose the file gives it, queried in the obstacle's frame: a point p
// at time t is looked up as p − offset(t) and the answer moved back. Everything here is the
// relative frame the contacts, the sweeps and the monitor need: a node's step x0 (at t0) → x1
// (at t1) against an obstacle is the segment x0 − offset(t0) → x1 − offset(t1) against the still
// obstacle. The static obstacles stay in the scene's ObstacleField, which leaves these out.

#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "scene/obstacle_field.hpp"
#include "softplan/scene/scene.hpp"

namespace softplan {

struct MovingHit {
  ObstacleHit hit;  // at time t, in world coordinates; hit.obstacle is the scene index
  Vec3 velocity;    // m/s, the obstacle's at t
};

struct MovingSweepHit {
  double t = 0.0;              // fraction of the step, [0, 1]
  Vec3 normal;                 // unit, facing the side the node came from
  std::int32_t obstacle = -1;  // scene index
  Vec3 velocity;               // m/s, the obstacle's mean over the step
  Vec3 point;                  // m, where the node meets the surface, at the step's end
};

class MovingObstacles {
 public:
  MovingObstacles() = default;
  explicit MovingObstacles(const std::vector<Obstacle>& obstacles);

  [[nodiscard]] bool empty() const { return entries_.empty(); }
  [[nodiscard]] std::size_t size() const { return entries_.size(); }
  [[nodiscard]] std::int32_t scene_index(std::size_t k) const { return entries_[k].index; }
  [[nodiscard]] const ObstacleMotion& motion(std::size_t k) const { return entries_[k].motion; }

  // Whether anything of the set can reach the box [lo, hi] during [t0, t1] (a cheap broadphase:
  // each obstacle's bounds swept over its offset range).
  [[nodiscard]] bool may_reach(const Vec3& lo, const Vec3& hi, double t0, double t1) const;

  // Every moving obstacle whose surface is within `margin` of p at time t (or that contains p).
  // Appends to `out`. The velocity is the step's mean, (offset(t) − offset(t_before)) /
  // (t − t_before), when t_before < t (a step across a keyframe or a linear end_time moves the
  // obstacle by exactly that), else (no step: NaN) the motion's rate at t.
  void contacts(const Vec3& p, double margin, double t, std::vector<MovingHit>& out,
                double t_before = std::numeric_limits<double>::quiet_NaN()) const;

  // The first obstacle the node's step p0 (at t0) → p1 (at t1) enters, in the relative frame.
  [[nodiscard]] std::optional<MovingSweepHit> sweep(const Vec3& p0, double t0, const Vec3& p1,
                                                    double t1) const;

  // Whether p is inside scene obstacle `obstacle` at time t (false for one not in the set).
  [[nodiscard]] bool inside(std::int32_t obstacle, const Vec3& p, double t) const;

  // True when p is at least `clearance` from every moving obstacle at time t and outside them.
  [[nodiscard]] bool is_clear(const Vec3& p, double clearance, double t) const;

  // Obstacle k's bounds at time t (m).
  [[nodiscard]] Aabb bounds_at(std::size_t k, double t) const;

 private:
  struct Entry {
    std::int32_t index = -1;
    ObstacleMotion motion;
    ObstacleField field;  // the obstacle alone, still, at its file pose
    Aabb bounds;          // of the still obstacle
  };
  std::vector<Entry> entries_;
};

}  // namespace softplan
