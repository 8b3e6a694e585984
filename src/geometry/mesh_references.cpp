#include "geometry/mesh_references.hpp"

#include <cstring>
#include <system_error>

#include "base/input_file.hpp"

namespace softplan::detail {
namespace {

namespace fs = std::filesystem;

// Symlinks resolved, `.` and `..` folded; the path as far as it exists, the rest appended.
fs::path canonical_of(const fs::path& path) {
  std::error_code ec;
  fs::path absolute = fs::absolute(path, ec);
  if (ec) return path.lexically_normal();
  fs::path resolved = fs::weakly_canonical(absolute, ec);
  return ec ? absolute.lexically_normal() : resolved;
}

bool is_inside(const fs::path& path, const fs::path& folder) {
  auto p = path.begin();
  for (auto f = folder.begin(); f != folder.end(); ++f, ++p) {
    if (f->empty()) continue;  // a trailing separator
    if (p == path.end() || *p != *f) return false;
  }
  return true;
}

}  // namespace

MeshFolder::MeshFolder(const std::string& mesh_path)
    : mesh_(mesh_path),
      folder_(fs::path(mesh_path).parent_path()),
      canonical_mesh_(canonical_of(mesh_path)),
      canonical_folder_(canonical_of(folder_.empty() ? fs::path(".") : folder_)) {}

std::optional<std::string> MeshFolder::refusal(const std::string& path) const {
  const fs::path resolved = canonical_of(path);
  // The mesh file itself is read however it was reached (it may be a symlink from elsewhere).
  if (path == mesh_.string() || resolved == canonical_mesh_) return std::nullopt;
  if (!is_inside(resolved, canonical_folder_)) {
    return "is outside the mesh's folder " + canonical_folder_.string() +
           " (a mesh may only refer to files beside it)";
  }
  // Regular files only, within the mesh size limit: a FIFO would block, /dev/zero never ends.
  if (std::optional<std::string> problem = check_input_file(path, InputKind::kMesh)) {
    return problem;
  }
  return std::nullopt;
}

std::optional<std::string> MeshFolder::reference_refusal(const std::string& reference) const {
  if (fs::path(reference).is_absolute()) {
    return "is an absolute path (a mesh may only refer to files beside it)";
  }
  return refusal(resolve(reference));
}

std::string MeshFolder::resolve(const std::string& reference) const {
  return (folder_ / reference).string();
}

bool GuardedIOSystem::allowed(const char* file) const {
  if (file == nullptr) return false;
  std::optional<std::string> why = folder_.refusal(file);
  if (!why) return true;
  for (const Refusal& r : *refused_) {
    if (r.path == file) return false;
  }
  const bool missing = *why == "does not exist";
  refused_->push_back({file, std::move(*why), missing});
  return false;
}

bool GuardedIOSystem::Exists(const char* file) const {
  // DefaultIOSystem::Exists opens the file to see: a FIFO would block it.
  return allowed(file);
}

Assimp::IOStream* GuardedIOSystem::Open(const char* file, const char* mode) {
  // Assimp only reads; a mode that could write or create is refused like a foreign file.
  if (mode == nullptr || std::strpbrk(mode, "wa+") != nullptr) return nullptr;
  if (!allowed(file)) return nullptr;
  return DefaultIOSystem::Open(file, mode);
}

}  // namespace softplan::detail
