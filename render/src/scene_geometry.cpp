#include "scene_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "softplan/render/camera.hpp"
#include "softplan/render/renderer.hpp"

namespace softplan::render::detail {
namespace {

LitVertex lit(const Vec3& p, const Vec3& n, const Rgb& c) {
  LitVertex v{};
  set3(v.position, p);
  set3(v.normal, n);
  v.colour[0] = c.r;
  v.colour[1] = c.g;
  v.colour[2] = c.b;
  return v;
}

LineVertex line(const Vec3& p, const Rgb& c, float alpha) {
  LineVertex v{};
  set3(v.position, p);
  v.colour[0] = c.r;
  v.colour[1] = c.g;
  v.colour[2] = c.b;
  v.colour[3] = alpha;
  return v;
}

void add_flat_triangle(std::vector<LitVertex>& out, const Vec3& a, const Vec3& b, const Vec3& c,
                       const Rgb& colour) {
  const Vec3 n = normalized(cross(b - a, c - a));
  out.push_back(lit(a, n, colour));
  out.push_back(lit(b, n, colour));
  out.push_back(lit(c, n, colour));
}

// Two unit vectors completing `n` to an orthonormal basis.
void tangents(const Vec3& n, Vec3& t1, Vec3& t2) {
  t1 = normalized(cross(std::abs(n.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0}, n));
  t2 = cross(n, t1);
}

// Half-width of the box along unit direction d (its support function about the centre).
double box_half_width(const Aabb& box, const Vec3& d) {
  const Vec3 h = 0.5 * (box.max - box.min);
  return std::abs(d.x) * h.x + std::abs(d.y) * h.y + std::abs(d.z) * h.z;
}

void add_plane(std::vector<LitVertex>& out, const Obstacle& plane, const Aabb& bounds) {
  const Vec3 n = normalized(plane.normal);
  const Vec3 centre = 0.5 * (bounds.min + bounds.max);
  const Vec3 origin = centre - (dot(n, centre) - plane.offset) * n;
  Vec3 t1;
  Vec3 t2;
  tangents(n, t1, t2);
  // An infinite plane, shown as a square reaching one bounds diagonal past the bounds' centre.
  const double half = std::max(norm(bounds.max - bounds.min), 1e-3);
  const Vec3 a = origin - half * t1 - half * t2;
  const Vec3 b = origin + half * t1 - half * t2;
  const Vec3 c = origin + half * t1 + half * t2;
  const Vec3 d = origin - half * t1 + half * t2;
  // (t1, t2, n) is right-handed, so a-b-c is CCW seen from the normal's side.
  for (const Vec3& p : {a, b, c, a, c, d}) out.push_back(lit(p, n, Palette::kPlane));
}

void add_box(std::vector<LitVertex>& out, const Obstacle& box) {
  // Each face: outward normal axis, and two tangent axes with tangent1 × tangent2 = normal.
  for (int axis = 0; axis < 3; ++axis) {
    for (const double sign : {-1.0, 1.0}) {
      Vec3 n;
      n[axis] = sign;
      Vec3 u;
      u[(axis + 1) % 3] = 1.0;
      Vec3 v = cross(n, u);
      auto corner = [&](double su, double sv) {
        Vec3 local;
        for (int i = 0; i < 3; ++i) {
          local[i] = (n[i] + su * u[i] + sv * v[i]) * box.half_extents[i];
        }
        return box.rotation * local + box.center;
      };
      const Vec3 a = corner(-1, -1);
      const Vec3 b = corner(1, -1);
      const Vec3 c = corner(1, 1);
      const Vec3 d = corner(-1, 1);
      const Vec3 world_n = normalized(box.rotation * n);
      for (const Vec3& p : {a, b, c, a, c, d}) out.push_back(lit(p, world_n, Palette::kBox));
    }
  }
}

void add_sphere(std::vector<LitVertex>& out, const Obstacle& sphere, const UnitSphere& unit) {
  for (const std::uint32_t i : unit.indices) {
    const std::size_t k = 3 * static_cast<std::size_t>(i);
    const Vec3 n{unit.positions[k], unit.positions[k + 1], unit.positions[k + 2]};
    out.push_back(lit(sphere.center + sphere.radius * n, n, Palette::kSphere));
  }
}

void add_mesh(std::vector<LitVertex>& out, const Obstacle& mesh, const Vec3& offset = {}) {
  const auto& v = mesh.mesh.vertices;
  for (const Face& f : mesh.mesh.faces) {
    if (std::any_of(f.begin(), f.end(), [&](std::int32_t i) {
          return i < 0 || static_cast<std::size_t>(i) >= v.size();
        })) {
      continue;
    }
    add_flat_triangle(out, v[f[0]] + offset, v[f[1]] + offset, v[f[2]] + offset, Palette::kMesh);
  }
}

void add_segment(std::vector<LineVertex>& out, const Vec3& a, const Vec3& b, const Rgb& c,
                 float alpha) {
  out.push_back(line(a, c, alpha));
  out.push_back(line(b, c, alpha));
}

}  // namespace

void build_moving_triangles(std::span<const Obstacle> obstacles, double t,
                            std::vector<LitVertex>& out) {
  out.clear();
  static const UnitSphere sphere = make_unit_sphere(24, 48);
  for (const Obstacle& o : obstacles) {
    if (!o.motion.moving()) continue;
    Obstacle moved = o;
    const Vec3 d = motion_offset(o.motion, t);
    moved.center += d;
    switch (o.kind) {
      case ObstacleKind::kBox:
        add_box(out, moved);
        break;
      case ObstacleKind::kSphere:
        add_sphere(out, moved, sphere);
        break;
      case ObstacleKind::kMesh:
        add_mesh(out, o, d);
        break;
      case ObstacleKind::kPlane:  // never moves (the loader refuses it)
        break;
    }
  }
}

UnitSphere make_unit_sphere(int rings, int segments) {
  UnitSphere s;
  for (int r = 0; r <= rings; ++r) {
    const double theta = std::numbers::pi * r / rings;  // from the +y pole
    for (int k = 0; k <= segments; ++k) {
      const double phi = 2.0 * std::numbers::pi * k / segments;
      s.positions.push_back(static_cast<float>(std::sin(theta) * std::cos(phi)));
      s.positions.push_back(static_cast<float>(std::cos(theta)));
      s.positions.push_back(static_cast<float>(-std::sin(theta) * std::sin(phi)));
    }
  }
  const auto row = static_cast<std::uint32_t>(segments + 1);
  for (int r = 0; r < rings; ++r) {
    for (int k = 0; k < segments; ++k) {
      const std::uint32_t a = static_cast<std::uint32_t>(r) * row + static_cast<std::uint32_t>(k);
      const std::uint32_t b = a + row;
      // CCW from outside: with phi increasing clockwise seen from +y (z = −sin φ).
      if (r != 0) s.indices.insert(s.indices.end(), {a, b, a + 1});
      if (r != rings - 1) s.indices.insert(s.indices.end(), {a + 1, b, b + 1});
    }
  }
  return s;
}

double grid_spacing(double extent, int target_lines) {
  const double raw = extent / std::max(target_lines, 1);
  if (!(raw > 0.0) || !std::isfinite(raw)) return 1.0;
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0}) {
    if (m * decade >= raw) return m * decade;
  }
  return 10.0 * decade;
}

