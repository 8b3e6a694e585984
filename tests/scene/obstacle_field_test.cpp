#include "scene/obstacle_field.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <optional>
#include <random>
#include <utility>
#include <vector>

#include "geometry/generators.hpp"
#include "geometry/measures.hpp"
#include "geometry/mesh_repair.hpp"

namespace softplan {
namespace {

Obstacle plane_y0() {
  Obstacle o;
  o.kind = ObstacleKind::kPlane;
  o.normal = {0, 1, 0};
  o.offset = 0.0;
  return o;
}

Obstacle box_at(const Vec3& c, const Vec3& h) {
  Obstacle o;
  o.kind = ObstacleKind::kBox;
  o.center = c;
  o.half_extents = h;
  return o;
}

Obstacle sphere_at(const Vec3& c, double r) {
  Obstacle o;
  o.kind = ObstacleKind::kSphere;
  o.center = c;
  o.radius = r;
  return o;
}

Obstacle mesh_of(TriMesh m) {
  Obstacle o;
  o.kind = ObstacleKind::kMesh;
  o.mesh = std::move(m);
  return o;
}

TEST(ObstacleField, NearestPicksTheClosestSurfaceWithSign) {
  const ObstacleField field(
      {plane_y0(), box_at({3, 1, 0}, {0.5, 0.5, 0.5}), sphere_at({-3, 1, 0}, 0.5)});
  const auto above_plane = field.nearest({0, 0.25, 0}, 1.0);
  ASSERT_TRUE(above_plane);
  EXPECT_EQ(above_plane->obstacle, 0);
  EXPECT_NEAR(above_plane->signed_distance, 0.25, 1e-15);
  const auto near_box = field.nearest({3, 1, 0.7}, 1.0);
  ASSERT_TRUE(near_box);
  EXPECT_EQ(near_box->obstacle, 1);
  EXPECT_NEAR(near_box->signed_distance, 0.2, 1e-12);
  EXPECT_NEAR(near_box->normal.z, 1.0, 1e-12);
  const auto in_sphere = field.nearest({-3, 1.25, 0}, 0.01);
  ASSERT_TRUE(in_sphere);
  EXPECT_NEAR(in_sphere->signed_distance, -0.25, 1e-12);
  EXPECT_FALSE(field.nearest({0, 3, 3}, 0.5));
}

TEST(ObstacleField, OpenMeshIsATwoSidedSheet) {
  // A 2×2 floor of two triangles facing +y: open, so a sheet with no inside.
  TriMesh floor;
  floor.vertices = {{-1, 0, -1}, {1, 0, -1}, {1, 0, 1}, {-1, 0, 1}};
  floor.faces = {{0, 2, 1}, {0, 3, 2}};
  const ObstacleField field({mesh_of(floor)});
  const auto above = field.nearest({0.2, 0.1, 0.3}, 0.5);
  ASSERT_TRUE(above);
  EXPECT_NEAR(above->signed_distance, 0.1, 1e-15);
  EXPECT_NEAR(above->normal.y, 1.0, 1e-15);
  const auto below = field.nearest({0.2, -0.05, 0.3}, 0.5);
  ASSERT_TRUE(below);
  EXPECT_NEAR(below->signed_distance, 0.05, 1e-15) << "unsigned: below a sheet is outside too";
  EXPECT_NEAR(below->normal.y, -1.0, 1e-15) << "pushed back to the side it is on";
  // Sweeps through the sheet from either side are entries, facing the start side.
  const auto down = field.sweep({0.2, 0.1, 0.3}, {0.2, -0.1, 0.3});
  ASSERT_TRUE(down);
  EXPECT_NEAR(down->t, 0.5, 1e-12);
  EXPECT_NEAR(down->normal.y, 1.0, 1e-15);
  const auto up = field.sweep({0.2, -0.1, 0.3}, {0.2, 0.1, 0.3});
  ASSERT_TRUE(up);
  EXPECT_NEAR(up->normal.y, -1.0, 1e-15);
  EXPECT_TRUE(field.is_clear({0.2, -0.5, 0.3}, 0.1)) << "no inside below a sheet";
  std::vector<ObstacleHit> hits;
  field.contacts({0.2, 0.001, 0.3}, 0.01, hits);
  ASSERT_EQ(hits.size(), 1u) << "one hit per mesh obstacle, not one per triangle";
  EXPECT_FALSE(field.is_clear({0.2, 0.05, 0.3}, 0.1));
  EXPECT_TRUE(field.is_clear({0.2, 0.5, 0.3}, 0.1));
}

// A triangle far away that merely has the point behind its plane is no contact (the far side of
// a torus' tube pushed nodes 0.4 m in one step before this was bounded).
TEST(ObstacleField, AFarTriangleWithThePointBehindItIsNoContact) {
  TriMesh sheets;
  sheets.vertices = {{-1, 0, -1},   {1, 0, -1},   {1, 0, 1},   {-1, 0, 1},
                     {-1, 0.3, -1}, {1, 0.3, -1}, {1, 0.3, 1}, {-1, 0.3, 1}};
  sheets.faces = {{0, 2, 1}, {0, 3, 2}, {4, 6, 5}, {4, 7, 6}};  // both facing +y
  const ObstacleField field({mesh_of(sheets)});
  std::vector<ObstacleHit> hits;
  field.contacts({0.1, 0.2, 0.1}, 0.005, hits);
  EXPECT_TRUE(hits.empty()) << "depth " << hits.front().signed_distance;
  EXPECT_FALSE(field.nearest({0.1, 0.2, 0.1}, 0.05));
  field.contacts({0.1, 0.301, 0.1}, 0.005, hits);
  ASSERT_EQ(hits.size(), 1u);
  EXPECT_NEAR(hits[0].signed_distance, 0.001, 1e-12);
}

TEST(ObstacleField, ClosedMeshInteriorIsNotClear) {
  TriMesh ball = make_icosphere(2, 1.0);
  translate_mesh(ball, {5, 5, 5});
  const ObstacleField field({mesh_of(ball)});
  EXPECT_FALSE(field.is_clear({5, 5, 5}, 0.1)) << "centre of a closed mesh, far from its surface";
  EXPECT_TRUE(field.is_clear({5, 5, 7}, 0.1));
  EXPECT_FALSE(field.is_clear({5, 5, 6.05}, 0.1));
}

TEST(ObstacleField, SweepCatchesAThinSlabCrossedInOneStep) {
  // A slab 1 cm thick; a point moving 1 m in one step passes through it entirely.
  const ObstacleField field({box_at({0, 0, 0}, {1, 0.005, 1})});
  const auto hit = field.sweep({0.1, 0.5, 0.1}, {0.1, -0.5, 0.1});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, (0.5 - 0.005) / 1.0, 1e-12);
  EXPECT_NEAR(hit->normal.y, 1.0, 1e-12);
  EXPECT_FALSE(field.sweep({0.1, 0.5, 0.1}, {0.1, 0.2, 0.1}));
  // Planes and spheres too.
  const ObstacleField other({plane_y0(), sphere_at({5, 1, 0}, 0.5)});
  const auto through_plane = other.sweep({0, 1, 0}, {0, -1, 0});
  ASSERT_TRUE(through_plane);
  EXPECT_NEAR(through_plane->t, 0.5, 1e-15);
  const auto through_sphere = other.sweep({3, 1, 0}, {7, 1, 0});
  ASSERT_TRUE(through_sphere);
  EXPECT_NEAR(through_sphere->t, (2.0 - 0.5) / 4.0, 1e-12);
}

// inside(obstacle, p) answers for that obstacle alone: analytic shapes by their signed distance,
// a mesh by its own solid parts, a sheet never.
TEST(ObstacleField, InsideNamesOneObstacle) {
  TriMesh cube = make_box({0.5, 0.5, 0.5});
  translate_mesh(cube, {3, 0, 0});
  TriMesh sheet;
  sheet.vertices = {{-1, 5, -1}, {1, 5, -1}, {1, 5, 1}, {-1, 5, 1}};
  sheet.faces = {{0, 2, 1}, {0, 3, 2}};
  const ObstacleField field({plane_y0(), box_at({0, 1, 0}, {0.5, 0.5, 0.5}),
                             sphere_at({-3, 1, 0}, 0.5), mesh_of(cube), mesh_of(sheet)});
  EXPECT_TRUE(field.inside(0, {0, -0.1, 0}));
  EXPECT_FALSE(field.inside(0, {0, 0.1, 0}));
  EXPECT_TRUE(field.inside(1, {0.2, 1.2, 0}));
  EXPECT_FALSE(field.inside(1, {0.2, 1.6, 0}));
  EXPECT_FALSE(field.inside(2, {0.2, 1.2, 0})) << "inside the box, not the sphere";
  EXPECT_TRUE(field.inside(2, {-3, 1.2, 0.1}));
  EXPECT_TRUE(field.inside(3, {3.1, 0.2, -0.3}));
  EXPECT_FALSE(field.inside(3, {0.2, 1.2, 0})) << "the cube mesh does not contain the box";
  EXPECT_FALSE(field.inside(3, {3.6, 0, 0}));
  EXPECT_FALSE(field.inside(4, {0, 5, 0})) << "a sheet has no inside";
  EXPECT_FALSE(field.inside(5, {0, -1, 0})) << "no such obstacle";
  EXPECT_FALSE(field.inside(-1, {0, -1, 0}));
}

TEST(ObstacleField, BoxesAreTriangulatedForEdgeQueries) {
  const ObstacleField field({box_at({0, 0, 0}, {1, 1, 1}), sphere_at({4, 0, 0}, 1)});
  EXPECT_EQ(field.mesh_faces().size(), 12u);
  EXPECT_EQ(field.mesh_face_obstacle().front(), 0);
  EXPECT_FALSE(field.bvh().empty());
}

TEST(ObstacleField, GridAndBruteForceAgree) {
  TriMesh bumpy = make_icosphere(3, 1.0);
  for (std::size_t i = 0; i < bumpy.vertices.size(); ++i)
    bumpy.vertices[i] *= 1.0 + 0.05 * static_cast<double>(i % 3);
  const std::vector<Obstacle> obstacles{mesh_of(bumpy)};
  const ObstacleField grid(obstacles, Broadphase::kBvh);
  const ObstacleField brute(obstacles, Broadphase::kBruteForce);
  for (int i = 0; i < 200; ++i) {
    const double a = 0.1 * i;
    const Vec3 p{1.2 * std::cos(a), 0.9 * std::sin(1.3 * a), 1.1 * std::sin(a)};
    const auto g = grid.nearest(p, 0.3);
    const auto b = brute.nearest(p, 0.3);
    ASSERT_EQ(g.has_value(), b.has_value()) << i;
    if (g) {
      EXPECT_EQ(g->signed_distance, b->signed_distance);
    }
    const auto gs = grid.sweep(p, p * 0.5);
    const auto bs = brute.sweep(p, p * 0.5);
    ASSERT_EQ(gs.has_value(), bs.has_value()) << i;
    if (gs) {
      EXPECT_EQ(gs->t, bs->t);
    }
  }
}

// ---- the inside test (ray parity) against analytic answers --------------------------------

// The ray directions ObstacleField::inside_part tries, in its order (src/scene/obstacle_field.cpp).
// Query points placed on lines along them make a ray graze a vertex or an edge on purpose.
const std::array<Vec3, 3> kRayDirections{normalized(Vec3{0.5773, 0.5774, 0.5775}),
                                         normalized(Vec3{-0.6172, 0.3083, 0.7238}),
                                         normalized(Vec3{0.2673, -0.8018, 0.5345})};

// Deterministic uniform numbers in [lo, hi] (std::uniform_real_distribution is not bit-exact
// across standard libraries).
class Uniform {
 public:
  explicit Uniform(std::uint64_t seed) : engine_(seed) {}
  double operator()(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(engine_() >> 11) * (1.0 / 9007199254740992.0);
  }
  Vec3 point(double lo, double hi) {
    const double x = (*this)(lo, hi);
    const double y = (*this)(lo, hi);
    return {x, y, (*this)(lo, hi)};
  }

