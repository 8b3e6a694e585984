#include "softplan/geometry/mesh_import.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <array>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <utility>
#include <vector>

#include "geometry/mesh_text_check.hpp"
#include "geometry/ply_check.hpp"
#include "softplan/base/input_file.hpp"
#include "softplan/geometry/obj_io.hpp"

namespace softplan {
namespace {

constexpr std::array<std::string_view, 7> kExtensions{".obj", ".stl",  ".ply", ".off",
                                                      ".dae", ".gltf", ".glb"};
// Vertex and triangle indices are 32-bit: a soup of this many triangles has 3·2^28 < 2^31
// vertices before welding. Documented in docs/scene-format.md; a scene's total is capped too.
constexpr std::size_t kMaxTriangles = kMaxMeshTriangles;

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// A 4x4 affine transform in double precision (row-major, Assimp's layout).
using Affine = std::array<double, 12>;

Affine to_affine(const aiMatrix4x4& m) {
  auto d = [](float v) { return static_cast<double>(v); };
  return {d(m.a1), d(m.a2), d(m.a3), d(m.a4), d(m.b1), d(m.b2),
          d(m.b3), d(m.b4), d(m.c1), d(m.c2), d(m.c3), d(m.c4)};
}

Affine compose(const Affine& outer, const Affine& inner) {
  Affine r{};
  for (std::size_t row = 0; row < 3; ++row) {
    for (std::size_t col = 0; col < 4; ++col) {
      double sum = col == 3 ? outer[row * 4 + 3] : 0.0;
      for (std::size_t k = 0; k < 3; ++k) sum += outer[row * 4 + k] * inner[k * 4 + col];
      r[row * 4 + col] = sum;
    }
  }
  return r;
}

Vec3 apply(const Affine& m, const aiVector3D& p) {
  const auto x = static_cast<double>(p.x);
  const auto y = static_cast<double>(p.y);
  const auto z = static_cast<double>(p.z);
  return {m[0] * x + m[1] * y + m[2] * z + m[3], m[4] * x + m[5] * y + m[6] * z + m[7],
          m[8] * x + m[9] * y + m[10] * z + m[11]};
}

bool is_identity(const Affine& m) {
  constexpr Affine kIdentity{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
  for (std::size_t k = 0; k < 12; ++k) {
    if (std::abs(m[k] - kIdentity[k]) > 1e-9) return false;
  }
  return true;
}

// Uniform scale of the linear part (cube root of |det|), for the notice.
double scale_of(const Affine& m) {
  const double det = m[0] * (m[5] * m[10] - m[6] * m[9]) - m[1] * (m[4] * m[10] - m[6] * m[8]) +
                     m[2] * (m[4] * m[9] - m[5] * m[8]);
  return std::cbrt(std::abs(det));
}

struct Placement {
  const aiMesh* mesh;
  Affine transform;
};

std::vector<Placement> placements(const aiScene& scene) {
  std::vector<Placement> out;
  std::vector<std::pair<const aiNode*, Affine>> stack;
  stack.emplace_back(scene.mRootNode, to_affine(scene.mRootNode->mTransformation));
  while (!stack.empty()) {
    const auto [node, transform] = stack.back();
    stack.pop_back();
    for (unsigned k = 0; k < node->mNumMeshes; ++k) {
      if (node->mMeshes[k] < scene.mNumMeshes)
        out.push_back({scene.mMeshes[node->mMeshes[k]], transform});
    }
    for (unsigned c = node->mNumChildren; c-- > 0;) {
      const aiNode* child = node->mChildren[c];
      stack.emplace_back(child, compose(transform, to_affine(child->mTransformation)));
    }
  }
  return out;
}

// Appends one placed mesh in world coordinates; the first problem found, or nullopt.
std::optional<Diagnostic> append_placement(TriMesh& out, const Placement& placed,
                                           const SourceLocation& where) {
  const aiMesh& mesh = *placed.mesh;
  const auto base = out.vertices.size();
  for (unsigned i = 0; i < mesh.mNumVertices; ++i) {
    const aiVector3D& raw = mesh.mVertices[i];
    if (!std::isfinite(raw.x) || !std::isfinite(raw.y) || !std::isfinite(raw.z)) {
      return make_error(where, "",
                        "vertex " + std::to_string(base + i) + " has a non-finite coordinate");
    }
    const Vec3 p = apply(placed.transform, raw);
    if (!is_finite(p) || std::abs(p.x) > 1e15 || std::abs(p.y) > 1e15 || std::abs(p.z) > 1e15) {
      return make_error(
          where, "",
          "vertex " + std::to_string(base + i) + " overflows after the file's transforms");
    }
    out.vertices.push_back(p);
  }
  for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
    const aiFace& face = mesh.mFaces[f];
    if (face.mNumIndices < 3) {
      return make_error(where, "",
                        "face " + std::to_string(out.faces.size()) + " has " +
                            std::to_string(face.mNumIndices) +
                            " vertices (a point or line); a face needs at least 3");
    }
    // Triangulate already split polygons; a fan covers any it left (convex by construction).
    for (unsigned k = 0; k < face.mNumIndices; ++k) {
      if (face.mIndices[k] >= mesh.mNumVertices) {
        return make_error(where, "",
                          "face " + std::to_string(out.faces.size()) + " uses vertex " +
                              std::to_string(face.mIndices[k]) + " of a mesh with " +
                              std::to_string(mesh.mNumVertices));
      }
    }
    for (unsigned k = 1; k + 1 < face.mNumIndices; ++k) {
      out.faces.push_back({static_cast<std::int32_t>(base + face.mIndices[0]),
                           static_cast<std::int32_t>(base + face.mIndices[k]),
                           static_cast<std::int32_t>(base + face.mIndices[k + 1])});
    }
    if (out.faces.size() > kMaxTriangles || out.vertices.size() > 3 * kMaxTriangles) {
      return make_error(
          where, "",
          "more than " + std::to_string(kMaxTriangles) + " triangles (the limit of one scene)");
    }
  }
  return std::nullopt;
}

// (OBJ files are checked by load_obj.)
std::optional<Diagnostic> check_text(const std::string& path, const std::string& ext) {
  using detail::TextMeshFormat;
  if (ext == ".off") return detail::check_mesh_numbers(path, TextMeshFormat::kOff);
  if (ext == ".stl" && detail::is_ascii_stl(path)) {
    return detail::check_mesh_numbers(path, TextMeshFormat::kStlAscii);
  }
  if (ext == ".ply" && detail::is_ascii_ply(path)) {
    return detail::check_mesh_numbers(path, TextMeshFormat::kPlyAscii);
  }
  return std::nullopt;
}

Result<TriMesh> import_with_assimp(const std::string& path, const SourceLocation& where) {
  Assimp::Importer importer;
  // Keep what the file holds: no joining, no cleaning (repair_mesh does that and reports it).
  const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    std::string why = importer.GetErrorString();
    if (why.empty()) why = "unknown error";
    return make_error(where, "", "cannot parse mesh: " + why);
  }
  TriMesh mesh;
  std::vector<Diagnostic> notices;
  const std::vector<Placement> placed = placements(*scene);
  bool transformed = false;
  for (const Placement& p : placed) {
    if (auto bad = append_placement(mesh, p, where)) return *bad;
    transformed = transformed || !is_identity(p.transform);
  }
  if (transformed) {
    const Affine root = to_affine(scene->mRootNode->mTransformation);
    std::string what = "applied the file's node transforms to " + std::to_string(placed.size()) +
                       " mesh placement(s)";
    if (!is_identity(root)) {
      what += "; the root transform (the file's unit and up axis) scales by " +
              std::to_string(scale_of(root));
      if (std::abs(root[5] / std::max(scale_of(root), 1e-300) - 1.0) > 1e-9)
        what += " and turns its up axis to +y";
    }
    notices.push_back(make_notice(where, "", what));
  }
  if (mesh.faces.empty()) return make_error(where, "", "mesh file has no faces");
  return Result<TriMesh>(std::move(mesh), std::move(notices));
}

}  // namespace

