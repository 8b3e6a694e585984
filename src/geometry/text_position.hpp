#pragma once
// Line and column of a byte in a text the checks read whole (JSON, XML), for located messages.

#include <cstddef>
#include <string_view>

namespace softplan::detail {

struct TextPosition {
  int line = 0;  // 1-based
  int column = 0;
};

// The line and column of byte `offset` of `text` (1-based; columns count bytes).
TextPosition position_of(std::string_view text, std::size_t offset);

}  // namespace softplan::detail
