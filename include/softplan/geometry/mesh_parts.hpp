#pragma once
/// @file
/// How an obstacle mesh from a file was split into parts and repaired: the values a loaded scene
/// keeps for each mesh obstacle (docs/scene-format.md, "Meshes from files").

#include <cstddef>
#include <cstdint>

namespace softplan {

/// How an obstacle mesh's parts are treated: auto classifies each connected part (closed and
/// orientable = solid, else a two-sided sheet); solid insists every part is closed (an open part
/// is an error); two_sided treats every part as a sheet with no inside.
enum class MeshSides {
  kAuto,      ///< closed and orientable parts are solid, the others sheets
  kSolid,     ///< every part must be closed
  kTwoSided,  ///< every part is a sheet
};

/// One connected part of a repaired mesh: faces [first_face, end_face).
struct MeshPart {
  std::int32_t first_face = 0;  ///< index of the part's first face
  std::int32_t end_face = 0;    ///< one past its last face
  bool solid = false;           ///< closed, consistently wound outward: it has an inside
};

/// What the repairs of an imported mesh changed, with counts.
struct RepairSummary {
  double weld_tolerance = 0.0;         ///< m
  std::size_t welded_vertices = 0;     ///< merged into a vertex within the tolerance
  std::size_t degenerate_faces = 0;    ///< zero area or a repeated vertex, dropped
  std::size_t duplicate_faces = 0;     ///< the same vertices wound the same way, dropped
  std::size_t double_sided_pairs = 0;  ///< the same vertices wound both ways: one side kept
  std::size_t unused_vertices = 0;     ///< used by no face, dropped
  std::size_t rewound_faces = 0;       ///< flipped so that a closed part winds consistently
  std::size_t flipped_solids = 0;      ///< closed parts wound inward, turned outward
  std::size_t solids = 0;              ///< parts with an inside
  std::size_t sheets = 0;              ///< two-sided parts
};

}  // namespace softplan
