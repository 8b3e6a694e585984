// Fuzzes the tetrahedral mesh readers: the first byte picks the format (TetGen .node + .ele, MSH,
// legacy VTK, VTU), the rest is the file (for TetGen: the .node, then after the first NUL byte
// the .ele); then read_tet_file's validation and the boundary. Every failure must come back as a
// located error, never a crash, a hang or an error without a message.
#include <unistd.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>

#include "geometry/tet_io.hpp"
#include "geometry/tet_topology.hpp"

namespace {

void write(const std::string& path, std::string_view bytes) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return;
  std::fwrite(bytes.data(), 1, bytes.size(), f);
  std::fclose(f);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  constexpr std::array<const char*, 4> kExtensions{".node", ".msh", ".vtk", ".vtu"};
  static const std::string kDir = std::filesystem::temp_directory_path().string();
  const std::string stem = kDir + "/softplan_fuzz_tet_" + std::to_string(getpid());
  const std::string ext = kExtensions[static_cast<std::size_t>(data[0]) % kExtensions.size()];
  const std::string_view body(reinterpret_cast<const char*>(data + 1), size - 1);
  const std::string path = stem + ext;
  if (ext == ".node") {
    const std::size_t nul = body.find('\0');
    write(path, body.substr(0, nul));
    write(stem + ".ele", nul == std::string_view::npos ? std::string_view{} : body.substr(nul + 1));
  } else {
    write(path, body);
  }
  const softplan::Result<softplan::TetMesh> mesh = softplan::read_tet_file(path);
  if (mesh.ok()) {
    (void)softplan::tet_boundary(mesh.value());
  } else if (mesh.diagnostics().empty() || mesh.diagnostics().front().message.empty()) {
    __builtin_trap();
  }
  std::remove(path.c_str());
  std::remove((stem + ".ele").c_str());
  return 0;
}
