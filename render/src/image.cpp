// PNG encoding and decoding with libpng's simplified error handling through setjmp.

#include "softplan/render/image.hpp"

#include <png.h>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "base/output_file.hpp"
#include "file_bytes.hpp"

namespace softplan::render {
namespace {

Diagnostic png_error_at(const std::string& where, std::string message) {
  return make_error(SourceLocation{where, 0, 0}, "", std::move(message));
}

struct ErrorState {
  std::jmp_buf jump;
  char message[256] = {0};
};

void on_png_error(png_structp png, png_const_charp message) {
  auto* state = static_cast<ErrorState*>(png_get_error_ptr(png));
  std::snprintf(state->message, sizeof state->message, "%s", message);
  std::longjmp(state->jump, 1);
}
void on_png_warning(png_structp /*png*/, png_const_charp /*message*/) {}

void append_bytes(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::vector<std::uint8_t>*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + length);
}
void no_flush(png_structp /*png*/) {}

struct ReadCursor {
  std::span<const std::uint8_t> bytes;
  std::size_t offset = 0;
};
void read_bytes(png_structp png, png_bytep data, png_size_t length) {
  auto* cursor = static_cast<ReadCursor*>(png_get_io_ptr(png));
  if (cursor->bytes.size() - cursor->offset < length) png_error(png, "truncated PNG data");
  std::memcpy(data, cursor->bytes.data() + cursor->offset, length);
  cursor->offset += length;
}

// The libpng calls of encode and decode live in functions without C++ objects whose destructors
// a longjmp would skip; the vectors they touch are owned by the callers.
bool encode_rows(const Image& image, std::vector<png_bytep>& rows, std::vector<std::uint8_t>& out,
                 ErrorState& state) {
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, &state, on_png_error, on_png_warning);
  if (png == nullptr) return false;
  png_infop info = png_create_info_struct(png);
  if (info == nullptr || setjmp(state.jump) != 0) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, &out, append_bytes, no_flush);
  // Level 1 + SUB: 3.1 ms instead of 15.7 ms for a 640×480 frame at 47 KB instead of 32 KB.
  png_set_compression_level(png, 1);
  png_set_filter(png, 0, PNG_FILTER_SUB);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width),
               static_cast<png_uint_32>(image.height), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  // The input rows are RGBA: drop the fourth byte while writing RGB.
  png_set_filler(png, 0, PNG_FILLER_AFTER);
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

bool decode_rows(ReadCursor& cursor, Image& image, std::vector<png_bytep>& rows,
                 ErrorState& state) {
  png_structp png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, &state, on_png_error, on_png_warning);
  if (png == nullptr) return false;
  png_infop info = png_create_info_struct(png);
  if (info == nullptr || setjmp(state.jump) != 0) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  png_set_read_fn(png, &cursor, read_bytes);
  png_read_info(png, info);
  const png_uint_32 width = png_get_image_width(png, info);
  const png_uint_32 height = png_get_image_height(png, info);
  if (width == 0 || height == 0 || width > 16384 || height > 16384) {
    png_error(png, "image size out of range");
  }
  png_set_expand(png);
  png_set_strip_16(png);
  png_set_gray_to_rgb(png);
  png_set_filler(png, 0xFF, PNG_FILLER_AFTER);
  png_read_update_info(png, info);
  if (png_get_rowbytes(png, info) != static_cast<png_size_t>(width) * 4) {
    png_error(png, "unsupported PNG layout");
  }
  image.width = static_cast<int>(width);
  image.height = static_cast<int>(height);
  image.rgba.assign(static_cast<std::size_t>(width) * height * 4, 0);
  rows.resize(height);
  for (png_uint_32 y = 0; y < height; ++y) rows[y] = image.rgba.data() + std::size_t{y} * width * 4;
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

}  // namespace

Result<std::vector<std::uint8_t>> encode_png(const Image& image) {
  if (image.width < 1 || image.height < 1 ||
      image.rgba.size() != static_cast<std::size_t>(image.width) * image.height * 4) {
    return png_error_at("<png>", "image is empty or its pixel buffer does not match its size");
  }
  std::vector<png_bytep> rows(static_cast<std::size_t>(image.height));
  // libpng takes non-const row pointers but only reads them when writing.
  auto* base = const_cast<std::uint8_t*>(image.rgba.data());
  for (int y = 0; y < image.height; ++y)
    rows[y] = base + static_cast<std::size_t>(y) * image.width * 4;
  std::vector<std::uint8_t> out;
  out.reserve(rows.size() * static_cast<std::size_t>(image.width));
  ErrorState state;
  if (!encode_rows(image, rows, out, state)) {
    return png_error_at("<png>", std::string("libpng could not encode: ") + state.message);
  }
  return out;
}

Result<std::size_t> write_png(const std::string& path, const Image& image) {
  Result<std::vector<std::uint8_t>> png = encode_png(image);
  if (!png.ok()) return Result<std::size_t>::failure(png.diagnostics());
  // Through PATH.partial and a rename: a link planted at the frame's name is replaced, its target
  // never written, and a killed run never leaves a torn PNG under the final name. Not synced: a
  // frame is made again by `softplan render`, and a sync per frame cost 40 % of a run's time.
  std::string error;
  const std::string_view bytes(reinterpret_cast<const char*>(png->data()), png->size());
  if (!write_file_atomically(path, bytes, error, Durability::kProcess))
    return png_error_at(path, error);
  return png->size();
}

Result<Image> decode_png(std::span<const std::uint8_t> png) {
  if (png.size() < 8 || png_sig_cmp(png.data(), 0, 8) != 0) {
    return png_error_at("<png>", "not a PNG (bad signature)");
  }
  ReadCursor cursor{png, 0};
  Image image;
  std::vector<png_bytep> rows;
  ErrorState state;
  if (!decode_rows(cursor, image, rows, state)) {
    return png_error_at("<png>", std::string("libpng could not decode: ") + state.message);
  }
  return image;
}

Result<Image> read_png(const std::string& path) {
  const std::optional<std::vector<std::uint8_t>> bytes = detail::read_file_bytes(path);
  if (!bytes) return png_error_at(path, "cannot open for reading");
  Result<Image> image = decode_png(*bytes);
  if (!image.ok()) {
    for (Diagnostic& d : image.diagnostics()) d.where.file = path;
  }
  return image;
}

}  // namespace softplan::render
