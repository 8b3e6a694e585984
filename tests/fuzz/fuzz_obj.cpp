// Fuzzes the OBJ path: tinyobjloader parsing, then soft-body and obstacle validation.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "softplan/geometry/mesh_validation.hpp"
#include "softplan/geometry/obj_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = "/tmp/softplan_fuzz_" + std::to_string(getpid()) + ".obj";
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  softplan::Result<softplan::TriMesh> mesh = softplan::load_obj(path);
  if (mesh.ok()) {
    (void)softplan::validate_soft_body_mesh(mesh.value(), path);
    (void)softplan::validate_obstacle_mesh(mesh.value(), path);
  } else if (mesh.diagnostics().empty()) {
    __builtin_trap();
  }
  std::remove(path.c_str());
  return 0;
}