 private:
  std::mt19937_64 engine_;
};

// Inside a convex mesh wound outward = behind every face's plane. nullopt within 1e-9 m of the
// surface, where either answer is right.
std::optional<bool> convex_inside(const TriMesh& m, const Vec3& p) {
  double most = -1e300;
  for (const Face& f : m.faces) {
    const Vec3& a = m.vertices[static_cast<std::size_t>(f[0])];
    const Vec3 n = triangle_normal(a, m.vertices[static_cast<std::size_t>(f[1])],
                                   m.vertices[static_cast<std::size_t>(f[2])]);
    most = std::max(most, dot(n, p - a));
  }
  if (std::abs(most) <= 1e-9) return std::nullopt;
  return most < 0.0;
}

// The axis-aligned cube [-h, h]^3, analytically.
std::optional<bool> cube_inside(double h, const Vec3& p) {
  const double d = std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)}) - h;
  if (std::abs(d) <= 1e-9) return std::nullopt;
  return d < 0.0;
}

struct Segment {
  Vec3 a, b;
};

std::vector<Segment> mesh_edges(const TriMesh& m) {
  std::vector<std::pair<std::int32_t, std::int32_t>> seen;
  std::vector<Segment> out;
  for (const Face& f : m.faces) {
    for (std::size_t k = 0; k < 3; ++k) {
      const std::int32_t a = std::min(f[k], f[(k + 1) % 3]);
      const std::int32_t b = std::max(f[k], f[(k + 1) % 3]);
      if (std::find(seen.begin(), seen.end(), std::make_pair(a, b)) != seen.end()) continue;
      seen.emplace_back(a, b);
      out.push_back(
          {m.vertices[static_cast<std::size_t>(a)], m.vertices[static_cast<std::size_t>(b)]});
    }
  }
  return out;
}

