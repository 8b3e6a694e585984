// The material monitor: the same strain and volume measures for every backend.

#include "sim/material_monitor.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "geometry/measures.hpp"
#include "sim/element_strain.hpp"

namespace softplan {

MaterialReading measure_material(const SoftBodyModel& model, std::span<const Vec3> positions) {
  MaterialReading reading;
  reading.max_spring_strain = -1.0;  // any real strain is > -1
  for (std::size_t s = 0; s < model.springs.size(); ++s) {
    const Spring& spring = model.springs[s];
    if (!(spring.rest_length > 0.0)) continue;
    const double length = norm(positions[spring.i] - positions[spring.j]);
    const double strain = (length - spring.rest_length) / spring.rest_length;
    // `!(a <= b)` so that a NaN strain is reported rather than hidden.
    if (!(strain <= reading.max_spring_strain)) {
      reading.max_spring_strain = strain;
      reading.worst_spring = static_cast<std::int32_t>(s);
    }
  }
  if (reading.worst_spring < 0) reading.max_spring_strain = 0.0;
  reading.volume = model.volume_method == VolumeMethod::kExact
                       ? signed_volume(positions, model.faces)
                       : bounding_ellipsoid_volume(positions);
  reading.volume_ratio = model.rest_volume != 0.0 ? reading.volume / model.rest_volume : 0.0;
  if (model.volumetric()) {
    const ElementReading elements = measure_elements(model, positions);
    reading.max_principal_strain = elements.max_principal_strain;
    reading.worst_element = elements.worst_element;
    reading.min_element_volume_ratio = elements.min_volume_ratio;
    reading.smallest_element = elements.smallest_element;
  }
  return reading;
}

bool is_closed_surface(std::span<const Face> faces) {
  std::vector<std::uint64_t> edges;
  edges.reserve(3 * faces.size());
  for (const Face& f : faces) {
    for (int k = 0; k < 3; ++k) {
      auto a = static_cast<std::uint32_t>(f[k]);
      auto b = static_cast<std::uint32_t>(f[(k + 1) % 3]);
      if (a > b) std::swap(a, b);
      edges.push_back((static_cast<std::uint64_t>(a) << 32U) | b);
    }
  }
  std::sort(edges.begin(), edges.end());
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if (j - i != 2) return false;
    i = j;
  }
  return !edges.empty();
}

namespace {
// Σ ½ k (L − L0)² over `springs`; with `strain`, also the largest (L − L0)/L0 (one pass, one
// square root per spring).
double spring_energy(std::span<const Spring> springs, std::span<const Vec3> positions,
                     double* strain) {
  double energy = 0.0;
  for (const Spring& s : springs) {
    const double length = norm(positions[s.i] - positions[s.j]);
    const double stretch = length - s.rest_length;
    energy += 0.5 * s.stiffness * stretch * stretch;
    // `!(a <= b)` so that a NaN strain is reported rather than hidden.
    if (strain != nullptr && s.rest_length > 0.0 && !(stretch / s.rest_length <= *strain))
      *strain = stretch / s.rest_length;
  }
  return energy;
}
}  // namespace

SoftObstacleReading measure_soft_obstacle(const SoftBodyModel& model,
                                          std::span<const Vec3> positions) {
  SoftObstacleReading out;
  if (positions.size() != model.node_count()) return out;
  double strain = -1.0;  // any real strain is > -1
  out.elastic_energy = spring_energy(model.springs, positions, &strain) +
                       spring_energy(model.bending_springs, positions, nullptr);
  out.max_spring_strain = strain > -1.0 || std::isnan(strain) ? strain : 0.0;
  // One structural spring per mesh edge: a closed surface has exactly 3F/2 edges, an open one
  // (its boundary edges have one face) more; O(1) where is_closed_surface sorts every edge.
  const bool closed = model.rest_volume > 0.0 && 3 * model.faces.size() == 2 * model.springs.size();
  if (closed) {
    const double volume = model.volume_method == VolumeMethod::kExact
                              ? signed_volume(positions, model.faces)
                              : bounding_ellipsoid_volume(positions);
    out.volume_ratio = volume / model.rest_volume;
    if (model.gas_amount > 0.0 && volume > 0.0)
      out.elastic_energy += model.gas_amount * std::log(model.rest_volume / volume);
  }
  double farthest = 0.0;  // squared
  for (std::size_t i = 0; i < positions.size(); ++i)
    farthest = std::max(farthest, squared_norm(positions[i] - model.rest_positions[i]));
  out.max_displacement = std::sqrt(farthest);
  return out;
}

