// `softplan view RUN_DIR` end to end, in Debian's headless Chromium (installed by
// scripts/install-deps.sh; a missing browser is a failure): the page loads from file:// with no
// script error, the slider's time moves the body, and a screenshot matches the OSMesa frame of
// the same time in silhouette.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "reliability/cli_runner.hpp"
#include "softplan/render/image.hpp"
#include "support/cli.hpp"

namespace softplan {
namespace {

namespace fs = std::filesystem;
using reliability::fresh_out_dir;
using reliability::run_cli;
using reliability::shell_quote;

// Headless Chromium on the page with `fragment`: --dump-dom when `screenshot` is empty.
std::string chromium(const fs::path& page, const std::string& fragment, const fs::path& profile,
                     const fs::path& screenshot = {}) {
  std::string command =
      "timeout 120 chromium --headless --no-sandbox --use-angle=swiftshader "
      "--enable-unsafe-swiftshader --hide-scrollbars --window-size=320,240 "
      "--virtual-time-budget=5000 --user-data-dir=" +
      shell_quote(profile.string());
  command +=
      screenshot.empty() ? " --dump-dom" : " --screenshot=" + shell_quote(screenshot.string());
  return test_support::run_shell(command + " " +
                                 shell_quote("file://" + page.string() + "#" + fragment) +
                                 " 2>/dev/null")
      .output;
}

// Pixels that are not the background: the obstacles and the body.
std::vector<bool> solid_mask(const render::Image& image) {
  std::vector<bool> mask(static_cast<std::size_t>(image.width) * image.height);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const render::Rgba8 p = image.at(x, y);
      const int d = std::abs(p.r - 245) + std::abs(p.g - 245) + std::abs(p.b - 247);
      mask[static_cast<std::size_t>(y) * image.width + x] = d > 60;
    }
  return mask;
}

class ViewCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fresh_out_dir("view");
    run_ = dir_ / "run";
    const auto run = run_cli(
        "run " + shell_quote(reliability::source_path("scenes/plate_hole_fits.yaml")) + " --out " +
        shell_quote(run_.string()) + " --frames --fps 10 --width 320 --height 240");
    ASSERT_EQ(run.exit_code, 0) << run.output;
    const auto view = run_cli("view " + shell_quote(run_.string()) + " --width 320 --height 240");
    ASSERT_EQ(view.exit_code, 0) << view.output;
  }
  static inline fs::path dir_;
  static inline fs::path run_;
};

TEST_F(ViewCommand, WritesAPageAndAGlbBesideIt) {
  for (const char* file :
       {"index.html", "run.glb", "run_glb.js", "three.min.js", "GLTFLoader.js", "OrbitControls.js"})
    EXPECT_TRUE(fs::exists(run_ / "view" / file)) << file;
  std::ifstream glb(run_ / "view" / "run.glb", std::ios::binary);
  char magic[4] = {};
  glb.read(magic, 4);
  EXPECT_EQ(std::string(magic, 4), "glTF");
  EXPECT_LT(fs::file_size(run_ / "view" / "run.glb"), 10U * 1000 * 1000);
  const auto missing = run_cli("view " + shell_quote((dir_ / "nowhere").string()));
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
}

TEST_F(ViewCommand, LoadsInHeadlessChromiumWithoutErrors) {
  const std::string dom = chromium(run_ / "view" / "index.html", "bare", dir_ / "profile");
  EXPECT_NE(dom.find("data-state=\"ready\""), std::string::npos) << dom.substr(0, 2000);
  EXPECT_NE(dom.find("data-errors=\"0\""), std::string::npos) << dom.substr(0, 2000);
  EXPECT_NE(dom.find("data-frames=\"46\""), std::string::npos) << "4.5 s at 10 frames/s";
}

TEST_F(ViewCommand, TheTimeMovesTheBodyAndTheSilhouetteMatchesTheFrame) {
  const fs::path page = run_ / "view" / "index.html";
  const std::string hide = "&hide=roadmap,path,bounds";
  chromium(page, "bare&t=0" + hide, dir_ / "profile", dir_ / "t0.png");
  chromium(page, "bare&t=4" + hide, dir_ / "profile", dir_ / "t4.png");
  chromium(page, "bare&t=2" + hide, dir_ / "profile", dir_ / "t2.png");
  Result<render::Image> t0 = render::read_png((dir_ / "t0.png").string());
  Result<render::Image> t4 = render::read_png((dir_ / "t4.png").string());
  Result<render::Image> t2 = render::read_png((dir_ / "t2.png").string());
  ASSERT_TRUE(t0.ok() && t4.ok() && t2.ok()) << "chromium wrote no screenshot";
  int moved = 0;
  for (std::size_t i = 0; i < t0->rgba.size(); i += 4)
    moved += std::abs(t0->rgba[i] - t4->rgba[i]) + std::abs(t0->rgba[i + 2] - t4->rgba[i + 2]) > 40;
  EXPECT_GT(moved, 100) << "the body is elsewhere at t = 4 s";
  // The same time drawn by OSMesa without grid, bounds or annotations.
  const auto plain = run_cli("render " + shell_quote(run_.string()) +
                             " --width 320 --height 240 --no-grid --no-bounds --no-hud --out " +
                             shell_quote((dir_ / "plain").string()));
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  Result<render::Image> frame = render::read_png((dir_ / "plain" / "frame_00020.png").string());
  ASSERT_TRUE(frame.ok());
  ASSERT_EQ(frame->width, t2->width);
  ASSERT_EQ(frame->height, t2->height);
  const std::vector<bool> a = solid_mask(frame.value());
  const std::vector<bool> b = solid_mask(t2.value());
  int both = 0;
  int either = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    both += a[i] && b[i];
    either += a[i] || b[i];
  }
  ASSERT_GT(either, 1000);
  EXPECT_GT(static_cast<double>(both) / either, 0.85) << "intersection over union of silhouettes";
}

}  // namespace
}  // namespace softplan