// The point whose ray along kRayDirections[k] meets the line of s[k], for k = 0, 1, 2: the meet of
// three planes (each holds a segment's line and its ray direction). nullopt when they are nearly
// parallel.
std::optional<Vec3> point_aligned_with(const std::array<Segment, 3>& s) {
  std::array<Vec3, 3> n;
  std::array<double, 3> c{};
  for (std::size_t k = 0; k < 3; ++k) {
    n[k] = normalized(cross(s[k].b - s[k].a, kRayDirections[k]));
    c[k] = dot(n[k], s[k].a);
  }
  const double det = dot(n[0], cross(n[1], n[2]));
  if (std::abs(det) < 1e-3) return std::nullopt;
  return (cross(n[1], n[2]) * c[0] + cross(n[2], n[0]) * c[1] + cross(n[0], n[1]) * c[2]) / det;
}

// Whether the ray from p along d passes through the inner part of segment s (not near its ends).
bool ray_meets_segment(const Vec3& p, const Vec3& d, const Segment& s) {
  const Vec3 e = s.b - s.a;
  const Vec3 w = p - s.a;
  const double b = dot(d, e);
  const double ee = dot(e, e);
  const double denominator = ee - b * b;  // |d| = 1
  if (denominator <= 1e-12 * ee) return false;
  const double t = (b * dot(w, e) - ee * dot(w, d)) / denominator;
  const double u = (dot(w, e) - b * dot(w, d)) / denominator;
  const Vec3 gap = (p + d * t) - (s.a + e * u);
  return t > 1e-6 && u > 0.01 && u < 0.99 && norm(gap) < 1e-12 * (1.0 + norm(p));
}

