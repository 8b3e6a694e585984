// The step's crossings of soft surfaces (soft_penetration.hpp gives the definitions).

#include "sim/soft_penetration.hpp"

#include <algorithm>
#include <cmath>

namespace softplan {
namespace {

Vec3 lerp(const Vec3& a, const Vec3& b, double t) { return a + (b - a) * t; }

// The unit normal by winding; false for a degenerate triangle (no side to be on).
bool unit_normal(const Vec3 (&t)[3], Vec3& n) {
  const Vec3 c = cross(t[1] - t[0], t[2] - t[0]);
  const double length = norm(c);
  if (!(length > 0.0)) return false;
  n = c / length;
  return true;
}

// Whether q, projected onto the triangle's plane, lies inside it (barycentric coordinates
// ≥ −kSoftBarycentricSlack).
bool projects_inside(const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 e0 = b - a;
  const Vec3 e1 = c - a;
  const Vec3 w = q - a;
  const double d00 = dot(e0, e0);
  const double d01 = dot(e0, e1);
  const double d11 = dot(e1, e1);
  const double d20 = dot(w, e0);
  const double d21 = dot(w, e1);
  const double det = d00 * d11 - d01 * d01;
  if (!(det > 0.0)) return false;
  const double v = (d11 * d20 - d01 * d21) / det;
  const double u = (d00 * d21 - d01 * d20) / det;
  return v >= -kSoftBarycentricSlack && u >= -kSoftBarycentricSlack &&
         1.0 - u - v >= -kSoftBarycentricSlack;
}

void grow(Vec3& lo, Vec3& hi, const Vec3& p) {
  lo = component_min(lo, p);
  hi = component_max(hi, p);
}

bool boxes_meet(const Vec3& lo_a, const Vec3& hi_a, const Vec3& lo_b, const Vec3& hi_b) {
  return lo_a.x <= hi_b.x && hi_a.x >= lo_b.x && lo_a.y <= hi_b.y && hi_a.y >= lo_b.y &&
         lo_a.z <= hi_b.z && hi_a.z >= lo_b.z;
}

// The robot's swept box over the step, grown by `pad`.
void swept_box(std::span<const Vec3> before, std::span<const Vec3> after, double pad, Vec3& lo,
               Vec3& hi) {
  lo = before[0];
  hi = before[0];
  for (std::size_t i = 0; i < before.size(); ++i) {
    grow(lo, hi, before[i]);
    grow(lo, hi, after[i]);
  }
  lo -= Vec3{pad, pad, pad};
  hi += Vec3{pad, pad, pad};
}

// The obstacle's triangles whose swept box meets [lo, hi], sorted by their low x; returns the
// largest x extent among them.
double gather_candidates(const SoftSurfaceStep& surface, const Vec3& lo, const Vec3& hi, double pad,
                         std::vector<SoftPenetrationScratch::Candidate>& out) {
  out.clear();
  double extent = 0.0;
  for (std::size_t f = 0; f < surface.faces.size(); ++f) {
    const Face& face = surface.faces[f];
    SoftPenetrationScratch::Candidate c;
    c.lo = surface.before[static_cast<std::size_t>(face[0])];
    c.hi = c.lo;
    for (const std::int32_t v : face) {
      grow(c.lo, c.hi, surface.before[static_cast<std::size_t>(v)]);
      grow(c.lo, c.hi, surface.after[static_cast<std::size_t>(v)]);
    }
    c.lo -= Vec3{pad, pad, pad};
    c.hi += Vec3{pad, pad, pad};
    if (!boxes_meet(c.lo, c.hi, lo, hi)) continue;
    c.face = static_cast<std::int32_t>(f);
    extent = std::max(extent, c.hi.x - c.lo.x);
    out.push_back(c);
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    return a.lo.x < b.lo.x || (a.lo.x == b.lo.x && a.face < b.face);
  });
  return extent;
}

// Whether node i crossed any candidate; its deepest |d1| over them goes to `depth`.
bool node_crossed_surface(const SoftSurfaceStep& surface,
                          std::span<const SoftPenetrationScratch::Candidate> candidates,
                          double extent, const Vec3& p0, const Vec3& p1, double slack,
                          double& depth) {
  const Vec3 lo = component_min(p0, p1);
  const Vec3 hi = component_max(p0, p1);
  // Candidates with lo.x in [lo.x − extent, hi.x] are the only ones whose x range can meet.
  auto first = std::lower_bound(candidates.begin(), candidates.end(), lo.x - extent,
                                [](const auto& c, double x) { return c.lo.x < x; });
  bool crossed = false;
  depth = 0.0;
  for (auto it = first; it != candidates.end() && it->lo.x <= hi.x; ++it) {
    if (!boxes_meet(it->lo, it->hi, lo, hi)) continue;
    const Face& face = surface.faces[static_cast<std::size_t>(it->face)];
    const Vec3 t0[3] = {surface.before[static_cast<std::size_t>(face[0])],
                        surface.before[static_cast<std::size_t>(face[1])],
                        surface.before[static_cast<std::size_t>(face[2])]};
    const Vec3 t1[3] = {surface.after[static_cast<std::size_t>(face[0])],
                        surface.after[static_cast<std::size_t>(face[1])],
                        surface.after[static_cast<std::size_t>(face[2])]};
    double d = 0.0;
    crossed = node_crossed_triangle(p0, p1, t0, t1, !surface.closed, slack, d) || crossed;
    depth = std::max(depth, d);
  }
  return crossed;
}

}  // namespace

