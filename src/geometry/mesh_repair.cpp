#include "geometry/mesh_repair.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <queue>
#include <utility>

#include "geometry/measures.hpp"

namespace softplan {
namespace {

// Open-addressing map from a grid cell to the newest representative vertex binned there; each
// representative links to the previous one of its cell.
class CellTable {
 public:
  explicit CellTable(std::size_t expected) {
    std::size_t size = 16;
    shift_ = 60;
    while (size < 2 * expected) {
      size *= 2;
      --shift_;
    }
    keys_.assign(size, kEmpty);
    heads_.assign(size, -1);
  }
  // Head of the cell's representative list, or -1.
  [[nodiscard]] std::int32_t head(std::uint64_t key) const {
    for (std::size_t s = slot(key);; s = (s + 1) & (keys_.size() - 1)) {
      if (keys_[s] == kEmpty) return -1;
      if (keys_[s] == key) return heads_[s];
    }
  }
  // Makes `vertex` the cell's head and returns the previous head (or -1).
  std::int32_t push(std::uint64_t key, std::int32_t vertex) {
    for (std::size_t s = slot(key);; s = (s + 1) & (keys_.size() - 1)) {
      if (keys_[s] == kEmpty) keys_[s] = key;
      if (keys_[s] == key) return std::exchange(heads_[s], vertex);
    }
  }

 private:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  [[nodiscard]] std::size_t slot(std::uint64_t key) const {
    // Fibonacci hashing: the top bits of the product depend on every bit of the key.
    return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ULL) >> shift_);
  }
  unsigned shift_ = 60;  // 64 − log2(table size)
  std::vector<std::uint64_t> keys_;
  std::vector<std::int32_t> heads_;
};

// Cells are 2·tolerance wide and at most 2^21 per axis from the box corner, so a key packs
// three 21-bit coordinates; the few cells outside that range share the border cells (correct,
// only slower), which happens for tolerances below 1e-6 of the box.
constexpr std::int64_t kCellLimit = (std::int64_t{1} << 21U) - 1;

std::int64_t cell_coordinate(double offset, double cell) {
  // Clamped as a double first: the quotient may exceed any integer (a tiny tolerance).
  const double q = std::clamp(std::floor(offset / cell), 0.0, static_cast<double>(kCellLimit));
  return static_cast<std::int64_t>(q);
}

std::uint64_t cell_key(std::int64_t i, std::int64_t j, std::int64_t k) {
  return (static_cast<std::uint64_t>(i) << 42U) | (static_cast<std::uint64_t>(j) << 21U) |
         static_cast<std::uint64_t>(k);
}

// Keeps the vertices that are their own target, in their original order (so a mesh with nothing
// to weld keeps the file's numbering), and points every face at the kept ones.
void remap_to_representatives(TriMesh& mesh, const std::vector<std::int32_t>& target) {
  std::vector<std::int32_t> new_index(mesh.vertices.size(), -1);
  std::size_t kept = 0;
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    if (target[v] != static_cast<std::int32_t>(v)) continue;
    new_index[v] = static_cast<std::int32_t>(kept);
    mesh.vertices[kept++] = mesh.vertices[v];
  }
  mesh.vertices.resize(kept);
  for (Face& f : mesh.faces) {
    for (std::int32_t& v : f) {
      v = new_index[static_cast<std::size_t>(target[static_cast<std::size_t>(v)])];
    }
  }
}

// Face adjacency across manifold edges: neighbour[3f+k] is the face across edge k of face f
// (from vertex k to k+1), or -1 when that edge is a boundary or shared by more than two faces;
// same_direction[3f+k] says the neighbour runs the edge the same way (inconsistent winding).
struct Adjacency {
  std::vector<std::int32_t> neighbour;
  std::vector<std::uint8_t> same_direction;
  std::vector<std::uint8_t> face_has_open_edge;  // boundary or non-manifold edge
};