// Points whose three rays all run through edges of `mesh`, from triples of the given segments
// (one list per direction). Only points strictly inside count.
std::vector<Vec3> points_grazing_three_edges(
    const std::array<std::vector<Segment>, 3>& candidates,
    const std::function<std::optional<bool>(const Vec3&)>& inside) {
  std::vector<Vec3> out;
  for (const Segment& s0 : candidates[0]) {
    for (const Segment& s1 : candidates[1]) {
      for (const Segment& s2 : candidates[2]) {
        const std::optional<Vec3> p = point_aligned_with({s0, s1, s2});
        if (!p) continue;
        const std::optional<bool> in = inside(*p);
        if (!in || !*in) continue;
        if (ray_meets_segment(*p, kRayDirections[0], s0) &&
            ray_meets_segment(*p, kRayDirections[1], s1) &&
            ray_meets_segment(*p, kRayDirections[2], s2)) {
          out.push_back(*p);
        }
      }
    }
  }
  return out;
}

// Compares inside_mesh_solid with the analytic answer on every point (both broadphases), skipping
// only points on the surface. Returns the number of points compared.
std::size_t expect_inside_matches(const std::vector<Obstacle>& obstacles,
                                  const std::vector<Vec3>& points,
                                  const std::function<std::optional<bool>(const Vec3&)>& truth,
                                  const char* what) {
  std::size_t compared = 0;
  for (const Broadphase broadphase : {Broadphase::kBvh, Broadphase::kBruteForce}) {
    const ObstacleField field(obstacles, broadphase);
    std::size_t mismatches = 0;
    compared = 0;
    for (const Vec3& p : points) {
      const std::optional<bool> want = truth(p);
      if (!want) continue;
      ++compared;
      if (field.inside_mesh_solid(p) != *want) {
        if (++mismatches <= 5) {
          ADD_FAILURE() << what << ": (" << p.x << ", " << p.y << ", " << p.z << ") is "
                        << (*want ? "inside" : "outside") << " but inside_mesh_solid says "
                        << (*want ? "outside" : "inside")
                        << (broadphase == Broadphase::kBvh ? " (bvh)" : " (brute force)");
        }
      }
    }
    EXPECT_EQ(mismatches, 0u) << what << ": of " << compared << " points";
  }
  return compared;
}

