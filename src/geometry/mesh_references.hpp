#pragma once
// The files a mesh file may make us read besides itself: glTF buffers and images, COLLADA
// references, OBJ material libraries. A mesh is untrusted input, and so are the paths it names:
// a buffer URI naming a FIFO blocks the reader for ever, and `../../x` would turn any file the
// user can read into geometry. Only regular files inside the mesh's own folder (symlinks
// resolved) are allowed, within the size limit of a mesh file.

#include <assimp/DefaultIOSystem.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace softplan::detail {

class MeshFolder {
 public:
  explicit MeshFolder(const std::string& mesh_path);

  // nullopt when `path` (as a reader would open it: absolute, or relative to the working
  // directory) may be read; otherwise why not ("is a FIFO, not a regular file", ...).
  [[nodiscard]] std::optional<std::string> refusal(const std::string& path) const;

  // The same for a reference written in the mesh file, relative to its folder.
  [[nodiscard]] std::optional<std::string> reference_refusal(const std::string& reference) const;

  // The path a reference written in the mesh file names.
  [[nodiscard]] std::string resolve(const std::string& reference) const;

 private:
  std::filesystem::path mesh_;    // as given
  std::filesystem::path folder_;  // the mesh's folder as given (where references start)
  std::filesystem::path canonical_mesh_;
  std::filesystem::path canonical_folder_;
};

// Assimp's file access for one import, limited to what MeshFolder allows: every refused path is
// recorded (Assimp may carry on without it, or its error may not name the file) and opens as
// missing. Allowed files open through Assimp's DefaultIOSystem.
class GuardedIOSystem : public Assimp::DefaultIOSystem {
 public:
  struct Refusal {
    std::string path;
    std::string why;
    bool missing = false;  // only an error when the import failed (a reader may probe)
  };
  GuardedIOSystem(const MeshFolder& folder, std::vector<Refusal>& refused)
      : folder_(folder), refused_(&refused) {}

  bool Exists(const char* file) const override;
  Assimp::IOStream* Open(const char* file, const char* mode) override;

 private:
  bool allowed(const char* file) const;

  const MeshFolder& folder_;
  std::vector<Refusal>* refused_;
};

}  // namespace softplan::detail
