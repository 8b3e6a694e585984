#pragma once
// The honest penetration of one step against a soft obstacle's surface: the robot's nodes
// against a surface that moves and deforms in the same step. Backend-independent like
// measure_penetration (material_monitor.hpp): it reads positions only and trusts no backend's
// own contact handling. Definitions, for a robot node moving p0 → p1 over the step and one
// triangle of the obstacle moving (a0, b0, c0) → (a1, b1, c1), every point linearly in time:
//
// - The node's *side* of the triangle at either end is its signed distance from the triangle's
//   plane at that end, d0 = n0 · (p0 − a0) and d1 = n1 · (p1 − a1), n the unit normal by the
//   face's winding (outward for a closed obstacle). Measuring each end against the triangle as
//   it is then makes the test relative to the triangle's motion: a node that rides along with a
//   moving or swinging triangle keeps its side, however far both travel.
// - The node *crossed* the triangle when it changed side: from d0 ≥ 0 to d1 < −slack, or, for a
//   sheet (an open surface, every crossing counts, either way), also from d0 ≤ 0 to d1 > slack;
//   and at the time the signed distance, interpolated linearly between the ends, is zero
//   (t* = d0 / (d0 − d1)), the node projects into the triangle as it is then (its vertices
//   interpolated to t*; barycentric coordinates ≥ −kSoftBarycentricSlack, so a node that
//   crosses on a shared edge is caught by a neighbour at least). For a closed obstacle only the
//   inward crossing counts (a node that leaves the volume came in earlier or started inside).
// - A node that crossed any triangle of the obstacle *tunnelled* (PenetrationReading::tunnelled);
//   its *penetration* is |d1|, how far behind the crossed face's plane it ended. A node that
//   slides along a face or rests on it (|d1| ≤ slack) crosses nothing; one that crossed inward
//   by at most `slack` is not counted as tunnelled but its |d1| enters max_penetration.
//
// The linear interpolation of the signed distance is an approximation of the exact continuous
// test (its exact form is cubic in t): a node and a face that both turn fast within one step may
// be judged a little off in time, never across an end's side. A node that crosses a face twice
// within one step (in and out again) ended on its first side and is not counted.
//
// `slack` (m, ≥ 0): the run passes simulation.contact_margin (at least kTunnelSlack).
//
// Cost: one bounds pass over the robot's step and over the obstacle's triangles; nothing more
// when the two swept boxes are apart. Otherwise the triangles that reach the robot's box are
// sorted along x and each node tests those whose x range meets its segment's.

#include <cstdint>
#include <span>
#include <vector>

#include "sim/material_monitor.hpp"

namespace softplan {

inline constexpr double kSoftBarycentricSlack = 1e-9;

// One soft obstacle's surface over the step.
struct SoftSurfaceStep {
  std::span<const Face> faces;   // the obstacle's model faces
  std::span<const Vec3> before;  // m, its node positions at the step's start
  std::span<const Vec3> after;   // m, ... and at its end
  bool closed = false;           // the faces enclose a volume (is_closed_surface), outward wound
};

// Buffers kept between calls.
struct SoftPenetrationScratch {
  struct Candidate {
    Vec3 lo;
    Vec3 hi;
    std::int32_t face = -1;
  };
  std::vector<Candidate> candidates;
  std::vector<std::int32_t> tunnelled;
};

// Whether the node p0 → p1 crossed the triangle (a0, b0, c0) → (a1, b1, c1) by the definitions
// above; `depth` gets |d1| when it crossed or ended within slack behind after an inward crossing
// (else 0). `two_sided`: a sheet's triangle.
bool node_crossed_triangle(const Vec3& p0, const Vec3& p1, const Vec3 (&t0)[3], const Vec3 (&t1)[3],
                           bool two_sided, double slack, double& depth);

// Adds the step's crossings of `surface` by the robot's nodes (before → after, #V each) to
// `out`: the tunnelled nodes (kept ascending and distinct with those already there) and
// max_penetration / deepest_node when a crossing is deeper.
void measure_soft_penetration(const SoftSurfaceStep& surface, std::span<const Vec3> before,
                              std::span<const Vec3> after, double slack, PenetrationReading& out,
                              SoftPenetrationScratch& scratch);

}  // namespace softplan
