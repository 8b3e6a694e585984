#include "geometry/text_position.hpp"

#include <algorithm>
#include <climits>

namespace softplan::detail {

TextPosition position_of(std::string_view text, std::size_t offset) {
  const std::string_view before = text.substr(0, std::min(offset, text.size()));
  const auto newlines = static_cast<std::size_t>(std::count(before.begin(), before.end(), '\n'));
  const std::size_t line_start = before.rfind('\n');
  const std::size_t column =
      line_start == std::string_view::npos ? offset + 1 : offset - line_start;
  // A 2 GiB file on one line has columns past INT_MAX: those are clamped.
  auto as_int = [](std::size_t v) { return static_cast<int>(std::min<std::size_t>(v, INT_MAX)); };
  return {as_int(newlines + 1), as_int(column)};
}

}  // namespace softplan::detail
