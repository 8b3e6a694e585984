#include "geometry/obj_io.hpp"

#include <tiny_obj_loader.h>

#include <cmath>
#include <fstream>
#include <optional>

#include "base/input_file.hpp"
#include "geometry/mesh_import.hpp"
#include "geometry/mesh_text_check.hpp"

namespace softplan {

Result<TriMesh> load_obj(const std::string& path) {
  const SourceLocation where{path, 0, 0};
  // Before anything opens the file (a FIFO would block, /dev/zero never ends).
  if (const std::optional<std::string> problem = check_input_file(path, InputKind::kMesh)) {
    if (*problem == "does not exist") {
      return make_error(where, "", "cannot open OBJ file (missing or unreadable)");
    }
    return make_error(where, "", *problem);
  }
  {
    std::ifstream probe(path);
    if (!probe) return make_error(where, "", "cannot open OBJ file (missing or unreadable)");
  }
  // tinyobjloader reads a word as 0, wraps an index past 2^31 and drops a face with two
  // vertices: the numbers are checked first, each problem located at its line and column.
  if (auto bad = detail::check_mesh_numbers(path, detail::TextMeshFormat::kObj)) return *bad;
  tinyobj::ObjReaderConfig config;
  config.triangulate = true;
  config.vertex_color = false;
  tinyobj::ObjReader reader;
  if (!reader.ParseFromFile(path, config)) {
    std::string why = reader.Error();
    while (!why.empty() && (why.back() == '\n' || why.back() == '\r')) why.pop_back();
    return make_error(where, "", "cannot parse OBJ: " + (why.empty() ? "unknown error" : why));
  }
  const tinyobj::attrib_t& attrib = reader.GetAttrib();
  TriMesh mesh;
  const std::size_t nv = attrib.vertices.size() / 3;
  mesh.vertices.reserve(nv);
  for (std::size_t i = 0; i < nv; ++i) {
    const Vec3 v{static_cast<double>(attrib.vertices[3 * i]),
                 static_cast<double>(attrib.vertices[3 * i + 1]),
                 static_cast<double>(attrib.vertices[3 * i + 2])};
    if (!is_finite(v))
      return make_error(where, "", "vertex " + std::to_string(i) + " has a non-finite coordinate");
    mesh.vertices.push_back(v);
  }
  for (const tinyobj::shape_t& shape : reader.GetShapes()) {
    const auto& idx = shape.mesh.indices;
    for (std::size_t f = 0; f + 2 < idx.size(); f += 3) {
      Face face{idx[f].vertex_index, idx[f + 1].vertex_index, idx[f + 2].vertex_index};
      for (std::int32_t v : face) {
        if (v < 0 || static_cast<std::size_t>(v) >= nv) {
          return make_error(where, "",
                            "face " + std::to_string(mesh.faces.size()) + " uses vertex " +
                                std::to_string(v) + " but the file has " + std::to_string(nv) +
                                " vertices");
        }
      }
      mesh.faces.push_back(face);
    }
    if (mesh.faces.size() > kMaxMeshTriangles) {
      return make_error(
          where, "",
          "more than " + std::to_string(kMaxMeshTriangles) + " triangles (the limit of one scene)");
    }
  }
  if (mesh.faces.empty()) return make_error(where, "", "OBJ file has no faces");
  return mesh;
}

}  // namespace softplan