Adjacency build_adjacency(const TriMesh& mesh) {
  struct HalfEdge {
    std::int32_t lo, hi, face;
    std::int8_t slot;
    bool forward;  // runs lo -> hi
  };
  std::vector<HalfEdge> half;
  half.reserve(mesh.faces.size() * 3);
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    for (std::int8_t k = 0; k < 3; ++k) {
      const std::int32_t a = mesh.faces[f][static_cast<std::size_t>(k)];
      const std::int32_t b = mesh.faces[f][static_cast<std::size_t>((k + 1) % 3)];
      half.push_back({std::min(a, b), std::max(a, b), static_cast<std::int32_t>(f), k, a < b});
    }
  }
  std::sort(half.begin(), half.end(), [](const HalfEdge& l, const HalfEdge& r) {
    return l.lo != r.lo ? l.lo < r.lo : (l.hi != r.hi ? l.hi < r.hi : l.face < r.face);
  });
  Adjacency adj;
  adj.neighbour.assign(mesh.faces.size() * 3, -1);
  adj.same_direction.assign(mesh.faces.size() * 3, 0);
  adj.face_has_open_edge.assign(mesh.faces.size(), 0);
  for (std::size_t i = 0; i < half.size();) {
    std::size_t j = i + 1;
    while (j < half.size() && half[j].lo == half[i].lo && half[j].hi == half[i].hi) ++j;
    if (j - i == 2) {
      const HalfEdge& a = half[i];
      const HalfEdge& b = half[i + 1];
      const bool same = a.forward == b.forward;
      const std::size_t corner_a =
          3 * static_cast<std::size_t>(a.face) + static_cast<std::size_t>(a.slot);
      const std::size_t corner_b =
          3 * static_cast<std::size_t>(b.face) + static_cast<std::size_t>(b.slot);
      adj.neighbour[corner_a] = b.face;
      adj.neighbour[corner_b] = a.face;
      adj.same_direction[corner_a] = same ? 1 : 0;
      adj.same_direction[corner_b] = same ? 1 : 0;
    } else {
      for (std::size_t k = i; k < j; ++k)
        adj.face_has_open_edge[static_cast<std::size_t>(half[k].face)] = 1;
    }
    i = j;
  }
  return adj;
}

struct PartClass {
  bool closed = false;
  bool orientable = true;
  std::size_t open_faces = 0;
};

// Flips faces of the part [first, end) so neighbours agree; false if no consistent winding
// exists (a Möbius-like part). Faces flipped are counted into `rewound`.
bool orient_consistently(TriMesh& mesh, const Adjacency& adj, std::int32_t first, std::int32_t end,
                         std::size_t& rewound) {
  std::vector<std::int8_t> flip(static_cast<std::size_t>(end - first), -1);
  std::queue<std::int32_t> queue;
  for (std::int32_t seed = first; seed < end; ++seed) {
    if (flip[static_cast<std::size_t>(seed - first)] >= 0) continue;
    flip[static_cast<std::size_t>(seed - first)] = 0;
    queue.push(seed);
    while (!queue.empty()) {
      const std::int32_t f = queue.front();
      queue.pop();
      const std::int8_t mine = flip[static_cast<std::size_t>(f - first)];
      for (std::size_t k = 0; k < 3; ++k) {
        const std::int32_t g = adj.neighbour[static_cast<std::size_t>(3 * f) + k];
        if (g < 0) continue;
        // Consistent neighbours run the shared edge in opposite directions.
        const auto want = static_cast<std::int8_t>(
            mine ^ adj.same_direction[static_cast<std::size_t>(3 * f) + k]);
        std::int8_t& theirs = flip[static_cast<std::size_t>(g - first)];
        if (theirs < 0) {
          theirs = want;
          queue.push(g);
        } else if (theirs != want) {
          return false;
        }
      }
    }
  }
  // Each group of faces reached from one seed may keep either winding (the outward turn comes
  // later): keep the majority's, so one stray face costs one rewind, not all the others.
  const auto flipped =
      static_cast<std::size_t>(std::count(flip.begin(), flip.end(), std::int8_t{1}));
  const std::int8_t rewind = 2 * flipped > flip.size() ? 0 : 1;
  for (std::int32_t f = first; f < end; ++f) {
    if (flip[static_cast<std::size_t>(f - first)] == rewind) {
      std::swap(mesh.faces[static_cast<std::size_t>(f)][1],
                mesh.faces[static_cast<std::size_t>(f)][2]);
      ++rewound;
    }
  }
  return true;
}

double part_signed_volume(const TriMesh& mesh, const MeshPart& part) {
  // Divergence theorem, eq. (V = 1/6 Σ a·(b×c)), about the part's first vertex for precision.
  const Vec3 origin = mesh.vertices[static_cast<std::size_t>(
      mesh.faces[static_cast<std::size_t>(part.first_face)][0])];
  double six_v = 0.0;
  for (std::int32_t f = part.first_face; f < part.end_face; ++f) {
    const Face& t = mesh.faces[static_cast<std::size_t>(f)];
    six_v += dot(mesh.vertices[static_cast<std::size_t>(t[0])] - origin,
                 cross(mesh.vertices[static_cast<std::size_t>(t[1])] - origin,
                       mesh.vertices[static_cast<std::size_t>(t[2])] - origin));
  }
  return six_v / 6.0;
}

