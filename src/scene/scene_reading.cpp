// Part of the scene loader (scene_loader.cpp, scene_reading.hpp): what the section readers share:
// vectors as text, paths relative to the scene file and one import per mesh file.
#include "scene/scene_reading.hpp"

#include <filesystem>
#include <string>
#include <vector>

#include "geometry/mesh_import.hpp"

namespace softplan::scene_detail {
namespace {

// A forwarded mesh validator can report one error per edge; beyond this many only a count.
constexpr std::size_t kMaxMeshDiagnostics = 8;

}  // namespace

std::string vec_text(const Vec3& v) {
  return "[" + format_number(v.x) + ", " + format_number(v.y) + ", " + format_number(v.z) + "]";
}

std::string resolve_path(const std::string& scene_file, const std::string& path) {
  const std::filesystem::path p(path);
  if (p.is_absolute()) return path;
  return (std::filesystem::path(scene_file).parent_path() / p).lexically_normal().string();
}

void forward_mesh_diagnostics(DiagnosticSink& sink, const std::vector<Diagnostic>& diagnostics,
                              const SourceLocation& where, const std::string& key) {
  std::size_t errors = 0;
  for (const Diagnostic& d : diagnostics) {
    if (d.severity == Severity::kError && ++errors > kMaxMeshDiagnostics) continue;
    std::string message = d.message;
    if (!d.where.file.empty()) {
      std::string origin = d.where.file;
      if (d.where.line > 0) origin += ":" + std::to_string(d.where.line);
      if (d.where.line > 0 && d.where.column > 0) origin += ":" + std::to_string(d.where.column);
      message = origin + ": " + message;
    }
    if (d.severity == Severity::kError) {
      sink.error(where, key, std::move(message));
    } else {
      sink.notice(where, key, std::move(message));
    }
  }
  if (errors > kMaxMeshDiagnostics) {
    sink.error(where, key,
               "... and " + std::to_string(errors - kMaxMeshDiagnostics) + " more mesh errors");
  }
}

const ImportedMesh& import_cached(SceneReading& ctx, const std::string& resolved,
                                  const std::string& key) {
  auto it = ctx.imported.find(resolved);
  if (it == ctx.imported.end()) {
    it = ctx.imported.emplace(resolved, ImportedMesh{import_mesh(resolved), key}).first;
  }
  return it->second;
}

bool forward_import(SceneReading& ctx, const std::string& resolved, const std::string& given,
                    const SourceLocation& where, const std::string& key) {
  auto it = ctx.imported.find(resolved);
  if (it == ctx.imported.end()) return false;
  ImportedMesh& mesh = it->second;
  if (!mesh.reported) {
    mesh.reported = true;
    mesh.first_key = key;
    forward_mesh_diagnostics(ctx.sink, mesh.result.diagnostics(), where, key);
  } else if (!mesh.result.ok()) {
    ctx.sink.error(where, key,
                   given + ": the mesh file cannot be used (its errors are reported at " +
                       mesh.first_key + ")");
  }
  return mesh.result.ok();
}

}  // namespace softplan::scene_detail