std::span<const std::string_view> supported_mesh_extensions() { return kExtensions; }

Result<TriMesh> import_mesh(const std::string& path) {
  const SourceLocation where{path, 0, 0};
  // Before anything opens the file: opening a FIFO blocks, /dev/zero never ends, and a directory
  // or an oversize file is refused here (the limit: SOFTPLAN_MAX_MESH_BYTES).
  if (const std::optional<std::string> problem = check_input_file(path, InputKind::kMesh)) {
    if (*problem == "does not exist") {
      return make_error(where, "", "cannot open mesh file (missing or unreadable)");
    }
    return make_error(where, "", *problem);
  }
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) return make_error(where, "", "cannot open mesh file (missing or unreadable)");
  }
  const std::string ext = lower_extension(path);
  const auto supported = supported_mesh_extensions();
  if (std::find(supported.begin(), supported.end(), ext) == supported.end()) {
    std::string list;
    for (const std::string_view e : supported) list += (list.empty() ? "" : ", ") + std::string(e);
    return make_error(where, "", "unknown mesh format '" + ext + "' (supported: " + list + ")");
  }
  if (ext == ".obj") return load_obj(path);
  if (ext == ".ply") {
    if (auto bad = detail::check_ply(path)) return *bad;
  }
  if (auto bad = check_text(path, ext)) return *bad;
  return import_with_assimp(path, where);
}

}  // namespace softplan
