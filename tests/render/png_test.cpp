#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "render/gl_test_support.hpp"
#include "softplan/render/image.hpp"
#include "softplan/render/renderer.hpp"

namespace softplan::render {
namespace {

Image gradient(int w, int h) {
  Image image{w, h, std::vector<std::uint8_t>(static_cast<std::size_t>(w) * h * 4)};
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = &image.rgba[(static_cast<std::size_t>(y) * w + x) * 4];
      p[0] = static_cast<std::uint8_t>(x * 255 / std::max(w - 1, 1));
      p[1] = static_cast<std::uint8_t>(y * 255 / std::max(h - 1, 1));
      p[2] = static_cast<std::uint8_t>((x * 7 + y * 13) & 0xFF);
      p[3] = 255;
    }
  }
  return image;
}

std::filesystem::path temp_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("softplan_render_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(Png, EncodeDecodeRoundTripIsLossless) {
  const Image image = gradient(37, 21);  // odd sizes: no row-alignment luck
  Result<std::vector<std::uint8_t>> png = encode_png(image);
  ASSERT_TRUE(png.ok());
  Result<Image> back = decode_png(png.value());
  ASSERT_TRUE(back.ok()) << back.diagnostics().front().to_string();
  EXPECT_EQ(back->width, 37);
  EXPECT_EQ(back->height, 21);
  EXPECT_EQ(back->rgba, image.rgba);
}

TEST(Png, BadInputIsAnErrorNotACrash) {
  EXPECT_FALSE(encode_png(Image{}).ok());
  EXPECT_FALSE(encode_png(Image{4, 4, std::vector<std::uint8_t>(10)}).ok());
  const std::vector<std::uint8_t> junk{1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  EXPECT_FALSE(decode_png(junk).ok());
  Result<std::vector<std::uint8_t>> png = encode_png(gradient(8, 8));
  ASSERT_TRUE(png.ok());
  std::vector<std::uint8_t> truncated(png->begin(), png->begin() + png->size() / 2);
  Result<Image> broken = decode_png(truncated);
  ASSERT_FALSE(broken.ok());
  EXPECT_NE(broken.diagnostics().front().message.find("libpng"), std::string::npos);
  const Result<Image> missing = read_png("/nonexistent/frame.png");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.diagnostics().front().where.file, "/nonexistent/frame.png");
  EXPECT_FALSE(write_png("/nonexistent/dir/frame.png", gradient(4, 4)).ok());
}

TEST(Png, RenderedFramesWrittenToDiskDecodeAtTheRequestedSize) {
  SOFTPLAN_GL_CONTEXT_OR_SKIP(gl, 320, 240);
  Scene scene = testing::empty_scene();
  Result<Renderer> renderer = Renderer::create(*gl, scene, RenderOptions{});
  ASSERT_TRUE(renderer.ok());
  TriMesh mesh = make_icosphere(2, 0.7);
  const Image image = renderer->render(BodyView{mesh.vertices, mesh.faces, {}});
  const auto dir = temp_dir("png");
  const std::string path = (dir / "frame_00000.png").string();
  Result<std::size_t> bytes = write_png(path, image);
  ASSERT_TRUE(bytes.ok());
  EXPECT_EQ(bytes.value(), std::filesystem::file_size(path));
  Result<Image> back = read_png(path);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->width, 320);
  EXPECT_EQ(back->height, 240);
  EXPECT_EQ(back->rgba, image.rgba);  // alpha is 255 everywhere, so RGB storage loses nothing
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace softplan::render
