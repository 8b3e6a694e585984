#include "geometry/measures.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace softplan {

double signed_volume(std::span<const Vec3> x, std::span<const Face> faces) {
  // Divergence theorem: each face spans a signed tetrahedron with a common apex. The apex is a
  // vertex of the mesh, not the origin: far from the origin (survey or CAD coordinates) the terms
  // about the origin are |x|² times larger than the volume and cancel to noise.
  if (faces.empty()) return 0.0;
  const Vec3 apex = x[faces.front()[0]];
  double six_v = 0.0;
  for (const Face& f : faces) six_v += dot(x[f[0]] - apex, cross(x[f[1]] - apex, x[f[2]] - apex));
  return six_v / 6.0;
}

double bounding_ellipsoid_volume(std::span<const Vec3> x) {
  if (x.empty()) return 0.0;
  Vec3 lo = x.front();
  Vec3 hi = x.front();
  for (const Vec3& p : x) {
    lo = component_min(lo, p);
    hi = component_max(hi, p);
  }
  const Vec3 semi = (hi - lo) * 0.5;
  return 4.0 / 3.0 * std::numbers::pi * semi.x * semi.y * semi.z;
}

Vec3 triangle_area_vector(const Vec3& a, const Vec3& b, const Vec3& c) {
  return cross(b - a, c - a) * 0.5;
}

double triangle_area(const Vec3& a, const Vec3& b, const Vec3& c) {
  return norm(triangle_area_vector(a, b, c));
}

Vec3 triangle_normal(const Vec3& a, const Vec3& b, const Vec3& c) {
  return normalized(cross(b - a, c - a));
}

double triangle_area_heron_stable(double a, double b, double c) {
  // Kahan, "Miscalculating Area and Angles of a Needle-like Triangle": sort a >= b >= c and keep
  // the parentheses; each factor is then computed with small relative error.
  if (a < b) std::swap(a, b);
  if (a < c) std::swap(a, c);
  if (b < c) std::swap(b, c);
  const double p = (a + (b + c)) * (c - (a - b)) * (c + (a - b)) * (a + (b - c));
  return p > 0.0 ? 0.25 * std::sqrt(p) : 0.0;
}

double triangle_area_heron_naive(double a, double b, double c) {
  const double s = 0.5 * (a + b + c);
  const double p = s * (s - a) * (s - b) * (s - c);
  return p > 0.0 ? std::sqrt(p) : 0.0;
}

double surface_area(std::span<const Vec3> x, std::span<const Face> faces) {
  double area = 0.0;
  for (const Face& f : faces) area += triangle_area(x[f[0]], x[f[1]], x[f[2]]);
  return area;
}

}  // namespace softplan
