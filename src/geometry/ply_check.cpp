#include "geometry/ply_check.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace softplan::detail {
namespace {

// A header is a few hundred bytes; one that has not ended by here is not a PLY header.
constexpr std::size_t kMaxHeaderBytes = 1 << 16;
constexpr double kMaxCoordinate = 1e15;  // as in mesh_text_check.cpp
constexpr std::uint64_t kMaxCount = std::numeric_limits<std::int32_t>::max();

enum class Encoding { kAscii, kBinaryLittle, kBinaryBig };

struct ScalarType {
  std::string_view name;
  std::uint8_t bytes;
  bool integer;
  bool is_signed;
};

// The PLY 1.0 types under both their names (Bourke's and the sized ones most writers use now).
constexpr std::array<ScalarType, 16> kTypes{{
    {"char", 1, true, true},
    {"int8", 1, true, true},
    {"uchar", 1, true, false},
    {"uint8", 1, true, false},
    {"short", 2, true, true},
    {"int16", 2, true, true},
    {"ushort", 2, true, false},
    {"uint16", 2, true, false},
    {"int", 4, true, true},
    {"int32", 4, true, true},
    {"uint", 4, true, false},
    {"uint32", 4, true, false},
    {"float", 4, false, true},
    {"float32", 4, false, true},
    {"double", 8, false, true},
    {"float64", 8, false, true},
}};

const ScalarType* find_type(std::string_view name) {
  for (const ScalarType& t : kTypes) {
    if (t.name == name) return &t;
  }
  return nullptr;
}

struct Property {
  std::string name;
  const ScalarType* type = nullptr;        // the item type of a list
  const ScalarType* count_type = nullptr;  // non-null for a list
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
};

struct Header {
  Encoding encoding = Encoding::kAscii;
  std::vector<Element> elements;
  std::size_t body_offset = 0;  // bytes
};

std::vector<std::string_view> words(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

class HeaderParser {
 public:
  HeaderParser(const std::string& path, std::string_view text) : path_(path), text_(text) {}

  std::optional<Diagnostic> parse(Header& header) {
    std::size_t pos = 0;
    bool have_format = false;
    while (pos < text_.size()) {
      const std::size_t end = text_.find('\n', pos);
      if (end == std::string_view::npos) break;
      std::string_view line = text_.substr(pos, end - pos);
      pos = end + 1;
      ++line_;
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      if (auto bad = check_bytes(line)) return bad;
      const std::vector<std::string_view> w = words(line);
      if (line_ == 1) {
        if (w.size() != 1 || w[0] != "ply") return error(1, "a PLY file starts with a line 'ply'");
        continue;
      }
      if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
      if (w[0] == "end_header") {
        if (!have_format) return error(1, "PLY header has no format line");
        if (!header.elements.empty() && header.elements.back().properties.empty()) {
          return error(1, "PLY element '" + header.elements.back().name + "' has no properties");
        }
        header.body_offset = pos;
        return std::nullopt;
      }
      std::optional<Diagnostic> bad;
      if (w[0] == "format") {
        bad = have_format ? error(1, "PLY header has a second format line")
                          : read_format(line, w, header);
        have_format = true;
      } else if (w[0] == "element") {
        bad = read_element(line, w, header);
      } else if (w[0] == "property") {
        bad = read_property(line, w, header);
      } else {
        bad = error(1, "unexpected PLY header line '" + std::string(w[0]) + "...'");
      }
      if (bad) return bad;
    }
    if (line_ == 0) return error(0, "a PLY file starts with a line 'ply'");
    return error(0, "PLY header has no end_header line in its first " +
                        std::to_string(kMaxHeaderBytes / 1024) + " KiB");
  }

 private:
  [[nodiscard]] Diagnostic error(int column, const std::string& message) const {
    return make_error({path_, line_, column}, "", message);
  }
  static int column_of(std::string_view line, std::string_view word) {
    return static_cast<int>(word.data() - line.data()) + 1;
  }

  // A stray control byte is what sent Assimp's reader into its endless loop.
  [[nodiscard]] std::optional<Diagnostic> check_bytes(std::string_view line) const {
    for (std::size_t i = 0; i < line.size(); ++i) {
      const auto c = static_cast<unsigned char>(line[i]);
      if (c == '\t' || (c >= 0x20 && c < 0x7f)) continue;
      static constexpr std::string_view kHex = "0123456789abcdef";
      const std::string byte{'0', 'x', kHex[c >> 4U], kHex[c & 15U]};
      return error(static_cast<int>(i) + 1,
                   "PLY header holds the byte " + byte + ", which is not text");
    }
    return std::nullopt;
  }

  std::optional<Diagnostic> read_format(std::string_view line,
                                        const std::vector<std::string_view>& w, Header& header) {
    if (w.size() != 3) return error(1, "a PLY format line is 'format ENCODING 1.0'");
    if (w[1] == "ascii") {
      header.encoding = Encoding::kAscii;
    } else if (w[1] == "binary_little_endian") {
      header.encoding = Encoding::kBinaryLittle;
    } else if (w[1] == "binary_big_endian") {
      header.encoding = Encoding::kBinaryBig;
    } else {
      return error(column_of(line, w[1]),
                   "unknown PLY encoding '" + std::string(w[1]) +
                       "' (ascii, binary_little_endian or binary_big_endian)");
    }
    if (w[2] != "1.0") {
      return error(column_of(line, w[2]),
                   "PLY version '" + std::string(w[2]) + "' (only 1.0 exists)");
    }
    return std::nullopt;
  }

  std::optional<Diagnostic> read_element(std::string_view line,
                                         const std::vector<std::string_view>& w, Header& header) {
    if (w.size() != 3) return error(1, "a PLY element line is 'element NAME COUNT'");
    std::uint64_t count = 0;
    const auto [end, problem] = std::from_chars(w[2].data(), w[2].data() + w[2].size(), count);
    if (problem != std::errc() || end != w[2].data() + w[2].size() || count > kMaxCount) {
      return error(column_of(line, w[2]),
                   "bad element count '" + std::string(w[2]) + "' (a whole number up to 2^31 - 1)");
    }
    // Assimp sizes its arrays from the first vertex and face element and writes every later
    // one's rows into them; it reads tristrips' indices unchecked. One of each, no strips. An
    // element without properties costs the file no bytes but Assimp one loop pass per row.
    for (const Element& e : header.elements) {
      if (e.name == w[1] && (e.name == "vertex" || e.name == "face")) {
        return error(column_of(line, w[1]), "a second PLY element '" + e.name + "'");
      }
    }
    if (w[1] == "tristrips") {
      return error(column_of(line, w[1]), "PLY triangle strips are not supported (use faces)");
    }
    if (!header.elements.empty() && header.elements.back().properties.empty()) {
      return error(1, "PLY element '" + header.elements.back().name + "' has no properties");
    }
    header.elements.push_back({std::string(w[1]), count, {}});
    return std::nullopt;
  }

  std::optional<Diagnostic> read_property(std::string_view line,
                                          const std::vector<std::string_view>& w, Header& header) {
    if (header.elements.empty()) return error(1, "a PLY property line before any element line");
    const bool list = w.size() == 5 && w[1] == "list";
    if (!list && w.size() != 3) {
      return error(1,
                   "a PLY property line is 'property TYPE NAME' or "
                   "'property list COUNT_TYPE ITEM_TYPE NAME'");
    }
    Property property;
    property.name = std::string(w.back());
    property.type = find_type(w[list ? 3 : 1]);
    if (property.type == nullptr) {
      return error(column_of(line, w[list ? 3 : 1]),
                   "unknown PLY type '" + std::string(w[list ? 3 : 1]) + "'");
    }
    if (list) {
      property.count_type = find_type(w[2]);
      if (property.count_type == nullptr || !property.count_type->integer) {
        return error(column_of(line, w[2]),
                     "a PLY list count needs an integer type, not '" + std::string(w[2]) + "'");
      }
    }
    header.elements.back().properties.push_back(std::move(property));
    return std::nullopt;
  }

  const std::string& path_;
  std::string_view text_;
  int line_ = 0;
};

std::optional<Diagnostic> check_vertex_layout(const std::string& path, const Header& header) {
  for (const Element& e : header.elements) {
    if (e.name != "vertex") continue;
    for (const char* axis : {"x", "y", "z"}) {
      bool found = false;
      for (const Property& p : e.properties) {
        found = found || (p.count_type == nullptr && p.name == axis);
      }
      if (!found) {
        return make_error({path, 0, 0}, "",
                          std::string("PLY vertex element has no property ") + axis);
      }
    }
  }
  return std::nullopt;
}

// Buffered reads of the binary body; `offset` is the file offset of the next byte.
class ByteReader {
 public:
  ByteReader(std::ifstream& in, std::size_t offset) : in_(in), offset_(offset) {}
  bool read(std::uint8_t* out, std::size_t n) {
    for (std::size_t k = 0; k < n; ++k) {
      if (next_ == size_ && !refill()) return false;
      out[k] = buffer_[next_++];
    }
    offset_ += n;
    return true;
  }
  [[nodiscard]] std::size_t offset() const { return offset_; }

 private:
  bool refill() {
    in_.read(reinterpret_cast<char*>(buffer_.data()), static_cast<std::streamsize>(buffer_.size()));
    size_ = static_cast<std::size_t>(in_.gcount());
    next_ = 0;
    return size_ > 0;
  }
  std::ifstream& in_;
  std::array<std::uint8_t, 1 << 16> buffer_{};
  std::size_t size_ = 0;
  std::size_t next_ = 0;
  std::size_t offset_;
};

// One scalar of `type`, in the file's byte order, as a double (exact for every integer type).
double decode(const ScalarType& type, const std::uint8_t* bytes, bool big_endian) {
  std::uint64_t raw = 0;
  for (std::size_t k = 0; k < type.bytes; ++k) {
    const std::size_t from = big_endian ? k : type.bytes - 1 - k;
    raw = (raw << 8U) | bytes[from];
  }
  if (!type.integer) {
    if (type.bytes == 4) {
      float f = 0.0F;
      const auto bits = static_cast<std::uint32_t>(raw);
      std::memcpy(&f, &bits, sizeof f);
      return static_cast<double>(f);
    }
    double d = 0.0;
    std::memcpy(&d, &raw, sizeof d);
    return d;
  }
  if (!type.is_signed) return static_cast<double>(raw);
  // Two's complement (C++20 defines the narrowing conversion modulo 2^N).
  switch (type.bytes) {
    case 1:
      return static_cast<std::int8_t>(static_cast<std::uint8_t>(raw));
    case 2:
      return static_cast<std::int16_t>(static_cast<std::uint16_t>(raw));
    default:
      return static_cast<std::int32_t>(static_cast<std::uint32_t>(raw));
  }
}

// A value as the file holds it: an integer without decimals, anything else with what it has.
std::string value_text(double v) {
  if (v == std::floor(v) && std::abs(v) < 1e18) return std::to_string(static_cast<long long>(v));
  std::array<char, 32> text{};
  const auto [end, problem] = std::to_chars(text.data(), text.data() + text.size(), v);
  return problem == std::errc() ? std::string(text.data(), end) : "?";
}

class BodyChecker {
 public:
  BodyChecker(const std::string& path, const Header& header, ByteReader& reader)
      : path_(path),
        header_(header),
        reader_(reader),
        big_endian_(header.encoding == Encoding::kBinaryBig) {
    for (const Element& e : header.elements) {
      if (e.name == "vertex") vertices_ = e.count;
    }
  }

  std::optional<Diagnostic> check() {
    for (const Element& e : header_.elements) {
      if (e.properties.empty()) continue;
      for (std::uint64_t row = 0; row < e.count; ++row) {
        row_start_ = reader_.offset();
        for (const Property& p : e.properties) {
          if (auto bad = check_property(e, row, p)) return bad;
        }
      }
    }
    return std::nullopt;
  }

 private:
  [[nodiscard]] Diagnostic error(const Element& e, std::uint64_t row,
                                 const std::string& what) const {
    return make_error({path_, 0, 0}, "",
                      "binary PLY element '" + e.name + "' row " + std::to_string(row) + " of " +
                          std::to_string(e.count) + " (from byte " + std::to_string(row_start_) +
                          "): " + what);
  }

  std::optional<double> scalar(const ScalarType& type) {
    std::array<std::uint8_t, 8> bytes{};
    if (!reader_.read(bytes.data(), type.bytes)) return std::nullopt;
    return decode(type, bytes.data(), big_endian_);
  }

  std::optional<Diagnostic> check_property(const Element& e, std::uint64_t row, const Property& p) {
    const bool is_vertex = e.name == "vertex";
    if (p.count_type == nullptr) {
      const std::optional<double> value = scalar(*p.type);
      if (!value) return error(e, row, "the file ends inside this row");
      const bool coordinate = is_vertex && (p.name == "x" || p.name == "y" || p.name == "z");
      if (coordinate && !(std::abs(*value) <= kMaxCoordinate)) {
        return error(e, row, "coordinate " + p.name + " is not finite or exceeds 1e15");
      }
      return std::nullopt;
    }
    const std::optional<double> count = scalar(*p.count_type);
    if (!count) return error(e, row, "the file ends inside this row");
    if (*count < 0) return error(e, row, "list '" + p.name + "' has a negative size");
    const bool indices =
        e.name == "face" && (p.name == "vertex_indices" || p.name == "vertex_index");
    if (indices && *count < 3) {
      return error(e, row, "face has " + value_text(*count) + " vertices; a face needs at least 3");
    }
    const auto items = static_cast<std::uint64_t>(*count);
    for (std::uint64_t k = 0; k < items; ++k) {
      const std::optional<double> item = scalar(*p.type);
      if (!item) return error(e, row, "the file ends inside this row");
      // Assimp reads an index as unsigned: -1 wraps, 3.5 truncates, past the end reads wild.
      if (indices &&
          (*item < 0 || *item != std::floor(*item) || *item >= static_cast<double>(vertices_))) {
        return error(e, row,
                     "face uses vertex " + value_text(*item) + " of a file with " +
                         std::to_string(vertices_));
      }
    }
    return std::nullopt;
  }

  const std::string& path_;
  const Header& header_;
  ByteReader& reader_;
  bool big_endian_;
  std::uint64_t vertices_ = 0;
  std::size_t row_start_ = 0;
};

}  // namespace

std::optional<Diagnostic> check_ply(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return make_error({path, 0, 0}, "", "cannot open mesh file");
  std::string head(kMaxHeaderBytes, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  Header header;
  if (auto bad = HeaderParser(path, head).parse(header)) return bad;
  if (auto bad = check_vertex_layout(path, header)) return bad;
  if (header.encoding == Encoding::kAscii) return std::nullopt;
  in.clear();
  in.seekg(static_cast<std::streamoff>(header.body_offset));
  ByteReader reader(in, header.body_offset);
  return BodyChecker(path, header, reader).check();
}

}  // namespace softplan::detail