// Points on the lines through `anchors` along each ray direction, from s = -1.5 to 1.5 m: the
// ray of that direction from any of them runs through the anchor itself.
std::vector<Vec3> points_on_ray_lines(const std::vector<Vec3>& anchors) {
  std::vector<Vec3> out;
  for (const Vec3& anchor : anchors) {
    for (const Vec3& d : kRayDirections) {
      for (int i = -15; i <= 15; ++i) {
        if (i != 0) out.push_back(anchor + d * (0.1 * i + 0.013));
      }
    }
  }
  return out;
}

TEST(ObstacleField, InsideACubeAtPointsAlignedWithItsVerticesAndEdges) {
  const TriMesh cube = make_box({0.5, 0.5, 0.5});
  const std::vector<Obstacle> obstacles{mesh_of(cube)};
  const ObstacleField field(obstacles);
  // The centre, the axes and the main diagonals (which run through the cube's corners and, for
  // rays, along the face diagonals' planes).
  std::vector<Vec3> points{{0, 0, 0}};
  for (int i = -12; i <= 12; ++i) {
    const double t = 0.05 * i;
    for (const Vec3& p : {Vec3{t, 0, 0}, Vec3{0, t, 0}, Vec3{0, 0, t}, Vec3{t, t, t},
                          Vec3{t, -t, t}, Vec3{-t, t, t}, Vec3{t, t, -t}, Vec3{t, t, 0},
                          Vec3{0, t, -t}, Vec3{0.25, t, 0.25}, Vec3{t, 0.5 - 1e-6, 0}}) {
      points.push_back(p);
    }
  }
  EXPECT_TRUE(field.inside_mesh_solid({0, 0, 0}));
  EXPECT_FALSE(field.is_clear({0, 0, 0}, 0.1));
  // Lines through every corner, edge midpoint, face-diagonal point and face centre along each
  // ray direction: the first (or second) ray from each point runs exactly through that feature.
  std::vector<Vec3> anchors = cube.vertices;
  for (const Segment& e : mesh_edges(cube)) {
    for (const double u : {0.5, 1.0 / 3.0, 0.8}) anchors.push_back(e.a + (e.b - e.a) * u);
  }
  for (const Vec3& p : points_on_ray_lines(anchors)) points.push_back(p);
  const std::size_t compared = expect_inside_matches(
      obstacles, points, [](const Vec3& p) { return cube_inside(0.5, p); }, "cube, aligned");
  EXPECT_GT(compared, 3000u);
}

