#include "geometry/obj_mtllib_check.hpp"

#include <fstream>
#include <string_view>

namespace softplan::detail {

std::optional<Diagnostic> check_obj_mtllibs(const std::string& path, const MeshFolder& folder) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const std::size_t start = line.find_first_not_of(" \t");
    if (start == std::string::npos || line.compare(start, 6, "mtllib") != 0) continue;
    // tinyobjloader splits the rest of the line at blanks, one library per word.
    std::size_t pos = start + 6;
    if (pos < line.size() && line[pos] != ' ' && line[pos] != '\t') continue;
    while (pos < line.size()) {
      pos = line.find_first_not_of(" \t\r", pos);
      if (pos == std::string::npos) break;
      const std::size_t end = std::min(line.find_first_of(" \t\r", pos), line.size());
      const std::string name = line.substr(pos, end - pos);
      std::optional<std::string> why = folder.reference_refusal(name);
      if (why && *why != "does not exist") {
        return make_error({path, number, static_cast<int>(pos) + 1}, "",
                          "mtllib '" + name + "' " + *why);
      }
      pos = end;
    }
  }
  return std::nullopt;
}

}  // namespace softplan::detail
