#include "scene/obstacle_field.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "geometry/closest_point.hpp"
#include "geometry/generators.hpp"
#include "geometry/measures.hpp"
#include "geometry/mesh_repair.hpp"

namespace softplan {
namespace {

constexpr double kPi = 3.14159265358979323846;

ObstacleHit analytic_hit(const Obstacle& o, const Vec3& p) {
  ObstacleHit hit;
  switch (o.kind) {
    case ObstacleKind::kPlane: {
      hit.signed_distance = dot(o.normal, p) - o.offset;
      hit.point = p - o.normal * hit.signed_distance;
      hit.normal = o.normal;
      break;
    }
    case ObstacleKind::kBox: {
      const SurfacePoint s = closest_point_on_box(p, {o.center, o.half_extents, o.rotation});
      hit.signed_distance = s.signed_distance;
      hit.point = s.point;
      hit.normal = s.normal;
      break;
    }
    case ObstacleKind::kSphere: {
      const Vec3 d = p - o.center;
      const double len = norm(d);
      hit.normal = len > 0.0 ? d / len : Vec3{0, 1, 0};
      hit.signed_distance = len - o.radius;
      hit.point = o.center + hit.normal * o.radius;
      break;
    }
    case ObstacleKind::kMesh:
      hit.signed_distance = std::numeric_limits<double>::infinity();
      break;
  }
  return hit;
}

// Whether an analytic obstacle's surface or inside can reach the box [lo, hi].
bool analytic_reaches(const Obstacle& o, const Vec3& lo, const Vec3& hi) {
  switch (o.kind) {
    case ObstacleKind::kPlane: {
      // The corner farthest against the normal has the least signed distance.
      const Vec3 corner{o.normal.x >= 0 ? lo.x : hi.x, o.normal.y >= 0 ? lo.y : hi.y,
                        o.normal.z >= 0 ? lo.z : hi.z};
      return dot(o.normal, corner) - o.offset <= 0.0;
    }
    case ObstacleKind::kSphere: {
      const Vec3 q = component_max(lo, component_min(o.center, hi));
      return squared_norm(q - o.center) <= o.radius * o.radius;
    }
    case ObstacleKind::kBox: {
      // The rotated box's world bounds: centre ± |R|·h, row by row.
      const auto extent = [&](const Vec3& row) {
        return std::abs(row.x) * o.half_extents.x + std::abs(row.y) * o.half_extents.y +
               std::abs(row.z) * o.half_extents.z;
      };
      const Vec3 reach{extent(o.rotation.rows[0]), extent(o.rotation.rows[1]),
                       extent(o.rotation.rows[2])};
      const Vec3 bmin = o.center - reach;
      const Vec3 bmax = o.center + reach;
      return bmin.x <= hi.x && bmax.x >= lo.x && bmin.y <= hi.y && bmax.y >= lo.y &&
             bmin.z <= hi.z && bmax.z >= lo.z;
    }
    case ObstacleKind::kMesh:
      return false;
  }
  return false;
}

// Nearer by unsigned distance; on a tie (the closest point on an edge or vertex shared by
// several faces) the face that has p in front wins, so a point just outside a convex edge is not
// taken for one behind the other face.
bool nearer_triangle(const ObstacleHit& a, const ObstacleHit& b) {
  const double da = std::abs(a.signed_distance);
  const double db = std::abs(b.signed_distance);
  if (std::abs(da - db) <= 1e-12 * std::max(1.0, db)) return a.signed_distance > b.signed_distance;
  return da < db;
}

// Ray–triangle crossing for the parity test (Möller–Trumbore). `degenerate` is set when the
// answer could flip under rounding: the ray grazes an edge or vertex, runs in the triangle's
// plane, or starts on it; the caller then tries another direction.
bool ray_crosses(const Vec3& origin, const Vec3& dir, const Vec3& a, const Vec3& b, const Vec3& c,
                 bool& degenerate) {
  constexpr double kEdge = 1e-9;
  const Vec3 e1 = b - a;
  const Vec3 e2 = c - a;
  const Vec3 pv = cross(dir, e2);
  const double det = dot(e1, pv);
  const double scale = norm(e1) * norm(e2) * norm(dir);
  if (std::abs(det) <= 1e-12 * scale) {
    // In-plane: crossing only if the ray touches the triangle, which is ambiguous anyway.
    const Vec3 n = cross(e1, e2);
    if (std::abs(dot(origin - a, n)) <= 1e-12 * norm(n) * (norm(e1) + norm(e2))) degenerate = true;
    return false;
  }
  const double inv = 1.0 / det;
  const Vec3 tv = origin - a;
  const double u = dot(tv, pv) * inv;
  if (u < -kEdge || u > 1.0 + kEdge) return false;
  const Vec3 qv = cross(tv, e1);
  const double v = dot(dir, qv) * inv;
  if (v < -kEdge || u + v > 1.0 + kEdge) return false;
  const double t = dot(e2, qv) * inv;
  if (t < -kEdge || t > 1.0 + kEdge) return false;
  if (u < kEdge || v < kEdge || u + v > 1.0 - kEdge || t < kEdge || t > 1.0 - kEdge) {
    degenerate = true;
    return false;
  }
  return true;
}

// Whether triangle f's bounding box meets the box [lo, hi] (touching counts): the exact test both
// broadphases apply after their conservative ones.
bool triangle_bounds_meet(const std::vector<Vec3>& vertices, const Face& f, const Vec3& lo,
                          const Vec3& hi) {
  const Vec3& a = vertices[static_cast<std::size_t>(f[0])];
  const Vec3& b = vertices[static_cast<std::size_t>(f[1])];
  const Vec3& c = vertices[static_cast<std::size_t>(f[2])];
  const Vec3 tmin = component_min(a, component_min(b, c));
  const Vec3 tmax = component_max(a, component_max(b, c));
  return !(tmin.x > hi.x || tmax.x < lo.x || tmin.y > hi.y || tmax.y < lo.y || tmin.z > hi.z ||
           tmax.z < lo.z);
}

}  // namespace

ObstacleField::ObstacleField(const std::vector<Obstacle>& obstacles, Broadphase broadphase)
    : obstacles_(obstacles), broadphase_(broadphase) {
  for (std::size_t oi = 0; oi < obstacles_.size(); ++oi) {
    Obstacle& o = obstacles_[oi];
    const auto index = static_cast<std::int32_t>(oi);
    if (o.motion.moving()) {  // MovingObstacles' business; kept in obstacles_ for its friction
      o.mesh = TriMesh{};
      o.mesh_parts.clear();
      continue;
    }
    if (o.kind == ObstacleKind::kMesh) {
      if (o.mesh_parts.empty() && !o.mesh.faces.empty()) {
        // Built in code rather than loaded: classify here (auto never fails).
        TriMesh mesh = o.mesh;
        RepairSummary ignored;
        Result<std::vector<MeshPart>> parts = classify_parts(mesh, o.sides, ignored, o.name);
        // `sides: solid` on an open mesh is the loader's error to report; here the mesh is kept
        // and classified as auto would, rather than dropped.
        if (!parts) parts = classify_parts(mesh, MeshSides::kAuto, ignored, o.name);
        if (parts) add_triangles(mesh, index, true, parts.value());
      } else {
        add_triangles(o.mesh, index, true, o.mesh_parts);
      }
      o.mesh = TriMesh{};  // the combined arrays hold it once
      o.mesh_parts.clear();
      o.mesh_parts.shrink_to_fit();
    } else if (o.kind == ObstacleKind::kBox) {
      all_analytic_.push_back(index);
      TriMesh tris = make_box(o.half_extents);
      transform_mesh(tris, o.rotation, 1.0, o.center);
      add_triangles(tris, index, false, {});
    } else {
      all_analytic_.push_back(index);
    }
  }
  face_normals_.reserve(mesh_faces_.size());
  for (const Face& f : mesh_faces_) {
    face_normals_.push_back(triangle_normal(mesh_vertices_[static_cast<std::size_t>(f[0])],
                                            mesh_vertices_[static_cast<std::size_t>(f[1])],
                                            mesh_vertices_[static_cast<std::size_t>(f[2])]));
  }
  bvh_ = TriangleBvh(mesh_vertices_, mesh_faces_);
}

void ObstacleField::add_triangles(const TriMesh& tris, std::int32_t obstacle, bool mesh_obstacle,
                                  std::span<const MeshPart> parts) {
  const auto base = static_cast<std::int32_t>(mesh_vertices_.size());
  const auto first_face = static_cast<std::int32_t>(mesh_faces_.size());
  mesh_vertices_.insert(mesh_vertices_.end(), tris.vertices.begin(), tris.vertices.end());
  for (const Face& f : tris.faces) {
    mesh_faces_.push_back({f[0] + base, f[1] + base, f[2] + base});
    face_obstacle_.push_back(obstacle);
    face_is_mesh_.push_back(mesh_obstacle ? 1 : 0);
    face_two_sided_.push_back(mesh_obstacle ? 1 : 0);  // parts below mark their solids
  }
  for (const MeshPart& part : parts) {
    if (!part.solid) continue;
    const SolidPart solid{first_face + part.first_face, first_face + part.end_face, {}};
    std::vector<Vec3> corners;
    for (std::int32_t t = solid.first_face; t < solid.end_face; ++t) {
      face_two_sided_[static_cast<std::size_t>(t)] = 0;
      for (const std::int32_t v : mesh_faces_[static_cast<std::size_t>(t)]) {
        corners.push_back(mesh_vertices_[static_cast<std::size_t>(v)]);
      }
    }
    solids_.push_back({solid.first_face, solid.end_face, bounding_box(corners)});
  }
}

template <class Visit>
void ObstacleField::for_each_triangle_in(const Vec3& lo, const Vec3& hi, Visit&& visit) const {
  // The exact double-precision box test after the hierarchy's conservative one, so both
  // broadphases hand the kernels the same triangles.
  auto exact = [&](std::int32_t t) {
    if (triangle_bounds_meet(mesh_vertices_, mesh_faces_[static_cast<std::size_t>(t)], lo, hi))
      visit(t);
  };
  if (broadphase_ == Broadphase::kBvh) {
    bvh_.for_each_candidate(lo, hi, exact);
    return;
  }
  for (std::int32_t t = 0; t < static_cast<std::int32_t>(mesh_faces_.size()); ++t) exact(t);
}

ObstacleHit ObstacleField::triangle_hit(std::int32_t t, const Vec3& p) const {
  const Face& f = mesh_faces_[static_cast<std::size_t>(t)];
  const Vec3& n = face_normals_[static_cast<std::size_t>(t)];
  ObstacleHit hit;
  hit.point = closest_point_on_triangle(p, mesh_vertices_[static_cast<std::size_t>(f[0])],
                                        mesh_vertices_[static_cast<std::size_t>(f[1])],
                                        mesh_vertices_[static_cast<std::size_t>(f[2])]);
  const Vec3 d = p - hit.point;
  const double len = norm(d);
  const bool in_front = dot(d, n) >= 0.0;
  if (face_two_sided_[static_cast<std::size_t>(t)] != 0) {
    // A sheet: unsigned distance, pushed back to whichever side p is on.
    hit.signed_distance = len;
    hit.normal = in_front ? n : -n;
  } else {
    // A solid's face: negative behind it; the normal pushes back out even from behind.
    hit.signed_distance = in_front ? len : -len;
    hit.normal = n;
  }
  hit.obstacle = face_obstacle_[static_cast<std::size_t>(t)];
  hit.triangle = t;
  return hit;
}

std::optional<ObstacleHit> ObstacleField::nearest(const Vec3& p, double max_distance) const {
  std::optional<ObstacleHit> best;
  auto consider = [&](const ObstacleHit& h) {
    if (h.signed_distance > max_distance) return;
    if (!best || h.signed_distance < best->signed_distance) best = h;
  };
  for (const std::int32_t oi : all_analytic_) {
    ObstacleHit h = analytic_hit(obstacles_[static_cast<std::size_t>(oi)], p);
    h.obstacle = oi;
    consider(h);
  }
  // For meshes, the nearest triangle by unsigned distance decides (then its side gives the sign).
  const double radius = std::max(max_distance, 0.0);
  double best_abs = radius;  // a mesh hit farther than this is none
  std::optional<ObstacleHit> mesh_best;
  const Vec3 r{radius, radius, radius};
  for_each_triangle_in(p - r, p + r, [&](std::int32_t t) {
    if (!is_mesh_face(t)) return;
    const ObstacleHit h = triangle_hit(t, p);
    if (std::abs(h.signed_distance) > best_abs) return;
    if (!mesh_best || nearer_triangle(h, *mesh_best)) {
      best_abs = std::abs(h.signed_distance);
      mesh_best = h;
    }
  });
  if (mesh_best) consider(*mesh_best);
  return best;
}

template <class ForEachTriangle>
void ObstacleField::collect_contacts(const Vec3& p, double margin,
                                     std::span<const std::int32_t> analytic,
                                     ForEachTriangle&& for_each_triangle,
                                     std::vector<ObstacleHit>& out) const {
  for (const std::int32_t oi : analytic) {
    ObstacleHit h = analytic_hit(obstacles_[static_cast<std::size_t>(oi)], p);
    if (h.signed_distance < margin) {
      h.obstacle = oi;
      out.push_back(h);
    }
  }
  // Per mesh obstacle, its nearest triangle by unsigned distance decides, and only if it is
  // near: a far triangle that merely has p behind its plane (the far side of a torus' tube) is no
  // contact. Legitimate depth is bounded by the margin plus one step's travel, which CCD keeps
  // below the margin, hence the search radius of twice the margin.
  const double radius = 2.0 * std::max(margin, 0.0);
  const std::size_t first = out.size();
  for_each_triangle(radius, [&](std::int32_t t) {
    if (!is_mesh_face(t)) return;
    const ObstacleHit h = triangle_hit(t, p);
    if (std::abs(h.signed_distance) > radius) return;
    for (std::size_t i = first; i < out.size(); ++i) {
      if (out[i].obstacle == h.obstacle) {
        if (nearer_triangle(h, out[i])) out[i] = h;
        return;
      }
    }
    out.push_back(h);
  });
  out.erase(std::remove_if(out.begin() + static_cast<std::ptrdiff_t>(first), out.end(),
                           [margin](const ObstacleHit& h) { return h.signed_distance >= margin; }),
            out.end());
}

void ObstacleField::contacts(const Vec3& p, double margin, std::vector<ObstacleHit>& out) const {
  collect_contacts(
      p, margin, all_analytic_,
      [&](double radius, auto&& visit) {
        const Vec3 r{radius, radius, radius};
        for_each_triangle_in(p - r, p + r, visit);
      },
      out);
}

void ObstacleField::contacts_among(const Vec3& p, double margin,
                                   std::span<const std::int32_t> analytic,
                                   std::span<const std::int32_t> triangles,
                                   std::vector<ObstacleHit>& out) const {
  collect_contacts(
      p, margin, analytic,
      [&](double radius, auto&& visit) {
        // The direct query's exact box test on p ± radius (for_each_triangle_in): a candidate
        // outside it is farther than the radius and would be rejected after its closest-point
        // computation anyway, so the same triangles reach the kernel, in the same order.
        const Vec3 r{radius, radius, radius};
        const Vec3 lo = p - r;
        const Vec3 hi = p + r;
        for (const std::int32_t t : triangles) {
          if (!is_mesh_face(t)) continue;
          if (triangle_bounds_meet(mesh_vertices_, mesh_faces_[static_cast<std::size_t>(t)], lo,
                                   hi))
            visit(t);
        }
      },
      out);
}

void ObstacleField::gather(const Vec3& lo, const Vec3& hi, FieldCandidates& out) const {
  out.clear();
  for (const std::int32_t oi : all_analytic_) {
    if (analytic_reaches(obstacles_[static_cast<std::size_t>(oi)], lo, hi)) {
      out.analytic.push_back(oi);
    }
  }
  for_each_triangle_in(lo, hi, [&](std::int32_t t) { out.triangles.push_back(t); });
}

bool ObstacleField::inside_part(const SolidPart& part, const Vec3& p) const {
  const Aabb& b = part.box;
  if (p.x < b.min.x || p.y < b.min.y || p.z < b.min.z || p.x > b.max.x || p.y > b.max.y ||
      p.z > b.max.z) {
    return false;
  }
  // Ray parity, robust by retrying: a ray that grazes an edge or vertex, or lies in a face's
  // plane, could be counted wrongly, so another direction is tried; when all three are
  // ambiguous the winding number decides.
  static constexpr std::array<Vec3, 3> kDirections{
      Vec3{0.5773, 0.5774, 0.5775}, Vec3{-0.6172, 0.3083, 0.7238}, Vec3{0.2673, -0.8018, 0.5345}};
  const double length = 2.0 * norm(b.max - b.min) + 1.0;
  for (const Vec3& direction : kDirections) {
    const Vec3 dir = normalized(direction) * length;
    bool degenerate = false;
    int crossings = 0;
    auto test = [&](std::int32_t t) {
      if (t < part.first_face || t >= part.end_face) return;
      const Face& f = mesh_faces_[static_cast<std::size_t>(t)];
      if (ray_crosses(p, dir, mesh_vertices_[static_cast<std::size_t>(f[0])],
                      mesh_vertices_[static_cast<std::size_t>(f[1])],
                      mesh_vertices_[static_cast<std::size_t>(f[2])], degenerate)) {
        ++crossings;
      }
    };
    if (broadphase_ == Broadphase::kBvh) {
      bvh_.for_each_on_segment(p, p + dir, test);
    } else {
      for (std::int32_t t = part.first_face; t < part.end_face; ++t) test(t);
    }
    if (!degenerate) return (crossings % 2) == 1;
  }
  // Every ray grazed an edge or vertex: the generalised winding number decides (±1 inside a
  // closed outward surface, 0 outside), exact up to rounding whatever the alignment.
  return std::abs(winding_number(part, p)) > 0.5;
}

double ObstacleField::winding_number(const SolidPart& part, const Vec3& p) const {
  // Σ Ω_t / 4π over the part's triangles, Ω from Van Oosterom and Strackee (1983):
  // tan(Ω/2) = a·(b×c) / (|a||b||c| + (a·b)|c| + (b·c)|a| + (c·a)|b|), a, b, c relative to p.
  double total = 0.0;
  for (std::int32_t t = part.first_face; t < part.end_face; ++t) {
    const Face& f = mesh_faces_[static_cast<std::size_t>(t)];
    const Vec3 a = mesh_vertices_[static_cast<std::size_t>(f[0])] - p;
    const Vec3 b = mesh_vertices_[static_cast<std::size_t>(f[1])] - p;
    const Vec3 c = mesh_vertices_[static_cast<std::size_t>(f[2])] - p;
    const double la = norm(a);
    const double lb = norm(b);
    const double lc = norm(c);
    const double numerator = dot(a, cross(b, c));
    const double denominator = la * lb * lc + dot(a, b) * lc + dot(b, c) * la + dot(c, a) * lb;
    total += 2.0 * std::atan2(numerator, denominator);
  }
  return total / (4.0 * kPi);
}

bool ObstacleField::inside_mesh_solid(const Vec3& p) const {
  return std::any_of(solids_.begin(), solids_.end(),
                     [&](const SolidPart& s) { return inside_part(s, p); });
}

bool ObstacleField::inside(std::int32_t obstacle, const Vec3& p) const {
  if (obstacle < 0 || static_cast<std::size_t>(obstacle) >= obstacles_.size()) return false;
  const Obstacle& o = obstacles_[static_cast<std::size_t>(obstacle)];
  if (o.motion.moving()) return false;  // not in this field (MovingObstacles::inside)
  if (o.kind != ObstacleKind::kMesh) return analytic_hit(o, p).signed_distance < 0.0;
  return std::any_of(solids_.begin(), solids_.end(), [&](const SolidPart& s) {
    return s.first_face < s.end_face &&
           face_obstacle_[static_cast<std::size_t>(s.first_face)] == obstacle && inside_part(s, p);
  });
}

bool ObstacleField::is_clear(const Vec3& p, double clearance) const {
  const std::optional<ObstacleHit> hit = nearest(p, clearance);
  if (hit && hit->signed_distance < clearance) return false;
  return !inside_mesh_solid(p);
}

template <class ForEachTriangle>
std::optional<ObstacleField::SweepHit> ObstacleField::sweep_over(
    const Vec3& p0, const Vec3& p1, std::span<const std::int32_t> analytic,
    ForEachTriangle&& for_each_triangle) const {
  std::optional<SweepHit> best;
  auto consider = [&](double t, const Vec3& n, std::int32_t obstacle) {
    if (!best || t < best->t) best = SweepHit{t, n, obstacle};
  };
  const Vec3 d = p1 - p0;
  for (const std::int32_t oi : analytic) {
    const Obstacle& o = obstacles_[static_cast<std::size_t>(oi)];
    if (o.kind == ObstacleKind::kPlane) {
      const double s0 = dot(o.normal, p0) - o.offset;
      const double s1 = dot(o.normal, p1) - o.offset;
      if (s0 >= 0.0 && s1 < 0.0) consider(s0 / (s0 - s1), o.normal, oi);
    } else if (o.kind == ObstacleKind::kSphere) {
      // |p0 + t d − c|² = r², entering root.
      const Vec3 m = p0 - o.center;
      const double a = dot(d, d);
      const double b = dot(m, d);
      const double c = dot(m, m) - o.radius * o.radius;
      if (c < 0.0 || a <= 0.0) continue;  // starts inside (contacts handle it) or no motion
      const double disc = b * b - a * c;
      if (disc < 0.0 || b >= 0.0) continue;
      const double t = (-b - std::sqrt(disc)) / a;
      if (t >= 0.0 && t <= 1.0) consider(t, normalized(m + d * t), oi);
    }
  }
  for_each_triangle([&](std::int32_t t) {
    const Vec3& n = face_normals_[static_cast<std::size_t>(t)];
    const Face& f = mesh_faces_[static_cast<std::size_t>(t)];
    const Vec3& a = mesh_vertices_[static_cast<std::size_t>(f[0])];
    const double s0 = dot(n, p0 - a);
    const double s1 = dot(n, p1 - a);
    // An entry goes from the front of the face's plane to behind it within the step (a sheet:
    // from either side to the other); most candidates (a node resting above a floor) stay on one
    // side and are rejected here.
    Vec3 facing = n;
    if (face_two_sided_[static_cast<std::size_t>(t)] != 0) {
      // Landing exactly on the sheet counts: the contact pass could not tell its side.
      if (!((s0 > 0.0 && s1 <= 0.0) || (s0 < 0.0 && s1 >= 0.0))) return;
      if (s0 < 0.0) facing = -n;
    } else if (!(s0 >= 0.0 && s1 < 0.0)) {
      return;
    }
    const Vec3& b = mesh_vertices_[static_cast<std::size_t>(f[1])];
    const Vec3& c = mesh_vertices_[static_cast<std::size_t>(f[2])];
    if (const std::optional<double> hit = segment_triangle_intersection(p0, p1, a, b, c)) {
      consider(*hit, facing, face_obstacle_[static_cast<std::size_t>(t)]);
    }
  });
  return best;
}

std::optional<ObstacleField::SweepHit> ObstacleField::sweep(const Vec3& p0, const Vec3& p1) const {
  return sweep_over(p0, p1, all_analytic_, [&](auto&& visit) {
    if (mesh_faces_.empty()) return;
    for_each_triangle_in(component_min(p0, p1), component_max(p0, p1), visit);
  });
}

std::optional<ObstacleField::SweepHit> ObstacleField::sweep_among(
    const Vec3& p0, const Vec3& p1, std::span<const std::int32_t> analytic,
    std::span<const std::int32_t> triangles) const {
  return sweep_over(p0, p1, analytic, [&](auto&& visit) {
    for (const std::int32_t t : triangles) visit(t);
  });
}

std::size_t ObstacleField::memory_bytes() const {
  auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  return bytes(mesh_vertices_) + bytes(mesh_faces_) + bytes(face_obstacle_) + bytes(face_normals_) +
         bytes(face_two_sided_) + bytes(face_is_mesh_) + bytes(solids_) + bytes(all_analytic_) +
         bvh_.memory_bytes();
}

}  // namespace softplan