TEST(ObstacleField, InsideACubeMatchesTheAnalyticAnswerAtRandomPoints) {
  const std::vector<Obstacle> obstacles{mesh_of(make_box({0.5, 0.5, 0.5}))};
  Uniform random(20240601);
  std::vector<Vec3> points;
  for (int i = 0; i < 1000; ++i) points.push_back(random.point(-1.0, 1.0));
  std::size_t inside = 0;
  for (const Vec3& p : points) inside += cube_inside(0.5, p).value_or(false) ? 1 : 0;
  EXPECT_GT(inside, 60u) << "about an eighth of the points are inside";
  EXPECT_EQ(
      expect_inside_matches(
          obstacles, points, [](const Vec3& p) { return cube_inside(0.5, p); }, "cube, random"),
      1000u);
}

TEST(ObstacleField, InsideAnIcosphereMatchesTheAnalyticAnswer) {
  const TriMesh ball = make_icosphere(2, 1.0);
  ASSERT_GT(signed_volume(ball), 0.0);
  const std::vector<Obstacle> obstacles{mesh_of(ball)};
  Uniform random(7);
  std::vector<Vec3> points;
  for (int i = 0; i < 1000; ++i) points.push_back(random.point(-1.3, 1.3));
  // And points on lines through every vertex and edge midpoint along the ray directions.
  std::vector<Vec3> anchors = ball.vertices;
  for (const Segment& e : mesh_edges(ball)) anchors.push_back((e.a + e.b) * 0.5);
  const std::vector<Vec3> aligned = points_on_ray_lines(anchors);
  points.insert(points.end(), aligned.begin(), aligned.end());
  const auto truth = [&](const Vec3& p) { return convex_inside(ball, p); };
  EXPECT_GT(expect_inside_matches(obstacles, points, truth, "icosphere"), 1000u + 20000u);
}

// An interior point whose three rays each run through an edge: every direction is ambiguous.
// Each grazing ray drops the edge's two faces from its count (0 crossings: "outside"), so a
// majority of ambiguous votes says outside for a point deep inside. The planner then takes the
// inside of a solid for free space there.
TEST(ObstacleField, InsideWhenEveryRayGrazesAnEdge) {
  const TriMesh cube = make_box({0.5, 0.5, 0.5});
  const std::vector<Segment> edges = mesh_edges(cube);
  ASSERT_EQ(edges.size(), 18u);  // 12 sides and 6 face diagonals
  const auto cube_truth = [](const Vec3& p) { return cube_inside(0.5, p); };
  const std::vector<Vec3> cube_points =
      points_grazing_three_edges({edges, edges, edges}, cube_truth);
  ASSERT_GE(cube_points.size(), 1u) << "the construction finds such points";
  for (const Vec3& p : cube_points) {
    std::printf("cube point grazing three edges: (%.17g, %.17g, %.17g)\n", p.x, p.y, p.z);
  }
  expect_inside_matches({mesh_of(cube)}, cube_points, cube_truth, "cube, three grazing rays");

  // The icosphere (level 1, 120 edges): every third edge is plenty of triples.
  const TriMesh ball = make_icosphere(1, 1.0);
  const auto ball_truth = [&](const Vec3& p) { return convex_inside(ball, p); };
  std::vector<Segment> ball_edges;
  const std::vector<Segment> all_edges = mesh_edges(ball);
  for (std::size_t e = 0; e < all_edges.size(); e += 3) ball_edges.push_back(all_edges[e]);
  const std::vector<Vec3> ball_points =
      points_grazing_three_edges({ball_edges, ball_edges, ball_edges}, ball_truth);
  std::printf("icosphere points grazing three edges: %zu\n", ball_points.size());
  ASSERT_GE(ball_points.size(), 1u);
  expect_inside_matches({mesh_of(ball)}, ball_points, ball_truth, "icosphere, three grazing rays");
}