namespace {

// The static obstacles' triangles into `out`; returns the first plane facing up (the floor), if
// any.
const Obstacle* add_static_obstacles(const Scene& scene, const Vec3& up, StaticScene& out) {
  const Aabb& bounds = scene.world.bounds;
  const UnitSphere sphere = make_unit_sphere(24, 48);
  const Obstacle* floor = nullptr;
  for (const Obstacle& o : scene.obstacles) {
    if (o.motion.moving()) continue;  // build_moving_triangles, every frame
    switch (o.kind) {
      case ObstacleKind::kPlane:
        add_plane(out.plane_triangles, o, bounds);
        if (floor == nullptr && dot(normalized(o.normal), up) > 0.99) floor = &o;
        break;
      case ObstacleKind::kBox:
        add_box(out.solid_triangles, o);
        break;
      case ObstacleKind::kSphere:
        add_sphere(out.solid_triangles, o, sphere);
        break;
      case ObstacleKind::kMesh:
        add_mesh(out.solid_triangles, o);
        break;
    }
  }

  return floor;
}

// Lines at integer multiples of a round spacing across the bounds (counted, not accumulated, so
// none drifts), on the floor plane or, without one, across the bottom face of the bounds.
void add_ground_grid(const Aabb& bounds, const Vec3& up, const Obstacle* floor,
                     std::vector<LineVertex>& lines) {
  const Vec3 centre = 0.5 * (bounds.min + bounds.max);
  const double diagonal = std::max(norm(bounds.max - bounds.min), 1e-3);
  Vec3 grid_origin = centre - box_half_width(bounds, up) * up;
  if (floor != nullptr) {
    const Vec3 n = normalized(floor->normal);
    grid_origin = centre - (dot(n, centre) - floor->offset) * n;
  }
  grid_origin += 1e-4 * diagonal * up;
  Vec3 t1;
  Vec3 t2;
  tangents(up, t1, t2);
  if (std::abs(up.y) > 0.99) {  // y up: grid lines along x and z, as one expects
    t1 = {1, 0, 0};
    t2 = cross(up, t1);
  }
  const double half1 = box_half_width(bounds, t1);
  const double half2 = box_half_width(bounds, t2);
  const double spacing = grid_spacing(2.0 * std::max(half1, half2), 20);
  const double o1 = dot(grid_origin, t1);
  const double o2 = dot(grid_origin, t2);
  const Vec3 base = grid_origin - o1 * t1 - o2 * t2;  // the grid's own origin (world 0 in-plane)
  const double lo1 = dot(centre, t1) - half1;
  const double hi1 = dot(centre, t1) + half1;
  const double lo2 = dot(centre, t2) - half2;
  const double hi2 = dot(centre, t2) + half2;
  constexpr float kGridAlpha = 0.6F;
  for (auto i = static_cast<long>(std::ceil(lo1 / spacing));
       static_cast<double>(i) * spacing <= hi1 + 1e-9 * spacing; ++i) {
    const double s = static_cast<double>(i) * spacing;
    add_segment(lines, base + s * t1 + lo2 * t2, base + s * t1 + hi2 * t2, Palette::kGrid,
                kGridAlpha);
  }
  for (auto i = static_cast<long>(std::ceil(lo2 / spacing));
       static_cast<double>(i) * spacing <= hi2 + 1e-9 * spacing; ++i) {
    const double s = static_cast<double>(i) * spacing;
    add_segment(lines, base + lo1 * t1 + s * t2, base + hi1 * t1 + s * t2, Palette::kGrid,
                kGridAlpha);
  }
}

// The 12 edges of the bounds, faint.
void add_bounds_edges(const Aabb& bounds, std::vector<LineVertex>& lines) {
  for (int i = 0; i < 8; ++i) {
    for (int axis = 0; axis < 3; ++axis) {
      if ((i & (1 << axis)) != 0) continue;
      const int j = i | (1 << axis);
      auto corner = [&](int c) {
        return Vec3{(c & 1) != 0 ? bounds.max.x : bounds.min.x,
                    (c & 2) != 0 ? bounds.max.y : bounds.min.y,
                    (c & 4) != 0 ? bounds.max.z : bounds.min.z};
      };
      add_segment(lines, corner(i), corner(j), Palette::kBounds, 0.35F);
    }
  }
}

}  // namespace