bool node_crossed_triangle(const Vec3& p0, const Vec3& p1, const Vec3 (&t0)[3], const Vec3 (&t1)[3],
                           bool two_sided, double slack, double& depth) {
  depth = 0.0;
  Vec3 n0;
  Vec3 n1;
  if (!unit_normal(t0, n0) || !unit_normal(t1, n1)) return false;
  const double d0 = dot(n0, p0 - t0[0]);
  const double d1 = dot(n1, p1 - t1[0]);
  const bool inward = d0 >= 0.0 && d1 < 0.0;
  const bool outward = two_sided && d0 <= 0.0 && d1 > 0.0;
  if (!inward && !outward) return false;
  const double t = d0 / (d0 - d1);
  const Vec3 q = lerp(p0, p1, t);
  if (!projects_inside(q, lerp(t0[0], t1[0], t), lerp(t0[1], t1[1], t), lerp(t0[2], t1[2], t)))
    return false;
  depth = std::abs(d1);
  return depth > slack;
}

void measure_soft_penetration(const SoftSurfaceStep& surface, std::span<const Vec3> before,
                              std::span<const Vec3> after, double slack, PenetrationReading& out,
                              SoftPenetrationScratch& scratch) {
  const std::size_t n = std::min(before.size(), after.size());
  if (n == 0 || surface.faces.empty() || surface.before.size() != surface.after.size()) return;
  slack = std::max(slack, kTunnelSlack);
  Vec3 lo;
  Vec3 hi;
  swept_box(before.first(n), after.first(n), slack, lo, hi);
  const double extent = gather_candidates(surface, lo, hi, slack, scratch.candidates);
  if (scratch.candidates.empty()) return;
  scratch.tunnelled.clear();
  for (std::size_t i = 0; i < n; ++i) {
    double depth = 0.0;
    if (node_crossed_surface(surface, scratch.candidates, extent, before[i], after[i], slack,
                             depth))
      scratch.tunnelled.push_back(static_cast<std::int32_t>(i));
    if (depth > out.max_penetration) {
      out.max_penetration = depth;
      out.deepest_node = static_cast<std::int32_t>(i);
    }
  }
  if (scratch.tunnelled.empty()) return;
  const std::size_t had = out.tunnelled.size();
  out.tunnelled.insert(out.tunnelled.end(), scratch.tunnelled.begin(), scratch.tunnelled.end());
  std::inplace_merge(out.tunnelled.begin(),
                     out.tunnelled.begin() + static_cast<std::ptrdiff_t>(had), out.tunnelled.end());
  out.tunnelled.erase(std::unique(out.tunnelled.begin(), out.tunnelled.end()), out.tunnelled.end());
}

}  // namespace softplan