// Sorts faces by part (stable), returning the parts' ranges.
std::vector<MeshPart> group_by_part(TriMesh& mesh) {
  const std::vector<std::int32_t> part = face_parts(mesh);
  std::vector<std::int32_t> order(mesh.faces.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::int32_t a, std::int32_t b) {
    return part[static_cast<std::size_t>(a)] < part[static_cast<std::size_t>(b)];
  });
  std::vector<Face> faces(mesh.faces.size());
  std::vector<MeshPart> parts;
  for (std::size_t i = 0; i < order.size(); ++i) {
    faces[i] = mesh.faces[static_cast<std::size_t>(order[i])];
    const std::int32_t id = part[static_cast<std::size_t>(order[i])];
    if (parts.empty() || part[static_cast<std::size_t>(order[i - 1])] != id) {
      parts.push_back({static_cast<std::int32_t>(i), static_cast<std::int32_t>(i), false});
    }
    parts.back().end_face = static_cast<std::int32_t>(i + 1);
  }
  mesh.faces = std::move(faces);
  return parts;
}

std::string count_of(std::size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

}  // namespace

double default_weld_tolerance(const TriMesh& mesh) {
  const Aabb box = bounding_box(mesh.vertices);
  return 1e-6 * norm(box.max - box.min);
}

std::size_t weld_vertices(TriMesh& mesh, double tolerance) {
  const std::size_t n = mesh.vertices.size();
  std::vector<std::int32_t> target(n);
  std::iota(target.begin(), target.end(), 0);
  if (n == 0) return 0;
  const Aabb box = bounding_box(mesh.vertices);
  const double cell = std::max(2.0 * tolerance, 1e-300);
  CellTable table(n);
  std::vector<std::int32_t> next_in_cell(n, -1);
  const double tol2 = tolerance * tolerance;
  std::size_t merged = 0;
  for (std::size_t v = 0; v < n; ++v) {
    const Vec3& p = mesh.vertices[v];
    const Vec3 offset = p - box.min;
    const std::int64_t c[3] = {cell_coordinate(offset.x, cell), cell_coordinate(offset.y, cell),
                               cell_coordinate(offset.z, cell)};
    // A point within the tolerance lies in this cell or in the neighbour on the near side of
    // each axis (cells are twice the tolerance): 8 cells, not 27.
    const double o[3] = {offset.x, offset.y, offset.z};
    std::int64_t near[3];
    for (std::size_t a = 0; a < 3; ++a) {
      const double frac = o[a] / cell - static_cast<double>(c[a]);
      near[a] = std::clamp(c[a] + (frac < 0.5 ? -1 : 1), std::int64_t{0}, kCellLimit);
    }
    std::int32_t found = -1;
    for (int corner = 0; corner < 8 && found < 0; ++corner) {
      const std::int64_t i = (corner & 1) != 0 ? near[0] : c[0];
      const std::int64_t j = (corner & 2) != 0 ? near[1] : c[1];
      const std::int64_t k = (corner & 4) != 0 ? near[2] : c[2];
      for (std::int32_t r = table.head(cell_key(i, j, k)); r >= 0;
           r = next_in_cell[static_cast<std::size_t>(r)]) {
        if (squared_norm(mesh.vertices[static_cast<std::size_t>(r)] - p) <= tol2) {
          found = found < 0 ? r : std::min(found, r);
        }
      }
    }
    if (found >= 0) {
      target[v] = found;
      ++merged;
    } else {
      next_in_cell[v] = table.push(cell_key(c[0], c[1], c[2]), static_cast<std::int32_t>(v));
    }
  }
  remap_to_representatives(mesh, target);
  return merged;
}

std::size_t remove_unused_vertices(TriMesh& mesh) {
  // An unused vertex targets nothing (-1): no face asks for it, and it is not kept.
  std::vector<std::int32_t> target(mesh.vertices.size(), -1);
  for (const Face& f : mesh.faces) {
    for (const std::int32_t v : f) target[static_cast<std::size_t>(v)] = v;
  }
  const auto removed = static_cast<std::size_t>(std::count(target.begin(), target.end(), -1));
  if (removed > 0) remap_to_representatives(mesh, target);
  return removed;
}

