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
// - The node *crossed* the triangle when it changed side, from d0 > 0 to d1 < −kTunnelSlack or
//   from d0 < 0 to d1 > kTunnelSlack (d0 = 0: a closed surface's node is outside, a sheet's has
//   no side yet and crosses nothing), through the triangle: at the time the signed distance,
//   interpolated linearly between the ends, is zero (t* = d0 / (d0 − d1)), the node projects
//   into the triangle as it is then (its vertices interpolated to t*; barycentric coordinates
//   ≥ −kSoftBarycentricSlack, so a node that crosses on a shared edge is caught by a neighbour at
//   least). A closed obstacle is *entered* by an inward crossing (from the outward normal's side)
//   and *left* by an outward one; a sheet is entered by a crossing either way.
// - An entering node is remembered with the face it entered by and the side it came from
//   (SoftPenetrationScratch::entries, carried from step to step). It *tunnelled* in the step in
//   which it first lies more than `slack` behind that face's plane (the face as it is at the
//   step's end): at once for a fast node, some steps later for one that sinks through slowly. It
//   is forgotten once it is back on its own side of that plane (it came back out, or went round
//   a sheet's edge) or, for a closed obstacle, once it crossed a face outward (it left the
//   volume, through the far side or back): its next entry counts again.
// - A remembered node's *penetration* is its depth behind its entry face's plane; a node that
//   slides along a face or rests on it (never more than kTunnelSlack across) enters nothing.
//
// The linear interpolation of the signed distance is an approximation of the exact continuous
// test (its exact form is cubic in t): a node and a face that both turn fast within one step may
// be judged a little off in time, never across an end's side. A node that crosses one face and
// back within one step ended on its own side and is not counted.
//
// `slack` (m, ≥ 0): the run passes simulation.contact_margin (at least kTunnelSlack).
//
// Cost: one bounds pass over the robot's step and over the obstacle's triangles; nothing more
// when the two swept boxes are apart. Otherwise the triangles that reach the robot's box are
// sorted along x and each node tests those whose x range meets its segment's; a remembered node
// also reads its entry face.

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

// A robot node that entered the obstacle: by which face, from which side (+1: the face's normal
// side), and whether it has been counted as tunnelled since.
struct SoftSurfaceEntry {
  std::int32_t face = -1;  // -1: not inside / behind anything
  double side = 1.0;
  bool counted = false;
};

// Buffers and the per-node entries, kept between the calls for one obstacle.
struct SoftPenetrationScratch {
  struct Candidate {
    Vec3 lo;
    Vec3 hi;
    std::int32_t face = -1;
  };
  std::vector<Candidate> candidates;
  std::vector<std::int32_t> tunnelled;
  std::vector<SoftSurfaceEntry> entries;  // #V of the robot
};

// One step alone: whether the node p0 → p1 crossed the triangle (a0, b0, c0) → (a1, b1, c1)
// (entering it: either way for a `two_sided` sheet's triangle, inward for a closed surface's)
// and ended more than `slack` behind it; `depth` gets |d1| when it entered (else 0).
bool node_crossed_triangle(const Vec3& p0, const Vec3& p1, const Vec3 (&t0)[3], const Vec3 (&t1)[3],
                           bool two_sided, double slack, double& depth);

// Adds the step's tunnelling through `surface` by the robot's nodes (before → after, #V each)
// to `out`: the nodes that tunnelled in this step (kept ascending and distinct with those
// already there) and max_penetration / deepest_node when a remembered node is deeper.
// `continues`: this step starts where the last call's ended (false after a restore, or on the
// first call: the entries are forgotten).
void measure_soft_penetration(const SoftSurfaceStep& surface, std::span<const Vec3> before,
                              std::span<const Vec3> after, double slack, PenetrationReading& out,
                              SoftPenetrationScratch& scratch, bool continues);

}  // namespace softplan
