#pragma once
// The bytes of a glTF file's buffers, for the checks that read accessors before Assimp does:
// a `data:` URI (base64, decoded once), the BIN chunk of a GLB, or a file beside the mesh (read
// by range, never whole). Every declared length is held against the bytes really there.

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "geometry/glb_check.hpp"
#include "geometry/mesh_references.hpp"

namespace softplan::detail {

class GltfBuffers {
 public:
  // `doc` and `folder` must outlive this object; `glb_bin` is the GLB's BIN chunk, if any.
  GltfBuffers(const nlohmann::json& doc, std::string path, const MeshFolder& folder,
              std::optional<ByteRange> glb_bin)
      : doc_(doc), path_(std::move(path)), folder_(folder), glb_bin_(glb_bin) {}

  // The declared byteLength of buffer `index`, after checking that its data holds that many
  // bytes; otherwise the problem.
  std::optional<std::string> byte_length(std::uint64_t index, std::uint64_t& length);

  // `length` bytes from byte `offset` of buffer `index` (within its checked byteLength).
  std::optional<std::string> read(std::uint64_t index, std::uint64_t offset, std::uint64_t length,
                                  std::vector<unsigned char>& out);

 private:
  struct Source {
    std::uint64_t declared = 0;
    std::string file;  // read from `file` at `file_offset` ...
    std::uint64_t file_offset = 0;
    std::vector<unsigned char> data;  // ... or from the decoded data: URI
  };
  std::optional<std::string> open(std::uint64_t index, Source& source);

  const nlohmann::json& doc_;
  std::string path_;
  const MeshFolder& folder_;
  std::optional<ByteRange> glb_bin_;
  std::map<std::uint64_t, Source> sources_;
};

// True for a `data:` URI.
bool is_data_uri(const std::string& uri);

}  // namespace softplan::detail
