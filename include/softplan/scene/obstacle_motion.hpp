#pragma once
/// @file
/// Prescribed obstacle motion (`motion:` on a box, sphere or mesh obstacle; docs/scene-format.md,
/// "Moving obstacles"): a rigid translation of the obstacle from where the file places it, as a
/// function of the simulator's clock. Rotation is not part of it. SI units: m, s.

#include <vector>

#include "softplan/geometry/vec3.hpp"

namespace softplan {

enum class MotionKind { kNone, kLinear, kOscillate, kKeyframes };

struct ObstacleMotion {
  MotionKind kind = MotionKind::kNone;
  /// kLinear: moves at `velocity` (m/s) from start_time to end_time (s; end_time < 0: forever),
  /// still before and after.
  Vec3 velocity;
  double start_time = 0.0;
  double end_time = -1.0;
  /// kOscillate: offset(t) = amplitude · sin(2π t / period + phase).
  Vec3 amplitude;  ///< m
  double period = 1.0;
  double phase_deg = 0.0;
  /// kKeyframes: offsets (m) at increasing times (s), linear in between, held before the first
  /// and after the last.
  std::vector<double> times;
  std::vector<Vec3> offsets;

  [[nodiscard]] bool moving() const { return kind != MotionKind::kNone; }
};

/// The translation at time t (m), and its rate (m/s; right-sided at a keyframe or a linear start).
[[nodiscard]] Vec3 motion_offset(const ObstacleMotion& motion, double t);
[[nodiscard]] Vec3 motion_velocity(const ObstacleMotion& motion, double t);

/// The componentwise range of the offset over [t0, t1] (m): lo ≤ offset(t) ≤ hi there. Exact for
/// linear and keyframe motion and for an oscillation shorter than a quarter period (its ends and
/// the one extremum it can hold); the amplitude's box for a longer one.
struct OffsetRange {
  Vec3 lo;
  Vec3 hi;
};
[[nodiscard]] OffsetRange motion_range(const ObstacleMotion& motion, double t0, double t1);

}  // namespace softplan
