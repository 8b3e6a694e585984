#pragma once
// The GLB container (binary glTF 2.0) checked before Assimp reads it: Assimp sizes its buffers
// from the header's and the chunks' lengths, so a chunk that claims 4 GB in a 704-byte file
// makes it allocate 4 GB before it finds the file short.

#include <cstdint>
#include <optional>
#include <string>

#include "softplan/base/result.hpp"

namespace softplan::detail {

struct ByteRange {
  std::uint64_t offset = 0;
  std::uint64_t length = 0;
};

struct GlbLayout {
  ByteRange json;                // the JSON chunk's data
  std::optional<ByteRange> bin;  // the first BIN chunk's data (buffer 0 without a uri)
};

// The chunks of a GLB file whose header (magic 'glTF', version 2, total length) and every chunk
// (8-byte header, data) fit the file; otherwise an error saying what is claimed against what
// the file holds.
Result<GlbLayout> read_glb_layout(const std::string& path);

}  // namespace softplan::detail
