#include "geometry/mesh_import.hpp"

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

#include "base/input_file.hpp"
#include "geometry/collada_check.hpp"
#include "geometry/gltf_check.hpp"
#include "geometry/mesh_references.hpp"
#include "geometry/mesh_text_check.hpp"
#include "geometry/obj_io.hpp"
#include "geometry/obj_mtllib_check.hpp"
#include "geometry/off_io.hpp"
#include "geometry/ply_check.hpp"
#include "geometry/stl_check.hpp"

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
  unsigned index;  // in aiScene::mMeshes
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
        out.push_back({scene.mMeshes[node->mMeshes[k]], node->mMeshes[k], transform});
    }
    for (unsigned c = node->mNumChildren; c-- > 0;) {
      const aiNode* child = node->mChildren[c];
      stack.emplace_back(child, compose(transform, to_affine(child->mTransformation)));
    }
  }
  return out;
}

// A mesh as the user can find it in the file: Assimp names it after the file's mesh (COLLADA's
// geometry, glTF's mesh with "-P" for its primitive P when it has several).
std::string mesh_name(const Placement& placed) {
  const std::string name(placed.mesh->mName.C_Str());
  return "mesh '" + (name.empty() ? std::string("(unnamed)") : name) + "' (mesh " +
         std::to_string(placed.index) + " of the file)";
}

// Line and point primitives the import left out (a modeller's drawn edges and markers).
struct Skipped {
  std::size_t lines = 0;
  std::size_t points = 0;
  std::size_t meshes = 0;
};

std::optional<Diagnostic> append_vertices(TriMesh& out, const Placement& placed,
                                          const SourceLocation& where) {
  const aiMesh& mesh = *placed.mesh;
  for (unsigned i = 0; i < mesh.mNumVertices; ++i) {
    const aiVector3D& raw = mesh.mVertices[i];
    if (!std::isfinite(raw.x) || !std::isfinite(raw.y) || !std::isfinite(raw.z)) {
      return make_error(
          where, "",
          mesh_name(placed) + ": vertex " + std::to_string(i) + " has a non-finite coordinate");
    }
    const Vec3 p = apply(placed.transform, raw);
    if (!is_finite(p) || std::abs(p.x) > 1e15 || std::abs(p.y) > 1e15 || std::abs(p.z) > 1e15) {
      return make_error(where, "",
                        mesh_name(placed) + ": vertex " + std::to_string(i) +
                            " overflows after the file's transforms");
    }
    out.vertices.push_back(p);
  }
  return std::nullopt;
}

