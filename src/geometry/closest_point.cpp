#include "geometry/closest_point.hpp"

#include <algorithm>
#include <cmath>

namespace softplan {

Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  // Ericson 5.1.5: classify p against the Voronoi regions of vertices, edges and face.
  const Vec3 ab = b - a;
  const Vec3 ac = c - a;
  const Vec3 ap = p - a;
  const double d1 = dot(ab, ap);
  const double d2 = dot(ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp);
  const double d4 = dot(ac, bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + ab * (d1 / (d1 - d3));
  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp);
  const double d6 = dot(ac, cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

SegmentPair closest_points_between_segments(const Vec3& p0, const Vec3& p1, const Vec3& q0,
                                            const Vec3& q1) {
  // Ericson 5.1.9, with the degenerate (point) cases handled first.
  constexpr double kEps = 1e-300;
  const Vec3 d1 = p1 - p0;
  const Vec3 d2 = q1 - q0;
  const Vec3 r = p0 - q0;
  const double a = dot(d1, d1);
  const double e = dot(d2, d2);
  const double f = dot(d2, r);
  double s = 0.0;
  double t = 0.0;
  if (a <= kEps && e <= kEps) {
    s = t = 0.0;
  } else if (a <= kEps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = dot(d1, r);
    if (e <= kEps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = dot(d1, d2);
      const double denom = a * e - b * b;  // >= 0; zero when parallel
      s = denom > 0.0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return {s, t, p0 + d1 * s, q0 + d2 * t};
}

std::optional<double> segment_triangle_intersection(const Vec3& p0, const Vec3& p1, const Vec3& a,
                                                    const Vec3& b, const Vec3& c) {
  // Möller–Trumbore on the ray p0 + t·(p1 − p0), accepted for t in [0, 1], either face side.
  const Vec3 dir = p1 - p0;
  const Vec3 e1 = b - a;
  const Vec3 e2 = c - a;
  const Vec3 pv = cross(dir, e2);
  const double det = dot(e1, pv);
  const double scale = norm(e1) * norm(e2) * norm(dir);
  if (std::abs(det) <= 1e-14 * scale) return std::nullopt;  // parallel to the plane
  const double inv = 1.0 / det;
  const Vec3 tv = p0 - a;
  const double u = dot(tv, pv) * inv;
  if (u < 0.0 || u > 1.0) return std::nullopt;
  const Vec3 qv = cross(tv, e1);
  const double v = dot(dir, qv) * inv;
  if (v < 0.0 || u + v > 1.0) return std::nullopt;
  const double t = dot(e2, qv) * inv;
  if (t < 0.0 || t > 1.0) return std::nullopt;
  return t;
}

SurfacePoint closest_point_on_box(const Vec3& p, const OrientedBox& box) {
  const Mat3 to_local = box.rotation.transposed();
  const Vec3 q = to_local * (p - box.center);
  const Vec3& h = box.half_extents;
  const Vec3 clamped{std::clamp(q.x, -h.x, h.x), std::clamp(q.y, -h.y, h.y),
                     std::clamp(q.z, -h.z, h.z)};
  SurfacePoint out;
  if (clamped != q) {
    const Vec3 diff = q - clamped;
    const double d = norm(diff);
    out.signed_distance = d;
    out.point = box.rotation * clamped + box.center;
    out.normal = box.rotation * (diff / d);
    return out;
  }
  // Inside: leave through the nearest face.
  int axis = 0;
  double best = h.x - std::abs(q.x);
  for (int i = 1; i < 3; ++i) {
    const double depth = h[i] - std::abs(q[i]);
    if (depth < best) {
      best = depth;
      axis = i;
    }
  }
  Vec3 local_normal;
  local_normal[axis] = q[axis] >= 0.0 ? 1.0 : -1.0;
  Vec3 surface = q;
  surface[axis] = local_normal[axis] * h[axis];
  out.signed_distance = -best;
  out.point = box.rotation * surface + box.center;
  out.normal = box.rotation * local_normal;
  return out;
}

bool plane_barycentric(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c,
                       std::array<double, 3>& w) {
  const Vec3 e0 = b - a;
  const Vec3 e1 = c - a;
  const Vec3 d = p - a;
  const double d00 = dot(e0, e0);
  const double d01 = dot(e0, e1);
  const double d11 = dot(e1, e1);
  const double d20 = dot(d, e0);
  const double d21 = dot(d, e1);
  const double det = d00 * d11 - d01 * d01;
  if (!(det > 0.0)) return false;
  const double v = (d11 * d20 - d01 * d21) / det;
  const double u = (d00 * d21 - d01 * d20) / det;
  w = {1.0 - v - u, v, u};
  return true;
}

}  // namespace softplan