StaticScene build_static_scene(const Scene& scene) {
  StaticScene out;
  const Vec3 up = scene_up(scene);
  const Obstacle* floor = add_static_obstacles(scene, up, out);
  add_ground_grid(scene.world.bounds, up, floor, out.grid_lines);
  add_bounds_edges(scene.world.bounds, out.bounds_lines);
  return out;
}

void build_body_vertices(std::span<const Vec3> positions, std::span<const Face> faces,
                         std::span<const double> node_strain, double strain_limit,
                         std::vector<LitVertex>& out) {
  const std::size_t n = positions.size();
  std::vector<Vec3> normals(n);
  for (const Face& f : faces) {
    if (std::any_of(f.begin(), f.end(),
                    [n](std::int32_t i) { return i < 0 || static_cast<std::size_t>(i) >= n; })) {
      continue;
    }
    // |(b − a) × (c − a)| = twice the area: weighting by area is the cross product itself.
    const Vec3 w = cross(positions[f[1]] - positions[f[0]], positions[f[2]] - positions[f[0]]);
    for (const std::int32_t i : f) normals[i] += w;
  }
  out.resize(n);
  const bool has_strain = node_strain.size() == n;
  const Rgb rest = strain_colour(0.0, strain_limit);
  for (std::size_t i = 0; i < n; ++i) {
    const Rgb c = has_strain ? strain_colour(node_strain[i], strain_limit) : rest;
    out[i] = lit(positions[i], normalized(normals[i]), c);
  }
}

namespace {

double distance_to_polyline(const Vec3& p, const std::vector<Vec3>& path) {
  if (path.size() == 1) return norm(p - path.front());
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Vec3 d = path[i] - path[i - 1];
    const double length2 = dot(d, d);
    const double t = length2 > 0.0 ? std::clamp(dot(p - path[i - 1], d) / length2, 0.0, 1.0) : 0.0;
    best = std::min(best, norm(p - (path[i - 1] + t * d)));
  }
  return best;
}

}  // namespace

OverlaySelection select_overlay(const RoadmapOverlay& overlay, double radius) {
  OverlaySelection out;
  const std::size_t m = overlay.milestones.size();
  const bool everything = overlay.path.empty() || radius < 0.0;
  out.milestone_shown.assign(m, everything);
  if (!everything) {
    for (std::size_t i = 0; i < m; ++i)
      out.milestone_shown[i] = distance_to_polyline(overlay.milestones[i], overlay.path) <= radius;
  }
  for (const Edge& e : overlay.links) {
    const bool valid = e[0] >= 0 && e[1] >= 0 && static_cast<std::size_t>(e[0]) < m &&
                       static_cast<std::size_t>(e[1]) < m;
    if (valid && out.milestone_shown[static_cast<std::size_t>(e[0])] &&
        out.milestone_shown[static_cast<std::size_t>(e[1])])
      out.links.push_back(e);
  }
  if (overlay.active) {
    for (std::size_t i = 1; i < overlay.path.size(); ++i)
      if (norm(overlay.path[i] - *overlay.active) < 1e-9) out.active_segment = static_cast<int>(i);
  }
  return out;
}

}  // namespace softplan::render::detail
