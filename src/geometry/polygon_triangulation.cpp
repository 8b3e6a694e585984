#include "geometry/polygon_triangulation.hpp"

#include <cmath>
#include <numbers>

namespace softplan {
namespace {

struct Point2 {
  double u = 0.0;
  double v = 0.0;
};

// z of (b - a) × (c - b): positive where the path a → b → c turns left (counter-clockwise).
double turn(const Point2& a, const Point2& b, const Point2& c) {
  return (b.u - a.u) * (c.v - b.v) - (b.v - a.v) * (c.u - b.u);
}

// The corners in an orthonormal frame of the plane normal to `normal`, so that the polygon is
// counter-clockwise there (the normal is the frame's e1 × e2).
std::vector<Point2> project(std::span<const Vec3> corners, const Vec3& normal) {
  const Vec3 n = normalized(normal);
  const Vec3 helper = std::abs(n.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  const Vec3 e1 = normalized(cross(helper, n));
  const Vec3 e2 = cross(n, e1);
  std::vector<Point2> points;
  points.reserve(corners.size());
  for (const Vec3& p : corners) points.push_back({dot(p, e1), dot(p, e2)});
  return points;
}

// Convex: no right turn beyond rounding and one full turn in all (a pentagram turns left at every
// corner but twice around).
bool is_convex(const std::vector<Point2>& p, double tolerance) {
  const std::size_t n = p.size();
  double total = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Point2& a = p[(i + n - 1) % n];
    const Point2& b = p[i];
    const Point2& c = p[(i + 1) % n];
    const double z = turn(a, b, c);
    if (z < -tolerance) return false;
    const double along = (b.u - a.u) * (c.u - b.u) + (b.v - a.v) * (c.v - b.v);
    total += std::atan2(z, along);
  }
  return std::abs(total - 2.0 * std::numbers::pi) < 1e-6;
}

// Whether q lies in the closed triangle abc (counter-clockwise).
bool inside(const Point2& q, const Point2& a, const Point2& b, const Point2& c) {
  return turn(a, b, q) >= 0.0 && turn(b, c, q) >= 0.0 && turn(c, a, q) >= 0.0;
}

bool same(const Point2& a, const Point2& b) { return a.u == b.u && a.v == b.v; }

// Corner b (with neighbours a and c along the remaining polygon) is an ear: a strict left turn
// whose triangle holds no other remaining corner.
bool is_ear(const std::vector<Point2>& p, const std::vector<std::size_t>& next, std::size_t a,
            std::size_t b, std::size_t c, double tolerance) {
  if (turn(p[a], p[b], p[c]) <= tolerance) return false;
  for (std::size_t q = next[c]; q != a; q = next[q]) {
    if (same(p[q], p[a]) || same(p[q], p[b]) || same(p[q], p[c])) continue;
    if (inside(p[q], p[a], p[b], p[c])) return false;
  }
  return true;
}

// Ear clipping (Meisters' two-ears theorem: a simple polygon always has an ear) over the
// remaining corners as a ring (next/prev). A polygon that is not simple may have no ear; then the
// corner in turn is cut anyway, so the loop ends after n - 3 cuts.
std::vector<std::array<std::int32_t, 3>> clip_ears(const std::vector<Point2>& p, double tolerance) {
  const std::size_t n = p.size();
  std::vector<std::size_t> next(n);
  std::vector<std::size_t> prev(n);
  for (std::size_t i = 0; i < n; ++i) {
    next[i] = (i + 1) % n;
    prev[i] = (i + n - 1) % n;
  }
  std::vector<std::array<std::int32_t, 3>> triangles;
  triangles.reserve(n - 2);
  const auto cut = [&](std::size_t b) {
    triangles.push_back({static_cast<std::int32_t>(prev[b]), static_cast<std::int32_t>(b),
                         static_cast<std::int32_t>(next[b])});
    next[prev[b]] = next[b];
    prev[next[b]] = prev[b];
  };
  std::size_t b = 0;
  for (std::size_t left = n; left > 3; --left) {
    std::size_t tried = 0;
    while (tried < left && !is_ear(p, next, prev[b], b, next[b], tolerance)) {
      b = next[b];
      ++tried;
    }
    const std::size_t before = prev[b];
    cut(b);
    b = before;  // the corner before the cut may have become an ear
  }
  cut(b);
  return triangles;
}

std::vector<std::array<std::int32_t, 3>> fan(std::size_t n) {
  std::vector<std::array<std::int32_t, 3>> triangles;
  triangles.reserve(n - 2);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    triangles.push_back({0, static_cast<std::int32_t>(i), static_cast<std::int32_t>(i + 1)});
  }
  return triangles;
}

}  // namespace

Vec3 newell_normal(std::span<const Vec3> corners) {
  // Relative to the first corner: the same sum, without the cancellation of large coordinates.
  Vec3 sum{0, 0, 0};
  if (corners.empty()) return sum;
  const Vec3 origin = corners[0];
  for (std::size_t i = 1; i + 1 < corners.size(); ++i) {
    sum = sum + cross(corners[i] - origin, corners[i + 1] - origin);
  }
  return sum;
}

std::vector<std::array<std::int32_t, 3>> triangulate_polygon(std::span<const Vec3> corners) {
  const std::size_t n = corners.size();
  if (n < 3) return {};
  if (n == 3) return {{0, 1, 2}};
  const Vec3 normal = newell_normal(corners);
  const double area2 = norm(normal);
  if (!(area2 > 0.0) || !std::isfinite(area2)) return fan(n);
  const std::vector<Point2> points = project(corners, normal);
  // Turns below this are rounding: 1e-12 of the polygon's doubled area.
  const double tolerance = 1e-12 * area2;
  if (is_convex(points, tolerance)) return fan(n);
  if (n > kMaxConcavePolygonCorners) return {};
  return clip_ears(points, tolerance);
}

}  // namespace softplan