MaterialViolation check_soft_obstacle(const SoftObstacleReading& reading,
                                      const SoftObstacleLimits& limits) {
  if (limits.max_spring_strain && !(reading.max_spring_strain <= *limits.max_spring_strain))
    return MaterialViolation::kSoftObstacleStrain;
  if (limits.min_volume_ratio && !(reading.volume_ratio >= *limits.min_volume_ratio))
    return MaterialViolation::kSoftObstacleVolume;
  return MaterialViolation::kNone;
}

MaterialViolation check_material(const MaterialReading& reading, const MaterialLimits& limits) {
  if (!reading.penetration.tunnelled.empty()) return MaterialViolation::kTunnelled;
  if (!(reading.max_spring_strain <= limits.max_spring_strain)) {
    return MaterialViolation::kSpringStrain;
  }
  if (!(reading.volume_ratio >= limits.min_volume_ratio)) return MaterialViolation::kVolumeLoss;
  if (reading.smallest_element >= 0 &&
      !(reading.min_element_volume_ratio >= limits.min_element_volume_ratio)) {
    return MaterialViolation::kElementVolume;
  }
  if (reading.worst_element >= 0 &&
      !(reading.max_principal_strain <= limits.max_principal_strain)) {
    return MaterialViolation::kPrincipalStrain;
  }
  return MaterialViolation::kNone;
}

double max_penetration(const ObstacleField& field, std::span<const Vec3> positions) {
  double deepest = 0.0;
  std::vector<ObstacleHit> hits;
  for (const Vec3& p : positions) {
    hits.clear();
    field.contacts(p, 0.0, hits);
    for (const ObstacleHit& hit : hits) deepest = std::max(deepest, -hit.signed_distance);
  }
  return deepest;
}