std::size_t remove_degenerate_faces(TriMesh& mesh, double min_area) {
  const std::size_t before = mesh.faces.size();
  const auto& v = mesh.vertices;
  mesh.faces.erase(std::remove_if(mesh.faces.begin(), mesh.faces.end(),
                                  [&](const Face& f) {
                                    return f[0] == f[1] || f[1] == f[2] || f[0] == f[2] ||
                                           triangle_area(v[static_cast<std::size_t>(f[0])],
                                                         v[static_cast<std::size_t>(f[1])],
                                                         v[static_cast<std::size_t>(f[2])]) <=
                                               min_area;
                                  }),
                   mesh.faces.end());
  return before - mesh.faces.size();
}

DuplicateCounts remove_duplicate_faces(TriMesh& mesh) {
  struct Key {
    Face sorted;
    bool even;  // the face's order is an even permutation of the sorted one
    std::int32_t face;
  };
  std::vector<Key> keys;
  keys.reserve(mesh.faces.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const Face& t = mesh.faces[f];
    Face s = t;
    std::sort(s.begin(), s.end());
    // Rotations of (a,b,c) with a smallest keep the winding; the sorted order is one of them
    // exactly when the successor of the smallest vertex is the middle one.
    const std::size_t m =
        static_cast<std::size_t>(std::min_element(t.begin(), t.end()) - t.begin());
    keys.push_back({s, t[(m + 1) % 3] == s[1], static_cast<std::int32_t>(f)});
  }
  std::sort(keys.begin(), keys.end(), [](const Key& a, const Key& b) {
    return a.sorted != b.sorted ? a.sorted < b.sorted : a.face < b.face;
  });
  DuplicateCounts counts;
  std::vector<std::uint8_t> drop(mesh.faces.size(), 0);
  for (std::size_t i = 0; i < keys.size();) {
    std::size_t j = i + 1;
    for (; j < keys.size() && keys[j].sorted == keys[i].sorted; ++j) {
      drop[static_cast<std::size_t>(keys[j].face)] = 1;
      if (keys[j].even == keys[i].even) {
        ++counts.same_winding;
      } else {
        ++counts.opposite_winding;
      }
    }
    i = j;
  }
  std::size_t out = 0;
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    if (drop[f] == 0) mesh.faces[out++] = mesh.faces[f];
  }
  mesh.faces.resize(out);
  return counts;
}

std::vector<std::int32_t> face_parts(const TriMesh& mesh) {
  std::vector<std::int32_t> parent(mesh.vertices.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](std::int32_t v) {
    while (parent[static_cast<std::size_t>(v)] != v) {
      const auto up = static_cast<std::size_t>(parent[static_cast<std::size_t>(v)]);
      parent[static_cast<std::size_t>(v)] = parent[up];
      v = parent[up];
    }
    return v;
  };
  for (const Face& f : mesh.faces) {
    for (std::size_t k = 1; k < 3; ++k) {
      const std::int32_t a = root(f[0]);
      const std::int32_t b = root(f[k]);
      if (a != b) parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
    }
  }
  std::vector<std::int32_t> id_of_root(mesh.vertices.size(), -1);
  std::vector<std::int32_t> part(mesh.faces.size());
  std::int32_t next = 0;
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    std::int32_t& id = id_of_root[static_cast<std::size_t>(root(mesh.faces[f][0]))];
    if (id < 0) id = next++;
    part[f] = id;
  }
  return part;
}

Result<std::vector<MeshPart>> classify_parts(TriMesh& mesh, MeshSides sides, RepairSummary& s,
                                             const std::string& name) {
  const SourceLocation where{name, 0, 0};
  std::vector<MeshPart> parts = group_by_part(mesh);
  const Adjacency adj = build_adjacency(mesh);
  std::vector<Diagnostic> errors;
  for (std::size_t p = 0; p < parts.size(); ++p) {
    MeshPart& part = parts[p];
    std::size_t open_faces = 0;
    for (std::int32_t f = part.first_face; f < part.end_face; ++f) {
      open_faces += adj.face_has_open_edge[static_cast<std::size_t>(f)];
    }
    bool solid = false;
    if (sides != MeshSides::kTwoSided && open_faces == 0) {
      solid = orient_consistently(mesh, adj, part.first_face, part.end_face, s.rewound_faces);
    }
    if (sides == MeshSides::kSolid && !solid) {
      errors.push_back(make_error(
          where, "",
          "sides: solid, but part " + std::to_string(p) + " is not closed (" +
              count_of(open_faces, "face has", "faces have") + " an open or non-manifold edge)"));
      continue;
    }
    part.solid = solid;
    if (solid && part_signed_volume(mesh, part) < 0.0) {
      for (std::int32_t f = part.first_face; f < part.end_face; ++f) {
        std::swap(mesh.faces[static_cast<std::size_t>(f)][1],
                  mesh.faces[static_cast<std::size_t>(f)][2]);
      }
      ++s.flipped_solids;
    }
    ++(solid ? s.solids : s.sheets);
  }
  if (!errors.empty()) return Result<std::vector<MeshPart>>::failure(std::move(errors));
  return parts;
}

