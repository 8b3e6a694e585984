#pragma once
// Image: an 8-bit RGBA picture in memory, rows top to bottom, and its PNG encoding with libpng.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "softplan/base/result.hpp"

namespace softplan::render {

struct Rgba8 {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;
  std::uint8_t a = 255;
};

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // height rows of width × 4 bytes, top row first

  [[nodiscard]] Rgba8 at(int x, int y) const {
    const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 4;
    return {rgba[i], rgba[i + 1], rgba[i + 2], rgba[i + 3]};
  }
};

// PNG of the image as RGB (alpha dropped), zlib level 1 with the SUB filter: 4–5× faster than
// libpng's defaults for about 1.5× the size (docs/rendering.md).
Result<std::vector<std::uint8_t>> encode_png(const Image& image);
// Writes encode_png(image) to `path` (error located at the path if it cannot be written).
Result<std::size_t> write_png(const std::string& path, const Image& image);

// Decodes any 8-bit PNG (grey, RGB, RGBA, palette) into RGBA.
Result<Image> decode_png(std::span<const std::uint8_t> png);
Result<Image> read_png(const std::string& path);

}  // namespace softplan::render
