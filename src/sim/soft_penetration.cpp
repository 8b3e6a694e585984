// The step's crossings of soft surfaces (soft_penetration.hpp gives the definitions).

#include "sim/soft_penetration.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "geometry/closest_point.hpp"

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
  std::array<double, 3> w{};
  if (!plane_barycentric(q, a, b, c, w)) return false;
  return w[1] >= -kSoftBarycentricSlack && w[2] >= -kSoftBarycentricSlack &&
         w[0] >= -kSoftBarycentricSlack;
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

struct TriangleStep {
  Vec3 t0[3];
  Vec3 t1[3];
};

TriangleStep triangle_step(const SoftSurfaceStep& surface, std::int32_t face_index) {
  const Face& face = surface.faces[static_cast<std::size_t>(face_index)];
  TriangleStep t;
  for (int k = 0; k < 3; ++k) {
    t.t0[k] = surface.before[static_cast<std::size_t>(face[k])];
    t.t1[k] = surface.after[static_cast<std::size_t>(face[k])];
  }
  return t;
}

// The signed distances of the node from the triangle's plane at the step's ends, and whether it
// changed side through the triangle (soft_penetration.hpp: "crossed", before any slack).
bool side_change(const Vec3& p0, const Vec3& p1, const TriangleStep& t, bool closed, double& d0,
                 double& d1) {
  Vec3 n0;
  Vec3 n1;
  if (!unit_normal(t.t0, n0) || !unit_normal(t.t1, n1)) return false;
  d0 = dot(n0, p0 - t.t0[0]);
  d1 = dot(n1, p1 - t.t1[0]);
  // A sheet's node that starts exactly in its plane has no side yet: it crosses nothing there
  // (a closed surface's node there is outside: it may enter).
  const bool down = (d0 > 0.0 || (d0 == 0.0 && closed)) && d1 < -kTunnelSlack;
  const bool up = d0 < 0.0 && d1 > kTunnelSlack;
  if (!down && !up) return false;
  const double s = d0 / (d0 - d1);
  return projects_inside(lerp(p0, p1, s), lerp(t.t0[0], t.t1[0], s), lerp(t.t0[1], t.t1[1], s),
                         lerp(t.t0[2], t.t1[2], s));
}

// How far the node ended behind the entry's face (m, > 0: on the far side from where it came).
double depth_behind(const SoftSurfaceStep& surface, const SoftSurfaceEntry& entry, const Vec3& p1) {
  const TriangleStep t = triangle_step(surface, entry.face);
  Vec3 n1;
  if (!unit_normal(t.t1, n1)) return 0.0;
  return -entry.side * dot(n1, p1 - t.t1[0]);
}

// The node's crossings among the candidates: the first that enters (a closed surface: inward;
// a sheet: either way), with the side it came from; and whether it left a closed volume.
struct NodeCrossings {
  std::int32_t entered = -1;  // face
  double side = 1.0;
  double time = 2.0;  // the entering crossing's t*
  bool left = false;
};

NodeCrossings node_crossings(const SoftSurfaceStep& surface,
                             std::span<const SoftPenetrationScratch::Candidate> candidates,
                             double extent, const Vec3& p0, const Vec3& p1) {
  NodeCrossings out;
  const Vec3 lo = component_min(p0, p1);
  const Vec3 hi = component_max(p0, p1);
  // Candidates with lo.x in [lo.x − extent, hi.x] are the only ones whose x range can meet.
  auto first = std::lower_bound(candidates.begin(), candidates.end(), lo.x - extent,
                                [](const auto& c, double x) { return c.lo.x < x; });
  for (auto it = first; it != candidates.end() && it->lo.x <= hi.x; ++it) {
    if (!boxes_meet(it->lo, it->hi, lo, hi)) continue;
    double d0 = 0.0;
    double d1 = 0.0;
    if (!side_change(p0, p1, triangle_step(surface, it->face), surface.closed, d0, d1)) continue;
    const bool inward = d1 < 0.0;
    if (surface.closed && !inward) {
      out.left = true;
      continue;
    }
    const double t = d0 / (d0 - d1);
    if (t < out.time) {
      out.time = t;
      out.entered = it->face;
      out.side = inward ? 1.0 : -1.0;
    }
  }
  return out;
}

}  // namespace

bool node_crossed_triangle(const Vec3& p0, const Vec3& p1, const Vec3 (&t0)[3], const Vec3 (&t1)[3],
                           bool two_sided, double slack, double& depth) {
  depth = 0.0;
  TriangleStep t;
  for (int k = 0; k < 3; ++k) {
    t.t0[k] = t0[k];
    t.t1[k] = t1[k];
  }
  double d0 = 0.0;
  double d1 = 0.0;
  if (!side_change(p0, p1, t, !two_sided, d0, d1) || (!two_sided && d1 > 0.0)) return false;
  depth = std::abs(d1);
  return depth > std::max(slack, kTunnelSlack);
}

void measure_soft_penetration(const SoftSurfaceStep& surface, std::span<const Vec3> before,
                              std::span<const Vec3> after, double slack, PenetrationReading& out,
                              SoftPenetrationScratch& scratch, bool continues) {
  const std::size_t n = std::min(before.size(), after.size());
  if (!continues || scratch.entries.size() != n) scratch.entries.assign(n, {});
  if (n == 0 || surface.faces.empty() || surface.before.empty() ||
      surface.before.size() != surface.after.size())
    return;
  slack = std::max(slack, kTunnelSlack);
  Vec3 lo;
  Vec3 hi;
  swept_box(before.first(n), after.first(n), slack, lo, hi);
  // The obstacle's own swept box first: one pass over its nodes for an obstacle far away.
  Vec3 body_lo;
  Vec3 body_hi;
  swept_box(surface.before, surface.after, slack, body_lo, body_hi);
  const bool near = boxes_meet(lo, hi, body_lo, body_hi);
  const double extent = near ? gather_candidates(surface, lo, hi, slack, scratch.candidates) : 0.0;
  if (!near) scratch.candidates.clear();
  scratch.tunnelled.clear();
  for (std::size_t i = 0; i < n; ++i) {
    SoftSurfaceEntry& entry = scratch.entries[i];
    NodeCrossings crossings;
    if (!scratch.candidates.empty())
      crossings = node_crossings(surface, scratch.candidates, extent, before[i], after[i]);
    if (entry.face < 0 && crossings.entered >= 0)
      entry = {crossings.entered, crossings.side, false};
    if (entry.face < 0) continue;
    const double depth = depth_behind(surface, entry, after[i]);
    if (depth > out.max_penetration) {
      out.max_penetration = depth;
      out.deepest_node = static_cast<std::int32_t>(i);
    }
    if (!entry.counted && depth > slack) {
      entry.counted = true;
      scratch.tunnelled.push_back(static_cast<std::int32_t>(i));
    }
    // Back on its own side, or out of the volume: the next crossing is a new entry.
    if (depth <= 0.0 || crossings.left) entry = {};
  }
  if (scratch.tunnelled.empty()) return;
  const std::size_t had = out.tunnelled.size();
  out.tunnelled.insert(out.tunnelled.end(), scratch.tunnelled.begin(), scratch.tunnelled.end());
  std::inplace_merge(out.tunnelled.begin(),
                     out.tunnelled.begin() + static_cast<std::ptrdiff_t>(had), out.tunnelled.end());
  out.tunnelled.erase(std::unique(out.tunnelled.begin(), out.tunnelled.end()), out.tunnelled.end());
}

}  // namespace softplan
