#pragma once
// One planar polygon face of a mesh file as triangles. A convex polygon is fanned from its first
// corner; a concave one is ear-clipped in the plane of its Newell normal, so no triangle covers
// the notch (a fan from a reflex corner would). Corners in metres; the triangles keep the
// polygon's winding.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "softplan/geometry/vec3.hpp"

namespace softplan {

// A concave polygon with more corners than this is refused: ear clipping costs up to n^3 and a
// mesh file is untrusted input. Convex polygons of any size are fanned in linear time.
inline constexpr std::size_t kMaxConcavePolygonCorners = 64;

// #corners - 2 triangles as indices into `corners` (#N by 3, N ≥ 3), wound as the polygon is.
// A polygon without area (collinear or repeated corners) is fanned: mesh repair drops its
// zero-area triangles and counts them. Empty when the polygon is concave and has more than
// kMaxConcavePolygonCorners corners.
std::vector<std::array<std::int32_t, 3>> triangulate_polygon(std::span<const Vec3> corners);

// The Newell normal of a polygon: twice its vector area, exact for a planar polygon and the
// least-squares plane normal of a warped one (Newell's method, sum of p_i × p_{i+1}).
Vec3 newell_normal(std::span<const Vec3> corners);

}  // namespace softplan
