#include "softplan/scene/obstacle_field.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "softplan/geometry/closest_point.hpp"
#include "softplan/geometry/generators.hpp"
#include "softplan/geometry/measures.hpp"
#include "softplan/geometry/topology.hpp"

namespace softplan {
namespace {

bool is_closed(const TriMesh& mesh) {
  // Closed when every edge has two faces: edges·2 == faces·3 and no edge is used once or thrice.
  std::vector<Edge> half;
  half.reserve(mesh.faces.size() * 3);
  for (const Face& f : mesh.faces)
    for (int k = 0; k < 3; ++k)
      half.push_back({std::min(f[k], f[(k + 1) % 3]), std::max(f[k], f[(k + 1) % 3])});
  std::sort(half.begin(), half.end());
  for (std::size_t i = 0; i < half.size();) {
    std::size_t j = i + 1;
    while (j < half.size() && half[j] == half[i]) ++j;
    if (j - i != 2) return false;
    i = j;
  }
  return !half.empty();
}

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

}  // namespace

ObstacleField::ObstacleField(const std::vector<Obstacle>& obstacles, Broadphase broadphase)
    : obstacles_(obstacles), broadphase_(broadphase) {
  for (std::size_t oi = 0; oi < obstacles_.size(); ++oi) {
    const Obstacle& o = obstacles_[oi];
    TriMesh tris;
    if (o.kind == ObstacleKind::kMesh) {
      tris = o.mesh;
    } else if (o.kind == ObstacleKind::kBox) {
      tris = make_box(o.half_extents);
      transform_mesh(tris, o.rotation, 1.0, o.center);
    } else {
      continue;
    }
    const auto base = static_cast<std::int32_t>(mesh_vertices_.size());
    const auto first_face = static_cast<std::int32_t>(mesh_faces_.size());
    mesh_vertices_.insert(mesh_vertices_.end(), tris.vertices.begin(), tris.vertices.end());
    for (const Face& f : tris.faces) {
      mesh_faces_.push_back({f[0] + base, f[1] + base, f[2] + base});
      face_obstacle_.push_back(static_cast<std::int32_t>(oi));
    }
    if (o.kind == ObstacleKind::kMesh) {
      mesh_ranges_.push_back({static_cast<std::int32_t>(oi), first_face,
                              static_cast<std::int32_t>(mesh_faces_.size()),
                              bounding_box(tris.vertices), is_closed(tris)});
    }
  }
  face_normals_.reserve(mesh_faces_.size());
  face_offsets_.reserve(mesh_faces_.size());
  face_boxes_.reserve(mesh_faces_.size());
  for (const Face& f : mesh_faces_) {
    const Vec3 n =
        triangle_normal(mesh_vertices_[f[0]], mesh_vertices_[f[1]], mesh_vertices_[f[2]]);
    face_normals_.push_back(n);
    face_offsets_.push_back(dot(n, mesh_vertices_[f[0]]));
    const Vec3& a = mesh_vertices_[f[0]];
    const Vec3& b = mesh_vertices_[f[1]];
    const Vec3& c = mesh_vertices_[f[2]];
    face_boxes_.push_back(
        {component_min(a, component_min(b, c)), component_max(a, component_max(b, c))});
  }
  grid_ = TriangleGrid(mesh_vertices_, mesh_faces_);
}

template <class Visit>
void ObstacleField::for_each_triangle_in(const Vec3& lo, const Vec3& hi, Visit&& visit) const {
  if (broadphase_ == Broadphase::kTriangleGrid) {
    grid_.for_each_candidate(lo, hi, visit);
    return;
  }
  for (std::int32_t t = 0; t < static_cast<std::int32_t>(mesh_faces_.size()); ++t) visit(t);
}

template <class Visit>
void ObstacleField::for_each_mesh_triangle_near(const Vec3& p, double radius, Visit&& visit) const {
  if (mesh_ranges_.empty()) return;
  const Vec3 r{radius, radius, radius};
  const Vec3 lo = p - r;
  const Vec3 hi = p + r;
  for_each_triangle_in(lo, hi, [&](std::int32_t t) {
    // A triangle whose box misses the query box is farther than `radius`: skip the exact test.
    const Aabb& box = face_boxes_[t];
    if (box.min.x > hi.x || box.max.x < lo.x || box.min.y > hi.y || box.max.y < lo.y ||
        box.min.z > hi.z || box.max.z < lo.z) {
      return;
    }
    if (obstacles_[face_obstacle_[t]].kind == ObstacleKind::kMesh) visit(t);
  });
}

// One-sided distance to triangle t (unit normal n): negative behind the face.
static ObstacleHit triangle_hit(const std::vector<Vec3>& v, const Face& f, const Vec3& n,
                                const Vec3& p) {
  ObstacleHit hit;
  hit.point = closest_point_on_triangle(p, v[f[0]], v[f[1]], v[f[2]]);
  const Vec3 d = p - hit.point;
  const double len = norm(d);
  const double side = dot(d, n);
  hit.signed_distance = side < 0.0 ? -len : len;
  hit.normal = n;  // the face normal: pushes back to the outside even from behind
  return hit;
}

// Nearer by unsigned distance; on a tie (the closest point on an edge or vertex shared by
// several faces) the face that has p in front wins, so a point just outside a convex edge is not
// taken for one behind the other face.
static bool nearer_triangle(const ObstacleHit& a, const ObstacleHit& b) {
  const double da = std::abs(a.signed_distance);
  const double db = std::abs(b.signed_distance);
  if (std::abs(da - db) <= 1e-12 * std::max(1.0, db)) return a.signed_distance > b.signed_distance;
  return da < db;
}

std::optional<ObstacleHit> ObstacleField::nearest(const Vec3& p, double max_distance) const {
  std::optional<ObstacleHit> best;
  auto consider = [&](const ObstacleHit& h) {
    if (h.signed_distance > max_distance) return;
    if (!best || h.signed_distance < best->signed_distance) best = h;
  };
  for (std::size_t oi = 0; oi < obstacles_.size(); ++oi) {
    if (obstacles_[oi].kind == ObstacleKind::kMesh) continue;
    ObstacleHit h = analytic_hit(obstacles_[oi], p);
    h.obstacle = static_cast<std::int32_t>(oi);
    consider(h);
  }
  // For meshes, the nearest triangle by unsigned distance decides (then its side gives the sign).
  double best_abs = std::max(max_distance, 0.0);  // a mesh hit farther than this is none
  std::optional<ObstacleHit> mesh_best;
  for_each_mesh_triangle_near(p, max_distance, [&](std::int32_t t) {
    ObstacleHit h = triangle_hit(mesh_vertices_, mesh_faces_[t], face_normals_[t], p);
    if (std::abs(h.signed_distance) > best_abs) return;
    h.obstacle = face_obstacle_[t];
    h.triangle = t;
    if (!mesh_best || nearer_triangle(h, *mesh_best)) {
      best_abs = std::abs(h.signed_distance);
      mesh_best = h;
    }
  });
  if (mesh_best) consider(*mesh_best);
  return best;
}

void ObstacleField::contacts(const Vec3& p, double margin, std::vector<ObstacleHit>& out) const {
  for (std::size_t oi = 0; oi < obstacles_.size(); ++oi) {
    if (obstacles_[oi].kind == ObstacleKind::kMesh) continue;
    ObstacleHit h = analytic_hit(obstacles_[oi], p);
    if (h.signed_distance < margin) {
      h.obstacle = static_cast<std::int32_t>(oi);
      out.push_back(h);
    }
  }
  if (mesh_ranges_.empty()) return;
  // Per mesh obstacle, its nearest triangle by unsigned distance decides, and only if it is
  // near: a far triangle that merely has p behind its plane (the far side of a torus' tube) is no
  // contact. Legitimate depth is bounded by the margin plus one step's travel, which CCD keeps
  // below the margin, hence the search radius of twice the margin.
  const double radius = 2.0 * std::max(margin, 0.0);
  const std::size_t first = out.size();
  for_each_mesh_triangle_near(p, radius, [&](std::int32_t t) {
    ObstacleHit h = triangle_hit(mesh_vertices_, mesh_faces_[t], face_normals_[t], p);
    if (std::abs(h.signed_distance) > radius) return;
    h.obstacle = face_obstacle_[t];
    h.triangle = t;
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

bool ObstacleField::inside_closed_mesh(const MeshRange& range, const Vec3& p) const {
  if (!range.closed) return false;
  const Aabb& b = range.box;
  if (p.x < b.min.x || p.y < b.min.y || p.z < b.min.z || p.x > b.max.x || p.y > b.max.y ||
      p.z > b.max.z) {
    return false;
  }
  // Ray parity along a fixed, irrational-ish direction (avoids grazing axis-aligned edges).
  const Vec3 dir = normalized(Vec3{0.5773, 0.5774, 0.5775}) * (2.0 * norm(b.max - b.min) + 1.0);
  int crossings = 0;
  for (std::int32_t t = range.first_face; t < range.end_face; ++t) {
    const Face& f = mesh_faces_[t];
    if (segment_triangle_intersection(p, p + dir, mesh_vertices_[f[0]], mesh_vertices_[f[1]],
                                      mesh_vertices_[f[2]])) {
      ++crossings;
    }
  }
  return (crossings % 2) == 1;
}

bool ObstacleField::is_clear(const Vec3& p, double clearance) const {
  const std::optional<ObstacleHit> hit = nearest(p, clearance);
  if (hit && hit->signed_distance < clearance) return false;
  return std::none_of(mesh_ranges_.begin(), mesh_ranges_.end(),
                      [&](const MeshRange& r) { return inside_closed_mesh(r, p); });
}

std::optional<ObstacleField::SweepHit> ObstacleField::sweep(const Vec3& p0, const Vec3& p1) const {
  std::optional<SweepHit> best;
  auto consider = [&](double t, const Vec3& n, std::int32_t obstacle) {
    if (!best || t < best->t) best = SweepHit{t, n, obstacle};
  };
  const Vec3 d = p1 - p0;
  for (std::size_t oi = 0; oi < obstacles_.size(); ++oi) {
    const Obstacle& o = obstacles_[oi];
    if (o.kind == ObstacleKind::kPlane) {
      const double s0 = dot(o.normal, p0) - o.offset;
      const double s1 = dot(o.normal, p1) - o.offset;
      if (s0 >= 0.0 && s1 < 0.0) consider(s0 / (s0 - s1), o.normal, static_cast<std::int32_t>(oi));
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
      if (t >= 0.0 && t <= 1.0) {
        consider(t, normalized(m + d * t), static_cast<std::int32_t>(oi));
      }
    }
  }
  if (!grid_.empty()) {
    const Vec3 lo = component_min(p0, p1);
    const Vec3 hi = component_max(p0, p1);
    for_each_triangle_in(lo, hi, [&](std::int32_t t) {
      const Vec3& n = face_normals_[t];
      if (dot(d, n) >= 0.0) return;  // leaving or grazing: not an entry
      // An entry goes from the front of the face's plane to behind it within the step; most
      // candidates (a node resting above a floor) stay in front and are rejected here.
      if (dot(n, p0) < face_offsets_[t] || dot(n, p1) > face_offsets_[t]) return;
      const Face& f = mesh_faces_[t];
      const Vec3& a = mesh_vertices_[f[0]];
      const Vec3& b = mesh_vertices_[f[1]];
      const Vec3& c = mesh_vertices_[f[2]];
      if (const std::optional<double> hit = segment_triangle_intersection(p0, p1, a, b, c)) {
        consider(*hit, n, face_obstacle_[t]);
      }
    });
  }
  return best;
}

}  // namespace softplan
