#include "softplan/scene/obstacle_motion.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace softplan {
namespace {

double omega(const ObstacleMotion& m) { return 2.0 * std::numbers::pi / m.period; }
double phase(const ObstacleMotion& m) { return m.phase_deg * std::numbers::pi / 180.0; }

// Index k of the keyframe segment [times[k], times[k+1]) that holds t; -1 before the first.
std::ptrdiff_t keyframe_segment(const ObstacleMotion& m, double t) {
  const auto it = std::upper_bound(m.times.begin(), m.times.end(), t);
  return static_cast<std::ptrdiff_t>(it - m.times.begin()) - 1;
}

void widen(OffsetRange& r, const Vec3& p) {
  r.lo = component_min(r.lo, p);
  r.hi = component_max(r.hi, p);
}

}  // namespace

Vec3 motion_offset(const ObstacleMotion& m, double t) {
  switch (m.kind) {
    case MotionKind::kNone:
      break;
    case MotionKind::kLinear: {
      const double end = m.end_time < 0.0 ? t : std::min(t, m.end_time);
      return m.velocity * std::max(0.0, end - m.start_time);
    }
    case MotionKind::kOscillate:
      return m.amplitude * std::sin(omega(m) * t + phase(m));
    case MotionKind::kKeyframes: {
      if (m.times.empty()) break;
      const std::ptrdiff_t k = keyframe_segment(m, t);
      if (k < 0) return m.offsets.front();
      const auto i = static_cast<std::size_t>(k);
      if (i + 1 >= m.times.size()) return m.offsets.back();
      const double s = (t - m.times[i]) / (m.times[i + 1] - m.times[i]);
      return m.offsets[i] + (m.offsets[i + 1] - m.offsets[i]) * s;
    }
  }
  return {};
}

Vec3 motion_velocity(const ObstacleMotion& m, double t) {
  switch (m.kind) {
    case MotionKind::kNone:
      break;
    case MotionKind::kLinear:
      return t >= m.start_time && (m.end_time < 0.0 || t < m.end_time) ? m.velocity : Vec3{};
    case MotionKind::kOscillate:
      return m.amplitude * (omega(m) * std::cos(omega(m) * t + phase(m)));
    case MotionKind::kKeyframes: {
      const std::ptrdiff_t k = keyframe_segment(m, t);
      if (k < 0) break;
      const auto i = static_cast<std::size_t>(k);
      if (i + 1 >= m.times.size()) break;
      return (m.offsets[i + 1] - m.offsets[i]) / (m.times[i + 1] - m.times[i]);
    }
  }
  return {};
}

OffsetRange motion_range(const ObstacleMotion& m, double t0, double t1) {
  if (t1 < t0) std::swap(t0, t1);
  OffsetRange r{motion_offset(m, t0), motion_offset(m, t0)};
  widen(r, motion_offset(m, t1));
  switch (m.kind) {
    case MotionKind::kNone:
    case MotionKind::kLinear:  // monotone between its ends
      break;
    case MotionKind::kKeyframes:
      for (std::size_t i = 0; i < m.times.size(); ++i)
        if (m.times[i] > t0 && m.times[i] < t1) widen(r, m.offsets[i]);
      break;
    case MotionKind::kOscillate: {
      if ((t1 - t0) * 4.0 >= m.period) {
        widen(r, m.amplitude);
        widen(r, -m.amplitude);
        break;
      }
      // Less than a quarter period holds at most one extremum: where sin' = 0 inside.
      const double w = omega(m);
      const double first = std::ceil(((w * t0 + phase(m)) / std::numbers::pi) - 0.5);
      const double x = (first + 0.5) * std::numbers::pi;  // w t + phase at the extremum
      const double t = (x - phase(m)) / w;
      if (t > t0 && t < t1) widen(r, motion_offset(m, t));
      break;
    }
  }
  return r;
}

}  // namespace softplan