TEST(ObstacleField, AnOpenMeshNeverContainsAPoint) {
  TriMesh open_box = make_box({0.5, 0.5, 0.5});
  open_box.faces.erase(open_box.faces.begin() + 2, open_box.faces.begin() + 4);  // no +z side
  const ObstacleField field({mesh_of(open_box)});
  ASSERT_EQ(field.mesh_faces().size(), 10u);
  for (std::int32_t t = 0; t < 10; ++t) EXPECT_TRUE(field.face_is_two_sided(t)) << t;
  Uniform random(99);
  std::size_t contained = 0;
  std::vector<Vec3> points{{0, 0, 0}, {0, 0, -0.25}, {0.1, 0.2, 0.3}};
  for (int i = 0; i < 1000; ++i) points.push_back(random.point(-1.0, 1.0));
  for (const Vec3& p : points) contained += field.inside_mesh_solid(p) ? 1 : 0;
  EXPECT_EQ(contained, 0u);
  EXPECT_TRUE(field.is_clear({0, 0, 0}, 0.1)) << "the centre of an open box is free space";
  EXPECT_FALSE(field.is_clear({0, 0, -0.45}, 0.1)) << "but near its floor it is not clear";
  // Inside the box, near the bottom, the distance is unsigned and the normal points up (in).
  const auto hit = field.nearest({0.1, -0.15, -0.45}, 0.2);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->signed_distance, 0.05, 1e-12);
  EXPECT_NEAR(hit->normal.z, 1.0, 1e-12);
}

TEST(ObstacleField, TwoSidedClosedCubeIsClearAtItsCentre) {
  Obstacle two_sided = mesh_of(make_box({0.5, 0.5, 0.5}));
  two_sided.sides = MeshSides::kTwoSided;
  const ObstacleField field({two_sided});
  EXPECT_TRUE(field.is_clear({0, 0, 0}, 0.1));
  EXPECT_FALSE(field.inside_mesh_solid({0, 0, 0}));
  for (std::int32_t t = 0; t < 12; ++t) EXPECT_TRUE(field.face_is_two_sided(t)) << t;
  const auto hit = field.nearest({0.45, 0.1, -0.2}, 0.1);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->signed_distance, 0.05, 1e-12) << "unsigned inside a sheet cube";
  EXPECT_NEAR(hit->normal.x, -1.0, 1e-12) << "pushed back inward, to the side it is on";
  // Leaving a sheet cube from inside is a crossing; leaving a solid is none.
  const auto out = field.sweep({0.4, 0.1, -0.2}, {0.6, 0.1, -0.2});
  ASSERT_TRUE(out);
  EXPECT_NEAR(out->t, 0.5, 1e-12);
  EXPECT_NEAR(out->normal.x, -1.0, 1e-12);
  std::vector<ObstacleHit> hits;
  field.contacts({0.498, 0.1, -0.2}, 0.005, hits);
  ASSERT_EQ(hits.size(), 1u);
  EXPECT_NEAR(hits[0].signed_distance, 0.002, 1e-12);
  EXPECT_NEAR(hits[0].normal.x, -1.0, 1e-12);

  // The same cube with sides auto is a solid: not clear at its centre, and the wall pushes out.
  const ObstacleField solid({mesh_of(make_box({0.5, 0.5, 0.5}))});
  EXPECT_FALSE(solid.is_clear({0, 0, 0}, 0.1));
  EXPECT_TRUE(solid.inside_mesh_solid({0, 0, 0}));
  EXPECT_FALSE(solid.sweep({0.4, 0.1, -0.2}, {0.6, 0.1, -0.2}));
  hits.clear();
  solid.contacts({0.498, 0.1, -0.2}, 0.005, hits);
  ASSERT_EQ(hits.size(), 1u);
  EXPECT_NEAR(hits[0].signed_distance, -0.002, 1e-12);
  EXPECT_NEAR(hits[0].normal.x, 1.0, 1e-12);

  // Parts from repair_obstacle_mesh (the loader's path) say the same.
  Result<RepairedMesh> repaired =
      repair_obstacle_mesh(make_box({0.5, 0.5, 0.5}), MeshSides::kTwoSided, "cube.obj");
  ASSERT_TRUE(repaired.ok());
  Obstacle loaded = mesh_of(repaired->mesh);
  loaded.sides = MeshSides::kTwoSided;
  loaded.mesh_parts = repaired->parts;
  const ObstacleField from_parts({loaded});
  EXPECT_TRUE(from_parts.is_clear({0, 0, 0}, 0.1));
}

