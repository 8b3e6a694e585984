#include "geometry/glb_check.hpp"

#include <array>
#include <filesystem>
#include <fstream>
#include <system_error>

namespace softplan::detail {
namespace {

constexpr std::uint32_t kJsonChunk = 0x4E4F534AU;  // "JSON"
constexpr std::uint32_t kBinChunk = 0x004E4942U;   // "BIN\0"
constexpr std::uint64_t kHeaderBytes = 12;
constexpr std::uint64_t kChunkHeaderBytes = 8;

std::uint32_t little_u32(const std::array<unsigned char, 12>& bytes, std::size_t at) {
  return static_cast<std::uint32_t>(bytes[at]) | (static_cast<std::uint32_t>(bytes[at + 1]) << 8U) |
         (static_cast<std::uint32_t>(bytes[at + 2]) << 16U) |
         (static_cast<std::uint32_t>(bytes[at + 3]) << 24U);
}

bool read_at(std::ifstream& in, std::uint64_t offset, std::array<unsigned char, 12>& bytes,
             std::size_t n) {
  in.seekg(static_cast<std::streamoff>(offset));
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(n));
  return static_cast<std::size_t>(in.gcount()) == n;
}

std::string chunk_name(std::uint32_t type) {
  if (type == kJsonChunk) return "JSON";
  if (type == kBinChunk) return "BIN";
  return "of an unknown type";
}

}  // namespace

Result<GlbLayout> read_glb_layout(const std::string& path) {
  const SourceLocation where{path, 0, 0};
  std::error_code ec;
  const std::uint64_t size = std::filesystem::file_size(path, ec);
  std::ifstream in(path, std::ios::binary);
  if (ec || !in) return make_error(where, "", "cannot open mesh file (missing or unreadable)");
  std::array<unsigned char, 12> header{};
  if (size < kHeaderBytes || !read_at(in, 0, header, kHeaderBytes)) {
    return make_error(where, "",
                      "GLB file is " + std::to_string(size) + " bytes; its header alone is 12");
  }
  if (little_u32(header, 0) != 0x46546C67U) {
    return make_error(where, "", "not a GLB file: it does not start with 'glTF'");
  }
  if (little_u32(header, 4) != 2) {
    return make_error(
        where, "",
        "GLB version " + std::to_string(little_u32(header, 4)) + " (only binary glTF 2.0 is read)");
  }
  const std::uint64_t length = little_u32(header, 8);
  if (length > size) {
    return make_error(where, "",
                      "GLB header claims " + std::to_string(length) + " bytes; the file is " +
                          std::to_string(size) + " bytes");
  }
  GlbLayout layout;
  bool have_json = false;
  std::uint64_t offset = kHeaderBytes;
  for (int index = 0; offset < length; ++index) {
    if (length - offset < kChunkHeaderBytes || !read_at(in, offset, header, kChunkHeaderBytes)) {
      return make_error(where, "",
                        "GLB chunk " + std::to_string(index) + " header at byte " +
                            std::to_string(offset) + " runs past the " + std::to_string(length) +
                            " bytes the GLB header claims");
    }
    const std::uint64_t chunk = little_u32(header, 0);
    const std::uint32_t type = little_u32(header, 4);
    const std::uint64_t data = offset + kChunkHeaderBytes;
    if (chunk > length - data) {
      return make_error(where, "",
                        "GLB chunk " + std::to_string(index) + " (" + chunk_name(type) +
                            ") claims " + std::to_string(chunk) + " bytes from byte " +
                            std::to_string(data) + "; the file holds " +
                            std::to_string(length - data) + " more (it is " + std::to_string(size) +
                            " bytes)");
    }
    if (index == 0 && type != kJsonChunk) {
      return make_error(where, "", "GLB chunk 0 is " + chunk_name(type) + ", not JSON");
    }
    if (index == 0) layout.json = {data, chunk};
    have_json = have_json || index == 0;
    if (type == kBinChunk && !layout.bin) layout.bin = ByteRange{data, chunk};
    offset = data + chunk;
  }
  if (!have_json) return make_error(where, "", "GLB file has no JSON chunk");
  return layout;
}

}  // namespace softplan::detail