namespace {

// Up to this many gathered triangles, each node tests the candidates whose bounds reach its own
// segment; beyond it, each node queries the hierarchy.
constexpr std::size_t kDirectTriangles = 64;

bool boxes_overlap(const Vec3& lo_a, const Vec3& hi_a, const Vec3& lo_b, const Vec3& hi_b) {
  return lo_a.x <= hi_b.x && hi_a.x >= lo_b.x && lo_a.y <= hi_b.y && hi_a.y >= lo_b.y &&
         lo_a.z <= hi_b.z && hi_a.z >= lo_b.z;
}

// Whether a node that had entered entry.obstacle earlier left it in this step (p0 → p1) through
// a face turned more than 90° from the entry face: the far side of a thin box or a sphere's far
// half. A node that leaves by the face it came in, or a side face, does not count. Forgets the
// entry once the node is out, whichever way it left.
bool left_through_far_side(const ObstacleField& field, ObstacleEntry& entry, const Vec3& p0,
                           const Vec3& p1) {
  if (entry.obstacle < 0 || field.inside(entry.obstacle, p1)) return false;
  // Swept back from outside, the first face hit is the one the node left by (normal on p1's side).
  const std::optional<ObstacleField::SweepHit> exit = field.sweep(p1, p0);
  const bool far_side =
      exit && exit->obstacle == entry.obstacle && dot(exit->normal, entry.normal) < 0.0;
  if (!far_side) entry.obstacle = -1;
  return far_side;
}

// A node that ends the step inside an obstacle (hits: contacts at p1) it was not inside at p0,
// without a sweep hit: it started on the surface (a step that ended within rounding of a face),
// where a sweep from it sees no crossing. Its entry face is the one nearest p1.
void entry_from_surface(const ObstacleField& field, std::span<const ObstacleHit> hits,
                        const Vec3& p0, const Vec3& p1, PenetrationScratch& scratch,
                        ObstacleEntry& entry) {
  for (const ObstacleHit& hit : hits) {
    if (!(hit.signed_distance < -kTunnelSlack)) continue;
    std::vector<ObstacleHit>& at_start = scratch.start_hits;
    at_start.clear();
    field.contacts(p0, 0.0, at_start);
    const bool was_inside =
        std::any_of(at_start.begin(), at_start.end(), [&](const ObstacleHit& h) {
          return h.obstacle == hit.obstacle && h.signed_distance < -kTunnelSlack;
        });
    if (!was_inside) entry = {hit.obstacle, p0, hit.normal, p1};
    return;
  }
}

// Only a solid mesh part's triangles can hold a node inside (a sheet's distance is unsigned,
// a box's depth is its analytic one).
bool is_solid_mesh_face(const ObstacleField& field, std::int32_t t) {
  const auto o = static_cast<std::size_t>(field.mesh_face_obstacle()[static_cast<std::size_t>(t)]);
  return field.obstacles()[o].kind == ObstacleKind::kMesh && !field.face_is_two_sided(t);
}

// lo, hi of each of `triangles`, in order.
void triangle_bounds(const ObstacleField& field, std::span<const std::int32_t> triangles,
                     std::vector<Vec3>& bounds) {
  const std::vector<Vec3>& vertices = field.mesh_vertices();
  const std::vector<Face>& faces = field.mesh_faces();
  for (const std::int32_t t : triangles) {
    const Face& f = faces[static_cast<std::size_t>(t)];
    const Vec3& a = vertices[static_cast<std::size_t>(f[0])];
    const Vec3& b = vertices[static_cast<std::size_t>(f[1])];
    const Vec3& c = vertices[static_cast<std::size_t>(f[2])];
    bounds.push_back(component_min(a, component_min(b, c)));
    bounds.push_back(component_max(a, component_max(b, c)));
  }
}

// What every node's measurement in one step shares: the surfaces near the body's swept box.
struct StaticQuery {
  const ObstacleField& field;
  const FieldCandidates& candidates;
  std::span<const Vec3> bounds;  // lo, hi per candidate triangle (direct only)
  Vec3 reach;
  double margin;
  bool direct;      // few enough candidates to test each node against them one by one
  bool solid_near;  // a solid mesh part's triangle is among them
};

// The depth of p1 inside the obstacles by their contacts; `triangles` becomes the node's
// candidates: those whose bounds reach its segment and p1 ± 2·margin.
double contact_depth(const StaticQuery& q, const Vec3& p0, const Vec3& p1,
                     PenetrationScratch& scratch, std::span<const std::int32_t>& triangles) {
  const std::span<const std::int32_t> no_triangles;
  std::vector<ObstacleHit>& hits = scratch.hits;
  std::vector<std::int32_t>& near = scratch.near;
  triangles = no_triangles;
  bool solid = q.solid_near;
  if (q.direct && !q.candidates.triangles.empty()) {
    const Vec3 node_lo = component_min(p0, p1 - q.reach);
    const Vec3 node_hi = component_max(p0, p1 + q.reach);
    near.clear();
    solid = false;
    for (std::size_t k = 0; k < q.candidates.triangles.size(); ++k) {
      if (!boxes_overlap(node_lo, node_hi, q.bounds[2 * k], q.bounds[2 * k + 1])) continue;
      near.push_back(q.candidates.triangles[k]);
      solid = solid || is_solid_mesh_face(q.field, q.candidates.triangles[k]);
    }
    triangles = near;
  }
  hits.clear();
  if (!solid) {
    q.field.contacts_among(p1, 0.0, q.candidates.analytic, no_triangles, hits);
  } else if (q.direct) {
    q.field.contacts_among(p1, q.margin, q.candidates.analytic, triangles, hits);
  } else {
    q.field.contacts(p1, q.margin, hits);
  }
  // `!(a <= b)` so that a NaN depth is reported rather than hidden.
  double depth = 0.0;
  for (const ObstacleHit& hit : hits) {
    if (!(-hit.signed_distance <= depth)) depth = -hit.signed_distance;
  }
  return depth;
}

// The step p0 → p1 swept against the node's candidates: true when it passed through an
// obstacle (its depth raised to the distance travelled past the entry); a node that entered one
// and stayed inside has `entry` set, and its depth raised to the mesh surface's distance.
bool swept_entry(const StaticQuery& q, std::span<const std::int32_t> triangles, const Vec3& p0,
                 const Vec3& p1, ObstacleEntry& entry, double& depth, PenetrationReading& out) {
  if (p0 == p1) return false;
  const ObstacleField& field = q.field;
  const std::optional<ObstacleField::SweepHit> entered =
      q.direct ? field.sweep_among(p0, p1, q.candidates.analytic, triangles) : field.sweep(p0, p1);
  if (!entered) return false;
  const Vec3 entry_point = p0 + (p1 - p0) * entered->t;
  // The normal faces p0's side: the end point is behind the entry face by -behind.
  const double behind = dot(entered->normal, p1 - entry_point);
  if (!(behind < -kTunnelSlack)) return false;
  const double travelled = norm(p1 - entry_point);
  if (!field.inside(entered->obstacle, p1)) {
    if (out.tunnelled.empty()) out.tunnelled_through = entered->obstacle;
    depth = std::max(depth, travelled);
    entry.obstacle = -1;
    return true;
  }
  entry = {entered->obstacle, entry_point, entered->normal, p1};
  if (field.obstacles()[static_cast<std::size_t>(entered->obstacle)].kind == ObstacleKind::kMesh) {
    // Entered a solid mesh part this step and still inside: its surface is within the
    // distance back to the entry point, deeper than contacts() may reach.
    const std::optional<ObstacleHit> nearest = field.nearest(p1, travelled * (1.0 + 1e-9) + 1e-12);
    if (nearest && nearest->signed_distance < 0.0)
      depth = std::max(depth, -nearest->signed_distance);
  }
  return false;
}

// One node's step: its depth and whether it tunnelled, into `out`.
void node_penetration(const StaticQuery& q, std::size_t i, const Vec3& p0, const Vec3& p1,
                      PenetrationReading& out, PenetrationScratch& scratch) {
  ObstacleEntry& entry = scratch.entries[i];
  if (entry.obstacle >= 0 && !(entry.last == p0)) entry.obstacle = -1;  // not its last step
  entry.last = p1;
  std::span<const std::int32_t> triangles;
  double depth = contact_depth(q, p0, p1, scratch, triangles);
  bool tunnelled = swept_entry(q, triangles, p0, p1, entry, depth, out);
  if (!tunnelled && entry.obstacle < 0)
    entry_from_surface(q.field, scratch.hits, p0, p1, scratch, entry);
  if (!tunnelled && left_through_far_side(q.field, entry, p0, p1)) {
    tunnelled = true;
    if (out.tunnelled.empty()) out.tunnelled_through = entry.obstacle;
    depth = std::max(depth, norm(p1 - entry.point));
    entry.obstacle = -1;
  }
  if (tunnelled) out.tunnelled.push_back(static_cast<std::int32_t>(i));
  if (!(depth <= out.max_penetration)) {
    out.max_penetration = depth;
    out.deepest_node = static_cast<std::int32_t>(i);
  }
}

// The static obstacles' part of measure_penetration (out was cleared by the caller).
void static_penetration(const ObstacleField& field, std::span<const Vec3> before,
                        std::span<const Vec3> after, double margin, PenetrationReading& out,
                        PenetrationScratch& scratch) {
  const std::size_t n = std::min(before.size(), after.size());
  // The body's swept box, grown by contacts()'s reach: nothing outside it can matter.
  Vec3 lo = after[0];
  Vec3 hi = after[0];
  for (std::size_t i = 0; i < n; ++i) {
    lo = component_min(lo, component_min(before[i], after[i]));
    hi = component_max(hi, component_max(before[i], after[i]));
  }
  const Vec3 reach{2.0 * margin, 2.0 * margin, 2.0 * margin};
  if (scratch.entries.size() != n) scratch.entries.assign(n, ObstacleEntry{});
  FieldCandidates& candidates = scratch.candidates;
  field.gather(lo - reach, hi + reach, candidates);
  if (candidates.analytic.empty() && candidates.triangles.empty()) {
    // No surface near any segment: no node entered or left anything, the entries carry over.
    for (std::size_t i = 0; i < n; ++i) scratch.entries[i].last = after[i];
    return;
  }
  // Without a solid mesh part near, the depth needs no triangle at all.
  const bool solid_near = std::any_of(candidates.triangles.begin(), candidates.triangles.end(),
                                      [&](std::int32_t t) { return is_solid_mesh_face(field, t); });
  const bool direct = candidates.triangles.size() <= kDirectTriangles;
  std::vector<Vec3>& bounds = scratch.bounds;
  bounds.clear();
  if (direct) triangle_bounds(field, candidates.triangles, bounds);
  const StaticQuery query{field, candidates, bounds, reach, margin, direct, solid_near};
  for (std::size_t i = 0; i < n; ++i) node_penetration(query, i, before[i], after[i], out, scratch);
}

// The moving obstacles' part: every node's step in each obstacle's frame (MovingObstacles).
void moving_penetration(const MovingStep& step, std::span<const Vec3> before,
                        std::span<const Vec3> after, double margin, PenetrationReading& out,
                        std::vector<MovingHit>& hits) {
  const MovingObstacles& moving = *step.obstacles;
  const std::size_t n = std::min(before.size(), after.size());
  const Vec3 reach{2.0 * margin, 2.0 * margin, 2.0 * margin};
  Vec3 lo = after[0];
  Vec3 hi = after[0];
  for (std::size_t i = 0; i < n; ++i) {
    lo = component_min(lo, component_min(before[i], after[i]));
    hi = component_max(hi, component_max(before[i], after[i]));
  }
  if (!moving.may_reach(lo - reach, hi + reach, step.t0, step.t1)) return;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& p0 = before[i];
    const Vec3& p1 = after[i];
    if (!moving.may_reach(component_min(p0, p1) - reach, component_max(p0, p1) + reach, step.t0,
                          step.t1))
      continue;
    double depth = 0.0;
    hits.clear();
    moving.contacts(p1, margin, step.t1, hits);
    for (const MovingHit& h : hits)
      if (!(-h.hit.signed_distance <= depth)) depth = -h.hit.signed_distance;
    if (const std::optional<MovingSweepHit> entered = moving.sweep(p0, step.t0, p1, step.t1)) {
      // In the obstacle's frame at the step's end: the entry point and the normal facing where
      // the node came from.
      const double behind = dot(entered->normal, p1 - entered->point);
      if (behind < -kTunnelSlack && !moving.inside(entered->obstacle, p1, step.t1)) {
        if (out.tunnelled.empty()) out.tunnelled_through = entered->obstacle;
        if (std::find(out.tunnelled.begin(), out.tunnelled.end(), static_cast<std::int32_t>(i)) ==
            out.tunnelled.end())
          out.tunnelled.push_back(static_cast<std::int32_t>(i));
        depth = std::max(depth, norm(p1 - entered->point));
      }
    }
    if (!(depth <= out.max_penetration)) {
      out.max_penetration = depth;
      out.deepest_node = static_cast<std::int32_t>(i);
    }
  }
  std::sort(out.tunnelled.begin(), out.tunnelled.end());
}

}  // namespace

