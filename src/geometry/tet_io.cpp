#include "geometry/tet_io.hpp"

#include <algorithm>
#include <cctype>
#include <utility>

#include "geometry/tet_io_msh.hpp"
#include "geometry/tet_io_tetgen.hpp"
#include "geometry/tet_io_vtk.hpp"
#include "geometry/tet_io_vtu.hpp"
#include "geometry/tet_validation.hpp"

namespace softplan {
namespace {

std::string extension_of(const std::string& path) {
  const std::size_t dot = path.rfind('.');
  const std::size_t slash = path.find_last_of("/\\");
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

Result<TetMesh> read_raw(const std::string& path) {
  const std::string ext = extension_of(path);
  if (ext == ".node" || ext == ".ele") return read_tetgen(path);
  if (ext == ".msh") return read_msh(path);
  if (ext == ".vtk") return read_vtk(path);
  if (ext == ".vtu") return read_vtu(path);
  return make_error({path, 0, 0}, "",
                    "unknown tetrahedral mesh extension '" + ext +
                        "' (expected .node or .ele (TetGen), .msh (Gmsh 4.1), .vtk or .vtu)");
}

}  // namespace

Result<TetMesh> read_tet_file(const std::string& path) {
  Result<TetMesh> raw = read_raw(path);
  if (!raw.ok()) return raw;
  std::vector<Diagnostic> notices = std::move(raw.diagnostics());
  Result<TetMesh> valid = validate_tet_mesh(std::move(raw).value(), path);
  notices.insert(notices.end(), valid.diagnostics().begin(), valid.diagnostics().end());
  if (!valid.ok()) return Result<TetMesh>::failure(std::move(notices));
  return Result<TetMesh>(std::move(valid).value(), std::move(notices));
}

}  // namespace softplan
