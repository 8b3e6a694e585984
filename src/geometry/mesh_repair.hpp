#pragma once
// Repair and classification of imported meshes (docs/scene-format.md, "Meshes from files").
// Exported meshes are rarely clean: triangle soups without shared vertices, zero-area slivers,
// every wall twice with opposite windings (double-sided export), closed objects wound inward.
// Each step here is a small function with one job; repair_obstacle_mesh chains them and reports
// every change as a notice with counts. Nothing is changed silently.
//
// Arrays: mesh.vertices #V by 3 (m), mesh.faces #F by 3 indices.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "softplan/base/result.hpp"
#include "softplan/geometry/mesh_parts.hpp"
#include "softplan/geometry/tri_mesh.hpp"

namespace softplan {

struct RepairedMesh {
  TriMesh mesh;                 // faces grouped by part, in part order
  std::vector<MeshPart> parts;  // covering all faces
  RepairSummary summary;
};

// The weld tolerance used by the repairs: 1e-6 of the bounding-box diagonal (m). Far below any
// feature a planning scene resolves, far above float32 rounding of coordinates near the origin.
double default_weld_tolerance(const TriMesh& mesh);

// Merges every vertex into the first earlier vertex within `tolerance` (greedy, in file order, so
// deterministic; not transitive; 0 merges exact duplicates only) and remaps the faces. Returns the
// number of vertices merged. Vertices that are kept keep their relative order (nothing to weld =
// the file's numbering), unused ones included. Memory O(#V); expected time O(#V).
std::size_t weld_vertices(TriMesh& mesh, double tolerance);

// Drops vertices no face uses, renumbering the faces. Returns how many.
std::size_t remove_unused_vertices(TriMesh& mesh);

// Drops faces with a repeated vertex or an area <= min_area (m²). Returns how many.
std::size_t remove_degenerate_faces(TriMesh& mesh, double min_area);

struct DuplicateCounts {
  std::size_t same_winding = 0;
  std::size_t opposite_winding = 0;
};
// Keeps the first face of every set of faces with the same three vertices, dropping the others;
// counts those wound like the kept one and those wound against it (double-sided export).
DuplicateCounts remove_duplicate_faces(TriMesh& mesh);

// Connected parts (faces sharing a vertex): a part id per face, numbered by first appearance.
std::vector<std::int32_t> face_parts(const TriMesh& mesh);

// Groups the faces by part (stable), classifies each part (closed, orientable and not
// kTwoSided = solid), winds solids consistently and outward, and counts that into `summary`.
// Error: sides == kSolid with an open part. Used by repair_obstacle_mesh and by ObstacleField for
// meshes that arrive without parts (built in code rather than loaded).
Result<std::vector<MeshPart>> classify_parts(TriMesh& mesh, MeshSides sides, RepairSummary& summary,
                                             const std::string& name);

// Welds, cleans, splits into parts, classifies each part and orients solids outward. Errors:
// nothing left after cleaning; sides == kSolid with an open part (located by part and count of
// open edges). `name` prefixes messages. Notices: one per kind of change, with counts.
Result<RepairedMesh> repair_obstacle_mesh(TriMesh mesh, MeshSides sides, const std::string& name);

// Whether the summary records any change to the mesh.
bool any_repairs(const RepairSummary& summary);

// One line for `softplan validate`: "1 solid, 2 sheets; welded 512 vertices, ...".
std::string describe_repairs(const RepairSummary& summary);

}  // namespace softplan
