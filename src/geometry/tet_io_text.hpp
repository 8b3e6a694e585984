#pragma once
// What the tetrahedral mesh readers (tet_io_*.cpp) share: the whole file in memory (the formats mix
// text and binary, and a bounded file is simpler to check than a stream), a token cursor that
// knows its line and column, a byte cursor that knows its offset, and the limits every reader
// keeps. Messages are located at path:line:column for text and by byte offset for binary data.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "softplan/base/result.hpp"
#include "softplan/geometry/tet_mesh.hpp"

namespace softplan::detail {

// A file beyond this is refused before it is read (a 5 M tet binary mesh takes about 300 MB).
inline constexpr std::size_t kMaxTetFileBytes = std::size_t{1} << 30U;
// Counts beyond these are refused with a clear error rather than allocated.
inline constexpr std::int64_t kMaxTets = 5'000'000;
inline constexpr std::int64_t kMaxTetVertices = 5'000'000;

// The bytes of the file at `path`, or a located error (missing, unreadable, too large).
Result<std::string> read_tet_bytes(const std::string& path);

// How many items a reader may reserve for: the claimed `count`, but no more than the `bytes` left
// could hold at `min_item_bytes` each (a header count is the file's claim, not a fact).
std::size_t reserve_bound(std::int64_t count, std::size_t bytes, std::size_t min_item_bytes);

// Whitespace-separated tokens of a text, with their line and column; `#` starts a comment to the
// end of the line when `comments` is set (TetGen), otherwise it is text like any other byte.
class TextCursor {
 public:
  TextCursor(std::string path, std::string_view text, bool comments);

  // The next token; false (and `token` empty) at the end of the text.
  bool next(std::string_view& token);
  // The tokens of the next line that holds any, in `tokens`; false at the end.
  bool next_line(std::vector<std::string_view>& tokens);
  // Past the next line end (binary data follows a keyword's line).
  void skip_line();
  // Where the cursor stands (a byte offset into the text).
  [[nodiscard]] std::size_t offset() const { return pos_; }
  void seek(std::size_t offset);
  [[nodiscard]] std::string_view text() const { return text_; }
  [[nodiscard]] const std::string& path() const { return path_; }

  // Where the last token read starts (a byte offset into the text).
  [[nodiscard]] std::size_t last_token() const { return token_start_; }
  // An error at the last token read (or at the cursor when none was).
  [[nodiscard]] Diagnostic error(const std::string& message) const;
  // The next token as a coordinate (finite, within kMaxCoordinate); `what` names it in messages.
  std::optional<Diagnostic> coordinate(double& out, const std::string& what);
  // The next token as a whole number in [low, high].
  std::optional<Diagnostic> integer(std::int64_t& out, const std::string& what, std::int64_t low,
                                    std::int64_t high);
  // The same checks of a token of the line next_line just read, errors located at it.
  [[nodiscard]] Diagnostic error_at(std::string_view token, const std::string& message) const;
  std::optional<Diagnostic> coordinate_in(std::string_view token, double& out,
                                          const std::string& what) const;
  std::optional<Diagnostic> integer_in(std::string_view token, std::int64_t& out,
                                       const std::string& what, std::int64_t low,
                                       std::int64_t high) const;
  // The next token, which must be `word` (a section keyword).
  std::optional<Diagnostic> expect(std::string_view word);

 private:
  void skip_blank();
  [[nodiscard]] int line_at(std::size_t offset) const;
  std::string path_;
  std::string_view text_;
  bool comments_ = false;
  std::size_t pos_ = 0;
  std::size_t token_start_ = 0;
  int line_ = 1;                // of pos_
  std::size_t line_start_ = 0;  // of pos_'s line
  int token_line_ = 0;          // of the last token
  std::size_t token_line_start_ = 0;
};

// A whole token as a coordinate: nullopt and `value` set, or why not (text_scanner's rules).
std::optional<std::string> coordinate_problem(std::string_view token, double& value);

// Fixed-size binary values from an offset of a byte string, in the file's byte order.
class ByteCursor {
 public:
  ByteCursor(std::string path, std::string_view bytes, std::size_t offset, bool big_endian);

  [[nodiscard]] std::size_t offset() const { return pos_; }
  [[nodiscard]] std::size_t remaining() const { return bytes_.size() - pos_; }
  // Where the last value read starts.
  [[nodiscard]] std::size_t last() const { return last_; }
  void seek(std::size_t offset) { pos_ = offset; }
  // An error naming the byte offset `at` (the cursor's by default).
  [[nodiscard]] Diagnostic error(const std::string& message) const;
  [[nodiscard]] Diagnostic error_at(std::size_t at, const std::string& message) const;

  // An unsigned or signed integer of `size` bytes (1, 2, 4 or 8) at the cursor.
  std::optional<Diagnostic> unsigned_int(std::uint64_t& out, std::size_t size, const char* what);
  std::optional<Diagnostic> signed_int(std::int64_t& out, std::size_t size, const char* what);
  // A float of `size` bytes (4 or 8), checked as a coordinate.
  std::optional<Diagnostic> coordinate(double& out, std::size_t size, const char* what);

 private:
  std::optional<Diagnostic> take(std::size_t size, const char* what, std::uint64_t& raw);
  std::string path_;
  std::string_view bytes_;
  std::size_t pos_ = 0;
  std::size_t last_ = 0;
  bool big_endian_ = false;
};

// Base64 text from `pos` decoded group by group into `out` until it holds at least `want` bytes
// or the text ends; padding may end any 4-character group (VTK writes a block's header and its
// data as separate base64 strings one after the other) and blanks are skipped. `pos` is left past
// the last group read. nullopt, or the offset of the first character that is not base64.
std::optional<std::size_t> decode_base64(std::string_view text, std::size_t& pos, std::size_t want,
                                         std::vector<std::uint8_t>& out);

// The fields of a file that is text or binary after its header (MSH, legacy VTK): text tokens,
// or binary values of the widths the caller gives, in the file's byte order.
class FieldInput {
 public:
  FieldInput(const std::string& path, std::string_view text);

  TextCursor& text() { return text_; }
  [[nodiscard]] bool binary() const { return binary_; }
  void set_binary(bool big_endian, std::size_t size_t_bytes);
  // The width of the format's size_t in binary data (MSH's data size).
  [[nodiscard]] std::size_t size_t_bytes() const { return size_t_bytes_; }

  // Binary data starts on the line after a section keyword; afterwards the text goes on.
  void enter_data();
  void leave_data();
  [[nodiscard]] std::size_t remaining() const;
  [[nodiscard]] Diagnostic error(const std::string& message) const;
  // Where the last field read starts, and an error located there later on.
  [[nodiscard]] std::size_t mark() const;
  [[nodiscard]] Diagnostic error_at_mark(std::size_t mark, const std::string& message) const;

  // A whole number in [low, high]; `width` bytes in binary data.
  std::optional<Diagnostic> integer(std::int64_t& out, const char* what, std::size_t width,
                                    std::int64_t low, std::int64_t high);
  // A coordinate; `width` bytes (4: float, 8: double) in binary data.
  std::optional<Diagnostic> coordinate(double& out, std::size_t width);

 private:
  TextCursor text_;
  ByteCursor bin_;
  bool binary_ = false;
  std::size_t size_t_bytes_ = 8;
};

// A tet's four indices checked against #vertices (already 0-based); the bad index's position or
// -1.
int bad_corner(const Tet& tet, std::size_t vertices);

}  // namespace softplan::detail