Result<RepairedMesh> repair_obstacle_mesh(TriMesh mesh, MeshSides sides, const std::string& name) {
  const SourceLocation where{name, 0, 0};
  RepairedMesh out;
  RepairSummary& s = out.summary;
  s.weld_tolerance = default_weld_tolerance(mesh);
  const double diagonal = s.weld_tolerance * 1e6;
  s.welded_vertices = weld_vertices(mesh, s.weld_tolerance);
  s.degenerate_faces = remove_degenerate_faces(mesh, 1e-12 * diagonal * diagonal);
  const DuplicateCounts dup = remove_duplicate_faces(mesh);
  s.duplicate_faces = dup.same_winding;
  s.double_sided_pairs = dup.opposite_winding;
  s.unused_vertices = remove_unused_vertices(mesh);
  if (mesh.faces.empty()) {
    return make_error(where, "",
                      "no faces left after dropping " +
                          count_of(s.degenerate_faces, "degenerate face", "degenerate faces") +
                          " and duplicates");
  }
  Result<std::vector<MeshPart>> parts = classify_parts(mesh, sides, s, name);
  if (!parts) return Result<RepairedMesh>::failure(std::move(parts.diagnostics()));
  out.parts = std::move(parts).value();
  out.mesh = std::move(mesh);
  // Only a change is news; `softplan validate` prints the classification of every mesh.
  std::vector<Diagnostic> notices;
  if (any_repairs(s)) notices.push_back(make_notice(where, "", describe_repairs(s)));
  return Result<RepairedMesh>(std::move(out), std::move(notices));
}

bool any_repairs(const RepairSummary& s) {
  return s.welded_vertices + s.degenerate_faces + s.duplicate_faces + s.double_sided_pairs +
             s.unused_vertices + s.rewound_faces + s.flipped_solids >
         0;
}

std::string describe_repairs(const RepairSummary& s) {
  std::string text = count_of(s.solids, "solid", "solids") + ", " +
                     count_of(s.sheets, "two-sided sheet", "two-sided sheets");
  std::vector<std::string> changes;
  if (s.welded_vertices > 0)
    changes.push_back("welded " + count_of(s.welded_vertices, "vertex", "vertices"));
  if (s.degenerate_faces > 0)
    changes.push_back("dropped " +
                      count_of(s.degenerate_faces, "zero-area face", "zero-area faces"));
  if (s.duplicate_faces > 0)
    changes.push_back("dropped " +
                      count_of(s.duplicate_faces, "duplicate face", "duplicate faces"));
  if (s.double_sided_pairs > 0)
    changes.push_back("kept one side of " + count_of(s.double_sided_pairs, "double-sided face pair",
                                                     "double-sided face pairs"));
  if (s.unused_vertices > 0)
    changes.push_back("dropped " +
                      count_of(s.unused_vertices, "vertex no face uses", "vertices no face uses"));
  if (s.rewound_faces > 0)
    changes.push_back("rewound " + count_of(s.rewound_faces, "face", "faces") +
                      " for a consistent winding");
  if (s.flipped_solids > 0)
    changes.push_back("turned " +
                      count_of(s.flipped_solids, "inward-wound solid", "inward-wound solids") +
                      " outward");
  if (changes.empty()) return text + "; no repairs needed";
  text += "; ";
  for (std::size_t i = 0; i < changes.size(); ++i) text += (i == 0 ? "" : ", ") + changes[i];
  char tol[32];
  std::snprintf(tol, sizeof tol, "%.3g", s.weld_tolerance);
  return text + " (weld tolerance " + tol + " m)";
}

}  // namespace softplan
