#pragma once
// Measures of triangle meshes. Lengths in m, areas in m², volumes in m³.

#include <span>

#include "softplan/geometry/tri_mesh.hpp"

namespace softplan {

// Signed enclosed volume by the divergence theorem, V = (1/6) Σ_f x_a · (x_b × x_c).
// Positive for an outward-wound closed mesh, translation invariant: summed about a vertex of the
// mesh, so its rounding error scales with the mesh's size, not with its distance from the origin.
double signed_volume(std::span<const Vec3> vertices, std::span<const Face> faces);
inline double signed_volume(const TriMesh& m) { return signed_volume(m.vertices, m.faces); }

// The original report's cheap volume: the axis-aligned ellipsoid inscribed in the vertices'
// bounding box (semi-axes = half the box extents), (4/3)·π·a·b·c. Exact for an axis-aligned
// ellipsoid; blind to dents and wrong for non-convex bodies.
double bounding_ellipsoid_volume(std::span<const Vec3> vertices);

// Triangle area ½|(b − a) × (c − a)|: the reference.
double triangle_area(const Vec3& a, const Vec3& b, const Vec3& c);
// Heron from side lengths with Kahan's ordering (sides sorted a ≥ b ≥ c, parentheses as in
// A = ¼√((a+(b+c))(c−(a−b))(c+(a−b))(a+(b−c)))): accurate on needle triangles.
double triangle_area_heron_stable(double a, double b, double c);
// Textbook Heron, √(s(s−a)(s−b)(s−c)): kept to show where it fails.
double triangle_area_heron_naive(double a, double b, double c);
// Outward unit normal of a CCW triangle; zero for a degenerate one.
Vec3 triangle_normal(const Vec3& a, const Vec3& b, const Vec3& c);
// Area vector A·n̂ = ½ (b − a) × (c − a).
Vec3 triangle_area_vector(const Vec3& a, const Vec3& b, const Vec3& c);

double surface_area(std::span<const Vec3> vertices, std::span<const Face> faces);
inline double surface_area(const TriMesh& m) { return surface_area(m.vertices, m.faces); }

}  // namespace softplan
