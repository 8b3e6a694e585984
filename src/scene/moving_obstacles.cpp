#include "scene/moving_obstacles.hpp"

#include <algorithm>
#include <limits>

#include "geometry/generators.hpp"

namespace softplan {
namespace {

Aabb still_bounds(const Obstacle& o) {
  switch (o.kind) {
    case ObstacleKind::kSphere: {
      const Vec3 r{o.radius, o.radius, o.radius};
      return {o.center - r, o.center + r};
    }
    case ObstacleKind::kBox: {
      TriMesh box = make_box(o.half_extents);
      transform_mesh(box, o.rotation, 1.0, o.center);
      return bounding_box(box.vertices);
    }
    case ObstacleKind::kMesh:
      return bounding_box(o.mesh.vertices);
    case ObstacleKind::kPlane:
      break;  // the loader refuses a moving plane; an unbounded box keeps any query honest
  }
  const double big = std::numeric_limits<double>::max();
  return {{-big, -big, -big}, {big, big, big}};
}

// The obstacle's velocity over [t0, t1]: the mean when the interval is not empty.
Vec3 step_velocity(const ObstacleMotion& m, double t0, double t1) {
  if (t1 > t0) return (motion_offset(m, t1) - motion_offset(m, t0)) / (t1 - t0);
  return motion_velocity(m, t1);
}

bool overlap(const Vec3& lo, const Vec3& hi, const Vec3& blo, const Vec3& bhi) {
  return lo.x <= bhi.x && hi.x >= blo.x && lo.y <= bhi.y && hi.y >= blo.y && lo.z <= bhi.z &&
         hi.z >= blo.z;
}

}  // namespace

MovingObstacles::MovingObstacles(const std::vector<Obstacle>& obstacles) {
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    if (!obstacles[i].motion.moving()) continue;
    Obstacle still = obstacles[i];
    still.motion = {};
    Entry e;
    e.index = static_cast<std::int32_t>(i);
    e.motion = obstacles[i].motion;
    e.bounds = still_bounds(still);
    e.field = ObstacleField({still});
    entries_.push_back(std::move(e));
  }
}

bool MovingObstacles::may_reach(const Vec3& lo, const Vec3& hi, double t0, double t1) const {
  for (const Entry& e : entries_) {
    const OffsetRange r = motion_range(e.motion, t0, t1);
    if (overlap(lo, hi, e.bounds.min + r.lo, e.bounds.max + r.hi)) return true;
  }
  return false;
}

void MovingObstacles::contacts(const Vec3& p, double margin, double t, std::vector<MovingHit>& out,
                               double t_before) const {
  std::vector<ObstacleHit> hits;
  for (const Entry& e : entries_) {
    const Vec3 d = motion_offset(e.motion, t);
    hits.clear();
    e.field.contacts(p - d, margin, hits);
    for (ObstacleHit h : hits) {
      h.point += d;
      h.obstacle = e.index;
      h.triangle = -1;  // the entry's own triangle list, meaningless outside it
      out.push_back({h, step_velocity(e.motion, t_before, t)});
    }
  }
}

std::optional<MovingSweepHit> MovingObstacles::sweep(const Vec3& p0, double t0, const Vec3& p1,
                                                     double t1) const {
  std::optional<MovingSweepHit> first;
  for (const Entry& e : entries_) {
    const Vec3 d0 = motion_offset(e.motion, t0);
    const Vec3 d1 = motion_offset(e.motion, t1);
    const Vec3 a = p0 - d0;
    const Vec3 b = p1 - d1;
    const std::optional<ObstacleField::SweepHit> hit = e.field.sweep(a, b);
    if (!hit || (first && hit->t >= first->t)) continue;
    first = MovingSweepHit{hit->t, hit->normal, e.index, step_velocity(e.motion, t0, t1),
                           a + (b - a) * hit->t + d1};
  }
  return first;
}

bool MovingObstacles::inside(std::int32_t obstacle, const Vec3& p, double t) const {
  for (const Entry& e : entries_)
    if (e.index == obstacle) return e.field.inside(0, p - motion_offset(e.motion, t));
  return false;
}

bool MovingObstacles::is_clear(const Vec3& p, double clearance, double t) const {
  return std::all_of(entries_.begin(), entries_.end(), [&](const Entry& e) {
    return e.field.is_clear(p - motion_offset(e.motion, t), clearance);
  });
}

Aabb MovingObstacles::bounds_at(std::size_t k, double t) const {
  const Entry& e = entries_[k];
  const Vec3 d = motion_offset(e.motion, t);
  return {e.bounds.min + d, e.bounds.max + d};
}

}  // namespace softplan
