#pragma once
// Exact closest-point and intersection queries between primitives (Ericson, Real-Time Collision
// Detection, ch. 5). Used by contacts and by the planner's clearance checks.

#include <array>
#include <optional>

#include "softplan/geometry/mat3.hpp"
#include "softplan/geometry/vec3.hpp"

namespace softplan {

// Closest point to p on triangle (a, b, c).
Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

// Barycentric weights (of a, b, c) of p's projection onto the plane of the triangle (a, b, c):
// they sum to 1 and are all ≥ 0 exactly when the projection lies inside it. False (w untouched)
// for a degenerate triangle.
bool plane_barycentric(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c,
                       std::array<double, 3>& w);

struct SegmentPair {
  double s = 0.0;  // parameter on the first segment, [0, 1]
  double t = 0.0;  // parameter on the second segment, [0, 1]
  Vec3 on_first;
  Vec3 on_second;
};
// Closest points between segments [p0, p1] and [q0, q1]; robust to parallel and degenerate ones.
SegmentPair closest_points_between_segments(const Vec3& p0, const Vec3& p1, const Vec3& q0,
                                            const Vec3& q1);

// First parameter t in [0, 1] at which segment p0 + t (p1 − p0) meets triangle (a, b, c), either
// side; nullopt if it does not.
std::optional<double> segment_triangle_intersection(const Vec3& p0, const Vec3& p1, const Vec3& a,
                                                    const Vec3& b, const Vec3& c);

// Oriented box: centre, half extents, rotation (box frame -> world).
struct OrientedBox {
  Vec3 center;
  Vec3 half_extents;
  Mat3 rotation;
};

// Signed distance from p to the box surface (negative inside) with the closest surface point and
// the outward normal there (for an inside point, the normal of the nearest face).
struct SurfacePoint {
  double signed_distance = 0.0;
  Vec3 point;
  Vec3 normal;
};
SurfacePoint closest_point_on_box(const Vec3& p, const OrientedBox& box);

}  // namespace softplan
