#include "geometry/tet_io_text.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>
#include <utility>

#include "geometry/text_scanner.hpp"

namespace softplan::detail {

Result<std::string> read_tet_bytes(const std::string& path) {
  const SourceLocation where{path, 0, 0};
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) {
    return make_error(where, "", "cannot open mesh file (missing or unreadable)");
  }
  // A FIFO or a device (/dev/zero) would block or never end.
  if (!std::filesystem::is_regular_file(status)) {
    return make_error(where, "", "mesh file is not a regular file");
  }
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) return make_error(where, "", "cannot open mesh file (missing or unreadable)");
  if (size > kMaxTetFileBytes) {
    return make_error(where, "",
                      "tetrahedral mesh file of " + std::to_string(size) +
                          " bytes is beyond the limit of " +
                          std::to_string(kMaxTetFileBytes >> 20U) + " MiB");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return make_error(where, "", "cannot open mesh file (missing or unreadable)");
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  if (static_cast<std::uintmax_t>(in.gcount()) != size) {
    return make_error(where, "", "cannot read the whole mesh file");
  }
  return bytes;
}

std::size_t reserve_bound(std::int64_t count, std::size_t bytes, std::size_t min_item_bytes) {
  if (count <= 0) return 0;
  return std::min(static_cast<std::size_t>(count),
                  bytes / std::max<std::size_t>(1, min_item_bytes));
}

TextCursor::TextCursor(std::string path, std::string_view text, bool comments)
    : path_(std::move(path)), text_(text), comments_(comments) {}

void TextCursor::skip_blank() {
  while (pos_ < text_.size()) {
    const char c = text_[pos_];
    if (c == '\n') {
      ++line_;
      line_start_ = ++pos_;
    } else if (c == ' ' || c == '\t' || c == '\r') {
      ++pos_;
    } else if (comments_ && c == '#') {
      while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    } else {
      return;
    }
  }
}

bool TextCursor::next(std::string_view& token) {
  skip_blank();
  token_start_ = pos_;
  token_line_ = line_;
  token_line_start_ = line_start_;
  std::size_t end = pos_;
  while (end < text_.size()) {
    const char c = text_[end];
    if (c == ' ' || c == '\t' || c == '\r' || c == '\n' || (comments_ && c == '#')) break;
    ++end;
  }
  token = text_.substr(pos_, end - pos_);
  pos_ = end;
  return !token.empty();
}

bool TextCursor::next_line(std::vector<std::string_view>& tokens) {
  tokens.clear();
  skip_blank();
  if (pos_ >= text_.size()) return false;
  const int line = line_;
  std::string_view token;
  while (line_ == line && next(token)) {
    tokens.push_back(token);
    // Stay on this line: skip_blank would cross into the next.
    while (pos_ < text_.size() &&
           (text_[pos_] == ' ' || text_[pos_] == '\t' || text_[pos_] == '\r')) {
      ++pos_;
    }
    if (pos_ < text_.size() && comments_ && text_[pos_] == '#') {
      while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    }
    if (pos_ >= text_.size() || text_[pos_] == '\n') break;
  }
  return true;
}

void TextCursor::skip_line() {
  while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  if (pos_ < text_.size()) {
    ++line_;
    line_start_ = ++pos_;
  }
}

int TextCursor::line_at(std::size_t offset) const {
  return 1 + static_cast<int>(std::count(
                 text_.begin(), text_.begin() + static_cast<std::ptrdiff_t>(offset), '\n'));
}

void TextCursor::seek(std::size_t offset) {
  pos_ = std::min(offset, text_.size());
  line_ = line_at(pos_);
  const std::size_t newline = text_.rfind('\n', pos_ == 0 ? 0 : pos_ - 1);
  line_start_ = (newline == std::string_view::npos || pos_ == 0) ? 0 : newline + 1;
}

Diagnostic TextCursor::error(const std::string& message) const {
  if (token_line_ == 0) return make_error({path_, line_, 0}, "", message);
  return make_error({path_, token_line_, static_cast<int>(token_start_ - token_line_start_) + 1},
                    "", message);
}

std::optional<std::string> coordinate_problem(std::string_view token, double& value) {
  return bad_number(token, value);
}

