// Fuzzes the mesh-file path: the first byte picks the format (OBJ, ASCII or binary STL, OFF,
// PLY), the rest is the file; then import (the strict number scan, tinyobjloader or Assimp),
// obstacle repair and classification, and soft-body validation. Every failure must come back as
// a located error, never a crash, a hang or an error without a message.
#include <unistd.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "geometry/mesh_import.hpp"
#include "geometry/mesh_repair.hpp"
#include "geometry/mesh_validation.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  constexpr std::array<const char*, 4> kExtensions{".obj", ".stl", ".off", ".ply"};
  // The system's temporary folder (TMPDIR, else /tmp): a fuzzing machine may keep /tmp small.
  static const std::string kDir = std::filesystem::temp_directory_path().string();
  const std::string path = kDir + "/softplan_fuzz_" + std::to_string(getpid()) +
                           kExtensions[static_cast<std::size_t>(data[0]) % kExtensions.size()];
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return 0;
  std::fwrite(data + 1, 1, size - 1, f);
  std::fclose(f);
  softplan::Result<softplan::TriMesh> mesh = softplan::import_mesh(path);
  if (mesh.ok()) {
    (void)softplan::validate_soft_body_mesh(mesh.value(), path);
    (void)softplan::repair_obstacle_mesh(mesh.value(), softplan::MeshSides::kAuto, path);
  } else if (mesh.diagnostics().empty()) {
    __builtin_trap();
  }
  std::remove(path.c_str());
  return 0;
}
