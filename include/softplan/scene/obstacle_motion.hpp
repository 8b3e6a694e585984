#pragma once
/// @file
/// Prescribed obstacle motion (`motion:` on a box, sphere or mesh obstacle; docs/scene-format.md,
/// "Moving obstacles"): a rigid translation of the obstacle from where the file places it, as a
/// function of the simulator's clock. Rotation is not part of it. SI units: m, s.

#include <vector>

#include "softplan/geometry/vec3.hpp"

namespace softplan {

/// The kind of a prescribed motion: `motion.type` in the scene file.
enum class MotionKind { kNone, kLinear, kOscillate, kKeyframes };
/// @var MotionKind::kNone
/// No `motion` key: the obstacle is static (the default).
//
/// @var MotionKind::kLinear
/// `type: linear`: constant velocity between a start and an end time.
//
/// @var MotionKind::kOscillate
/// `type: oscillate`: a sinusoidal offset.
//
/// @var MotionKind::kKeyframes
/// `type: keyframes`: offsets at given times, linear in between.

/// An obstacle's prescribed translation over time (the `motion:` map of a box, sphere or mesh);
/// only the fields of its kind are used.
struct ObstacleMotion {
  MotionKind kind = MotionKind::kNone;  ///< motion.type; kNone: the obstacle does not move
  /// @name kLinear
  /// kLinear: moves at `velocity` (m/s) from start_time to end_time (s; end_time < 0: forever),
  /// still before and after.
  /// @{
  Vec3 velocity;            ///< motion.velocity, m/s (required for linear)
  double start_time = 0.0;  ///< motion.start_time, s ≥ 0; still at offset 0 before it
  double end_time = -1.0;   ///< motion.end_time, s > start_time; < 0 (absent in the file): forever
  /// @}
  /// @name kOscillate
  /// kOscillate: offset(t) = amplitude · sin(2π t / period + phase).
  /// @{
  Vec3 amplitude;          ///< motion.amplitude, m: the largest offset along each axis (required)
  double period = 1.0;     ///< motion.period, s > 0 (required for oscillate)
  double phase_deg = 0.0;  ///< motion.phase_deg, degrees: the phase at t = 0
  /// @}
  /// @name kKeyframes
  /// kKeyframes: offsets (m) at increasing times (s), linear in between, held before the first
  /// and after the last.
  /// @{
  std::vector<double> times;  ///< motion.times: at least 2, strictly increasing, s
  std::vector<Vec3> offsets;  ///< motion.offsets: one per time, m
  /// @}

  /// Whether there is a motion at all (kind is not kNone).
  [[nodiscard]] bool moving() const { return kind != MotionKind::kNone; }
};

/// The translation at time t (m), and its rate (m/s; right-sided at a keyframe or a linear start).
[[nodiscard]] Vec3 motion_offset(const ObstacleMotion& motion, double t);
/// The rate of motion_offset at time t (s), m/s; right-sided at a keyframe or a linear start.
[[nodiscard]] Vec3 motion_velocity(const ObstacleMotion& motion, double t);

/// The componentwise range of the offset over [t0, t1] (m): lo ≤ offset(t) ≤ hi there. Exact for
/// linear and keyframe motion and for an oscillation shorter than a quarter period (its ends and
/// the one extremum it can hold); the amplitude's box for a longer one.
struct OffsetRange {
  Vec3 lo;  ///< componentwise lower bound of the offset, m
  Vec3 hi;  ///< componentwise upper bound of the offset, m
};
/// The OffsetRange of `motion` over the times [t0, t1] (s; t0 ≤ t1).
[[nodiscard]] OffsetRange motion_range(const ObstacleMotion& motion, double t0, double t1);

}  // namespace softplan