Diagnostic TextCursor::error_at(std::string_view token, const std::string& message) const {
  const auto at = static_cast<std::size_t>(token.data() - text_.data());
  const std::size_t newline = at == 0 ? std::string_view::npos : text_.rfind('\n', at - 1);
  const std::size_t start = newline == std::string_view::npos ? 0 : newline + 1;
  const int line = at >= line_start_ ? line_ : line_at(at);
  return make_error({path_, line, static_cast<int>(at - start) + 1}, "", message);
}

std::optional<Diagnostic> TextCursor::coordinate_in(std::string_view token, double& out,
                                                    const std::string& what) const {
  if (auto bad = bad_number(token, out)) {
    return error_at(token, what + " '" + std::string(token.substr(0, 40)) + "' " + *bad);
  }
  return std::nullopt;
}

std::optional<Diagnostic> TextCursor::integer_in(std::string_view token, std::int64_t& out,
                                                 const std::string& what, std::int64_t low,
                                                 std::int64_t high) const {
  bool overflow = false;
  const std::optional<std::int64_t> value = parse_index(token, overflow);
  if (!value) {
    return error_at(token,
                    what + " '" + std::string(token.substr(0, 40)) + "' is not a whole number");
  }
  if (*value < low || *value > high) {
    return error_at(token, what + " " + std::string(token) + " is outside [" + std::to_string(low) +
                               ", " + std::to_string(high) + "]");
  }
  out = *value;
  return std::nullopt;
}

std::optional<Diagnostic> TextCursor::coordinate(double& out, const std::string& what) {
  std::string_view token;
  if (!next(token)) return error("the file ends inside " + what);
  return coordinate_in(token, out, what);
}

std::optional<Diagnostic> TextCursor::integer(std::int64_t& out, const std::string& what,
                                              std::int64_t low, std::int64_t high) {
  std::string_view token;
  if (!next(token)) return error("the file ends inside " + what);
  return integer_in(token, out, what, low, high);
}

std::optional<Diagnostic> TextCursor::expect(std::string_view word) {
  std::string_view token;
  if (!next(token)) return error("the file ends before '" + std::string(word) + "'");
  if (token != word) {
    return error("expected '" + std::string(word) + "', found '" +
                 std::string(token.substr(0, 40)) + "'");
  }
  return std::nullopt;
}

ByteCursor::ByteCursor(std::string path, std::string_view bytes, std::size_t offset,
                       bool big_endian)
    : path_(std::move(path)), bytes_(bytes), pos_(offset), big_endian_(big_endian) {}

Diagnostic ByteCursor::error(const std::string& message) const { return error_at(pos_, message); }

Diagnostic ByteCursor::error_at(std::size_t at, const std::string& message) const {
  return make_error({path_, 0, 0}, "",
                    message + " (binary data, at byte " + std::to_string(at) + ")");
}

