#pragma once
// CPU-side geometry the renderer uploads: the static scene as triangle soup and lines, unit
// spheres for instancing, the body's smooth normals. No GL here, so it is testable on its own.

#include <cstdint>
#include <span>
#include <vector>

#include "softplan/render/colormap.hpp"
#include "softplan/render/renderer.hpp"
#include "softplan/scene/scene.hpp"

namespace softplan::render::detail {

// Interleaved vertex of lit triangles: position (m), normal, colour.
struct LitVertex {
  float position[3];
  float normal[3];
  float colour[3];
};
// Vertex of unlit lines: position (m), colour with alpha.
struct LineVertex {
  float position[3];
  float colour[4];
};

// A unit sphere of latitude rings × longitude segments: vertices (the position is the normal)
// and CCW triangles.
struct UnitSphere {
  std::vector<float> positions;        // #V by 3
  std::vector<std::uint32_t> indices;  // #F by 3
};
UnitSphere make_unit_sphere(int rings, int segments);

struct StaticScene {
  std::vector<LitVertex> plane_triangles;  // drawn with polygon offset so the grid stays on top
  std::vector<LitVertex> solid_triangles;  // boxes, spheres, meshes
  std::vector<LineVertex> grid_lines;
  std::vector<LineVertex> bounds_lines;
};
// Everything but the moving obstacles (Obstacle::motion).
StaticScene build_static_scene(const Scene& scene);

// The moving obstacles among `obstacles` where they are at time t (s, the simulator's clock),
// as lit triangles; replaces `out`.
void build_moving_triangles(std::span<const Obstacle> obstacles, double t,
                            std::vector<LitVertex>& out);

// Area-weighted vertex normals (Σ of the unnormalised normals of the incident faces), #V by 3
// floats, interleaved into `out` with the positions and strain colours. Faces with an index out of
// range are skipped.
void build_body_vertices(std::span<const Vec3> positions, std::span<const Face> faces,
                         std::span<const double> node_strain, double strain_limit,
                         std::vector<LitVertex>& out);

// A "nice" grid spacing (1, 2 or 5 × 10^k) giving about `target_lines` lines over `extent`.
double grid_spacing(double extent, int target_lines);

// The parts of a roadmap overlay worth drawing: with a path, the milestones within `radius` (m)
// of it and the links between two of them, so that a roadmap of thousands of milestones does not
// cover the picture; every removed link (why the path is where it is); and which path segment
// ends at the active milestone (drawn boldest). Without a path, or with radius < 0, everything.
struct OverlaySelection {
  std::vector<bool> milestone_shown;  // #M
  std::vector<Edge> links;            // the shown links
  int active_segment = -1;            // i: the segment path[i-1] -> path[i]; -1 none
};
OverlaySelection select_overlay(const RoadmapOverlay& overlay, double radius);

inline void set3(float* dst, const Vec3& v) {
  dst[0] = static_cast<float>(v.x);
  dst[1] = static_cast<float>(v.y);
  dst[2] = static_cast<float>(v.z);
}

}  // namespace softplan::render::detail
