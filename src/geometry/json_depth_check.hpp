#pragma once
// JSON nesting checked before a recursive reader sees it: Assimp's glTF reader (RapidJSON)
// recurses once per `[` or `{`, so a file nesting 200 000 arrays overflows the stack.

#include <cstddef>
#include <optional>
#include <string_view>

#include "geometry/text_position.hpp"

namespace softplan::detail {

// The most `[`/`{` a mesh's JSON may have open at once; real glTF files need fewer than 10.
inline constexpr std::size_t kMaxJsonDepth = 256;

// Where the JSON text first opens its (kMaxJsonDepth + 1)-th level, or nullopt. Brackets inside
// strings do not count; the text is not otherwise validated.
std::optional<TextPosition> find_json_too_deep(std::string_view text);

}  // namespace softplan::detail