// An obstacle built in code with `sides: solid` and an open mesh cannot be classified; it must
// not vanish from the field (the ball and the planner would then pass through it unseen).
TEST(ObstacleField, OpenMeshWithSidesSolidBuiltInCodeIsNotDropped) {
  TriMesh open_box = make_box({0.5, 0.5, 0.5});
  open_box.faces.erase(open_box.faces.begin() + 2, open_box.faces.begin() + 4);
  Obstacle o = mesh_of(open_box);
  o.sides = MeshSides::kSolid;
  const ObstacleField field({o});
  EXPECT_EQ(field.mesh_faces().size(), 10u);
  EXPECT_FALSE(field.is_clear({0, 0, -0.45}, 0.1)) << "0.05 m from the box's floor";
}
}  // namespace
}  // namespace softplan

namespace softplan {
namespace {

// The case that needed 4 GB with the uniform grid (60 000 small + 300 large triangles, the grid's
// cells sized from the mean triangle and every large one copied into each cell it touched):
// memory now stays O(triangles), and queries still find what is there.
TEST(ObstacleField, MixedSizeSoupStaysLinearInMemory) {
  TriMesh soup;
  std::uint32_t state = 12345;
  auto uniform = [&] {  // a small LCG: deterministic, no <random> distribution differences
    state = state * 1664525U + 1013904223U;
    return static_cast<double>(state >> 8U) / static_cast<double>(1U << 24U);
  };
  auto add = [&](const Vec3& a, const Vec3& b, const Vec3& c) {
    const auto base = static_cast<std::int32_t>(soup.vertices.size());
    soup.vertices.insert(soup.vertices.end(), {a, b, c});
    soup.faces.push_back({base, base + 1, base + 2});
  };
  for (int i = 0; i < 60000; ++i) {
    const Vec3 c{20 * uniform() - 10, uniform(), 20 * uniform() - 10};
    add(c, c + Vec3{0.01, 0, 0}, c + Vec3{0, 0.01, 0.01});
  }
  for (int i = 0; i < 300; ++i) {
    const double y = -1.0 - 0.01 * i;
    add({-50, y, -50}, {50, y, 50}, {50, y, -50});
  }
  Obstacle o;
  o.kind = ObstacleKind::kMesh;
  o.mesh = soup;
  const ObstacleField field({o});
  const double per_triangle =
      static_cast<double>(field.memory_bytes()) / static_cast<double>(soup.faces.size());
  EXPECT_LE(per_triangle, 300.0) << "bytes per triangle (target)";
  // A point just above the top large sheet finds it; one far from all finds nothing.
  const auto hit = field.nearest({0.3, -0.995, 0.2}, 0.01);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->signed_distance, 0.005, 1e-9);
  EXPECT_FALSE(field.nearest({0, 30, 0}, 1.0));
}

}  // namespace
}  // namespace softplan