// Appends one placed mesh in world coordinates, its lines and points counted in `skipped`;
// the first problem found, or nullopt.
std::optional<Diagnostic> append_placement(TriMesh& out, const Placement& placed,
                                           const SourceLocation& where, Skipped& skipped) {
  const aiMesh& mesh = *placed.mesh;
  const auto base = out.vertices.size();
  if (auto bad = append_vertices(out, placed, where)) return bad;
  bool skipped_here = false;
  for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
    const aiFace& face = mesh.mFaces[f];
    if (face.mNumIndices < 3) {
      (face.mNumIndices == 2 ? skipped.lines : skipped.points) += 1;
      skipped_here = true;
      continue;
    }
    // Triangulate already split polygons; a fan covers any it left (convex by construction).
    for (unsigned k = 0; k < face.mNumIndices; ++k) {
      if (face.mIndices[k] >= mesh.mNumVertices) {
        return make_error(where, "",
                          mesh_name(placed) + ": face " + std::to_string(f) + " uses vertex " +
                              std::to_string(face.mIndices[k]) + " of the mesh's " +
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
  if (skipped_here) ++skipped.meshes;
  return std::nullopt;
}

// (OBJ files are checked by load_obj.)
std::optional<Diagnostic> check_text(const std::string& path, const std::string& ext) {
  using detail::TextMeshFormat;
  if (ext == ".stl" && detail::is_ascii_stl(path)) {
    return detail::check_mesh_numbers(path, TextMeshFormat::kStlAscii);
  }
  if (ext == ".ply" && detail::is_ascii_ply(path)) {
    return detail::check_mesh_numbers(path, TextMeshFormat::kPlyAscii);
  }
  return std::nullopt;
}

using Refusal = detail::GuardedIOSystem::Refusal;

// The error for what the guarded IO system refused: any refusal of an existing file (Assimp
// may have carried on without it), a missing file only when the import failed.
std::optional<Diagnostic> refusal_error(const std::vector<Refusal>& refused, bool failed,
                                        const SourceLocation& where) {
  for (const Refusal& r : refused) {
    if (!r.missing || failed) {
      return make_error(where, "", "the mesh refers to '" + r.path + "', which " + r.why);
    }
  }
  return std::nullopt;
}

// The transform notice: what the file's own node transforms did.
Diagnostic transform_notice(const aiScene& scene, std::size_t placements,
                            const SourceLocation& where) {
  const Affine root = to_affine(scene.mRootNode->mTransformation);
  std::string what =
      "applied the file's node transforms to " + std::to_string(placements) + " mesh placement(s)";
  if (!is_identity(root)) {
    what += "; the root transform (the file's unit and up axis) scales by " +
            std::to_string(scale_of(root));
    if (std::abs(root[5] / std::max(scale_of(root), 1e-300) - 1.0) > 1e-9)
      what += " and turns its up axis to +y";
  }
  return make_notice(where, "", what);
}

Result<TriMesh> merge_placements(const aiScene& scene, const SourceLocation& where) {
  TriMesh mesh;
  std::vector<Diagnostic> notices;
  const std::vector<Placement> placed = placements(scene);
  bool transformed = false;
  Skipped skipped;
  for (const Placement& p : placed) {
    if (auto bad = append_placement(mesh, p, where, skipped)) return *bad;
    transformed = transformed || !is_identity(p.transform);
  }
  const std::string primitives = std::to_string(skipped.lines) + " line and " +
                                 std::to_string(skipped.points) + " point primitives";
  if (mesh.faces.empty() && skipped.meshes > 0) {
    return make_error(where, "", "mesh file has no triangles, only " + primitives);
  }
  if (mesh.faces.empty()) return make_error(where, "", "mesh file has no faces");
  if (transformed) notices.push_back(transform_notice(scene, placed.size(), where));
  if (skipped.meshes > 0) {
    notices.push_back(make_notice(where, "",
                                  "skipped " + primitives + " (a modeller's drawn edges) in " +
                                      std::to_string(skipped.meshes) +
                                      (skipped.meshes == 1 ? " mesh" : " meshes")));
  }
  return Result<TriMesh>(std::move(mesh), std::move(notices));
}

Result<TriMesh> import_with_assimp(const std::string& path, const detail::MeshFolder& folder,
                                   const SourceLocation& where) {
  std::vector<Refusal> refused;
  Assimp::Importer importer;  // owns the IO system, destroyed before `refused`
  importer.SetIOHandler(new detail::GuardedIOSystem(folder, refused));
  // Keep what the file holds: no joining, no cleaning (repair_mesh does that and reports it).
  const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate);
  const bool failed = scene == nullptr || scene->mRootNode == nullptr;
  if (auto bad = refusal_error(refused, failed, where)) return *bad;
  if (failed) {
    std::string why = importer.GetErrorString();
    if (why.empty()) why = "unknown error";
    return make_error(where, "", "cannot parse mesh: " + why);
  }
  return merge_placements(*scene, where);
}

// The checks of the formats whose readers trust their input, before they read it.
std::optional<Diagnostic> check_before_reading(const std::string& path, const std::string& ext,
                                               const detail::MeshFolder& folder) {
  if (ext == ".obj") return detail::check_obj_mtllibs(path, folder);
  if (ext == ".ply") {
    if (auto bad = detail::check_ply(path)) return bad;
  }
  if (ext == ".stl" && !detail::is_ascii_stl(path)) return detail::check_binary_stl(path);
  if (ext == ".dae") return detail::check_collada(path);
  if (ext == ".gltf" || ext == ".glb") return detail::check_gltf(path, ext == ".glb", folder);
  return check_text(path, ext);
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
  const detail::MeshFolder folder(path);
  if (auto bad = check_before_reading(path, ext, folder)) return *bad;
  if (ext == ".obj") return load_obj(path);
  if (ext == ".off") return read_off(path);
  return import_with_assimp(path, folder, where);
}

}  // namespace softplan