void measure_penetration(const ObstacleField& field, std::span<const Vec3> before,
                         std::span<const Vec3> after, double margin, PenetrationReading& out,
                         PenetrationScratch& scratch, const MovingStep& moving) {
  out.max_penetration = 0.0;
  out.deepest_node = -1;
  out.tunnelled.clear();
  out.tunnelled_through = -1;
  if (std::min(before.size(), after.size()) == 0) return;
  margin = std::max(margin, 0.0);
  static_penetration(field, before, after, margin, out, scratch);
  if (moving.obstacles != nullptr && !moving.obstacles->empty())
    moving_penetration(moving, before, after, margin, out, scratch.moving_hits);
}

PenetrationReading measure_penetration(const ObstacleField& field, std::span<const Vec3> before,
                                       std::span<const Vec3> after, double margin) {
  PenetrationReading out;
  PenetrationScratch scratch;
  measure_penetration(field, before, after, margin, out, scratch);
  return out;
}

namespace {
// Σ m_i x_i / M about x_0: far from the origin the sum keeps the body's own digits.
Vec3 weighted_mean(const SoftBodyModel& model, std::span<const Vec3> x) {
  if (x.empty() || !(model.total_mass > 0.0)) return {};
  const Vec3 origin = x[0];
  Vec3 sum;
  for (std::size_t i = 0; i < x.size(); ++i) sum += (x[i] - origin) * model.masses[i];
  return origin + sum / model.total_mass;
}
}  // namespace

Vec3 mass_centroid(const SoftBodyModel& model, std::span<const Vec3> positions) {
  return weighted_mean(model, positions);
}

Vec3 mean_velocity(const SoftBodyModel& model, std::span<const Vec3> velocities) {
  return weighted_mean(model, velocities);
}

}  // namespace softplan