std::optional<Diagnostic> ByteCursor::take(std::size_t size, const char* what, std::uint64_t& raw) {
  last_ = pos_;
  if (remaining() < size) return error(std::string("the file ends inside ") + what);
  unsigned char b[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  std::memcpy(b, bytes_.data() + pos_, size);
  pos_ += size;
  const bool swap = big_endian_ != (std::endian::native == std::endian::big);
  if (swap) std::reverse(b, b + size);
  raw = 0;
  // The value's bytes in native order, widened: little-endian hosts keep the low bytes first.
  if constexpr (std::endian::native == std::endian::little) {
    for (std::size_t k = size; k-- > 0;) raw = (raw << 8U) | b[k];
  } else {
    for (std::size_t k = 0; k < size; ++k) raw = (raw << 8U) | b[k];
  }
  return std::nullopt;
}

std::optional<Diagnostic> ByteCursor::unsigned_int(std::uint64_t& out, std::size_t size,
                                                   const char* what) {
  return take(size, what, out);
}

std::optional<Diagnostic> ByteCursor::signed_int(std::int64_t& out, std::size_t size,
                                                 const char* what) {
  std::uint64_t raw = 0;
  if (auto bad = take(size, what, raw)) return bad;
  if (size < 8 && (raw >> (size * 8 - 1)) != 0U) raw |= ~std::uint64_t{0} << (size * 8);
  out = static_cast<std::int64_t>(raw);
  return std::nullopt;
}

std::optional<Diagnostic> ByteCursor::coordinate(double& out, std::size_t size, const char* what) {
  const std::size_t at = pos_;
  std::uint64_t raw = 0;
  if (auto bad = take(size, what, raw)) return bad;
  if (size == 4) {
    out = static_cast<double>(std::bit_cast<float>(static_cast<std::uint32_t>(raw)));
  } else {
    out = std::bit_cast<double>(raw);
  }
  if (!std::isfinite(out)) return error_at(at, std::string(what) + " is not finite");
  if (std::abs(out) > kMaxCoordinate) {
    return error_at(at, std::string(what) + " exceeds 1e15 in magnitude");
  }
  return std::nullopt;
}

namespace {

int base64_value(char c) {
  if (c >= 'A' && c <= 'Z') return c - 'A';
  if (c >= 'a' && c <= 'z') return c - 'a' + 26;
  if (c >= '0' && c <= '9') return c - '0' + 52;
  if (c == '+') return 62;
  if (c == '/') return 63;
  return -1;
}

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

}  // namespace

std::optional<std::size_t> decode_base64(std::string_view text, std::size_t& pos, std::size_t want,
                                         std::vector<std::uint8_t>& out) {
  while (out.size() < want) {
    std::array<int, 4> group{};
    std::size_t filled = 0;
    std::size_t padding = 0;
    while (filled < 4) {
      while (pos < text.size() && is_blank(text[pos])) ++pos;
      if (pos >= text.size()) break;
      const char c = text[pos];
      if (c == '=' && filled >= 2) {
        ++padding;
        group[filled++] = 0;
      } else {
        const int v = base64_value(c);
        if (v < 0 || padding > 0) return pos;
        group[filled++] = v;
      }
      ++pos;
    }
    if (filled == 0) return std::nullopt;
    if (filled < 4) return pos;
    const auto bits = (static_cast<std::uint32_t>(group[0]) << 18U) |
                      (static_cast<std::uint32_t>(group[1]) << 12U) |
                      (static_cast<std::uint32_t>(group[2]) << 6U) |
                      static_cast<std::uint32_t>(group[3]);
    out.push_back(static_cast<std::uint8_t>(bits >> 16U));
    if (padding < 2) out.push_back(static_cast<std::uint8_t>((bits >> 8U) & 0xffU));
    if (padding < 1) out.push_back(static_cast<std::uint8_t>(bits & 0xffU));
  }
  return std::nullopt;
}

FieldInput::FieldInput(const std::string& path, std::string_view text)
    : text_(path, text, false), bin_(path, text, 0, false) {}

void FieldInput::set_binary(bool big_endian, std::size_t size_t_bytes) {
  binary_ = true;
  size_t_bytes_ = size_t_bytes;
  bin_ = ByteCursor(text_.path(), text_.text(), 0, big_endian);
}

void FieldInput::enter_data() {
  if (!binary_) return;
  text_.skip_line();
  bin_.seek(text_.offset());
}

void FieldInput::leave_data() {
  if (binary_) text_.seek(bin_.offset());
}

std::size_t FieldInput::remaining() const {
  return binary_ ? bin_.remaining() : text_.text().size() - text_.offset();
}

Diagnostic FieldInput::error(const std::string& message) const {
  return binary_ ? bin_.error(message) : text_.error(message);
}

std::size_t FieldInput::mark() const { return binary_ ? bin_.last() : text_.last_token(); }

Diagnostic FieldInput::error_at_mark(std::size_t mark, const std::string& message) const {
  return binary_ ? bin_.error_at(mark, message)
                 : text_.error_at(text_.text().substr(mark, 0), message);
}

std::optional<Diagnostic> FieldInput::integer(std::int64_t& out, const char* what,
                                              std::size_t width, std::int64_t low,
                                              std::int64_t high) {
  if (!binary_) return text_.integer(out, what, low, high);
  const std::size_t at = bin_.offset();
  if (auto bad = bin_.signed_int(out, width, what)) return bad;
  if (out < low || out > high) {
    return bin_.error_at(at, std::string(what) + " " + std::to_string(out) + " is outside [" +
                                 std::to_string(low) + ", " + std::to_string(high) + "]");
  }
  return std::nullopt;
}

std::optional<Diagnostic> FieldInput::coordinate(double& out, std::size_t width) {
  return binary_ ? bin_.coordinate(out, width, "coordinate") : text_.coordinate(out, "coordinate");
}

int bad_corner(const Tet& tet, std::size_t vertices) {
  for (int k = 0; k < 4; ++k) {
    const std::int32_t i = tet[static_cast<std::size_t>(k)];
    if (i < 0 || static_cast<std::size_t>(i) >= vertices) return k;
  }
  return -1;
}

}  // namespace softplan::detail
