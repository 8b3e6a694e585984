// `softplan render RUN_DIR` end to end: a frame log written here is drawn by the CLI binary.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "render/gl_test_support.hpp"
#include "softplan/render/frame_log.hpp"
#include "softplan/render/frame_recorder.hpp"
#include "softplan/scene/scene_loader.hpp"

namespace softplan::render {
namespace {

namespace fs = std::filesystem;

struct CliRun {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

CliRun run_cli(const std::string& arguments, const std::string& env_prefix = "") {
  const fs::path out = fs::temp_directory_path() / ("softplan_cli_" + std::to_string(::getpid()));
  const std::string command =
      env_prefix + " " + SOFTPLAN_CLI + " " + arguments + " > " + out.string() + " 2>&1";
  const int status = std::system(command.c_str());
  CliRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(out);
  std::stringstream text;
  text << in.rdbuf();
  run.output = text.str();
  fs::remove(out);
  return run;
}

class RenderCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("softplan_render_cli_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const std::string scene_path = std::string(SOFTPLAN_SOURCE_DIR) + "/scenes/detour.yaml";
    Result<Scene> scene = load_scene(scene_path);
    ASSERT_TRUE(scene.ok());
    const TriMesh& body = scene->body.mesh;
    FrameLogHeader header;
    header.scene_path = scene_path;
    header.fps = 10.0;
    header.strain_limit = scene->constraints.max_spring_strain;
    header.node_count = static_cast<std::uint32_t>(body.vertices.size());
    header.faces = body.faces;
    Result<FrameLogWriter> log =
        FrameLogWriter::create((dir_ / kFrameLogFileName).string(), header);
    ASSERT_TRUE(log.ok());
    RoadmapOverlay overlay;
    overlay.milestones = {scene->task->start, {0, 0, 1.5}, scene->task->goal};
    overlay.links = {{0, 1}, {1, 2}};
    overlay.path = overlay.milestones;
    log->write_overlay(&overlay);
    for (int k = 0; k < 3; ++k) {
      TriMesh moved = body;
      translate_mesh(moved, scene->task->start + Vec3{0.5 * k, 0, 0});
      ASSERT_TRUE(log->write_frame(0.1 * k, moved.vertices, {}));
    }
    ASSERT_TRUE(log->close().ok());
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(RenderCommand, DrawsEveryLoggedFrameAtTheRequestedSize) {
  SOFTPLAN_GL_CONTEXT_OR_SKIP(gl, 16, 16);  // only to skip cleanly where GL is missing
  const CliRun run = run_cli("render " + dir_.string() + " --width 96 --height 72 --roadmap");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("rendered 3 frames (96x72)"), std::string::npos) << run.output;
  for (std::size_t k = 0; k < 3; ++k) {
    Result<Image> image = read_png((dir_ / "frames" / frame_file_name(k)).string());
    ASSERT_TRUE(image.ok()) << k;
    EXPECT_EQ(image->width, 96);
    EXPECT_EQ(image->height, 72);
  }
  EXPECT_FALSE(fs::exists(dir_ / "frames" / frame_file_name(3)));
}

// --gl egl renders through the surfaceless EGL context; its frames match OSMesa's (the pixel
// comparison is gl_backend_test.cpp's; here: the flag reaches the context, and a bad name is
// bad input).
TEST_F(RenderCommand, EglFramesMatchOsMesaFrames) {
  for (const char* gl : {"osmesa", "egl"}) {
    const CliRun run = run_cli("render " + dir_.string() + " --width 64 --height 48 --gl " + gl +
                               " --out " + (dir_ / gl).string());
    ASSERT_EQ(run.exit_code, 0) << gl << ": " << run.output;
  }
  for (std::size_t k = 0; k < 3; ++k) {
    Result<Image> a = read_png((dir_ / "osmesa" / frame_file_name(k)).string());
    Result<Image> b = read_png((dir_ / "egl" / frame_file_name(k)).string());
    ASSERT_TRUE(a.ok() && b.ok()) << k;
    int differing = 0;
    for (std::size_t i = 0; i < a->rgba.size(); i += 4)
      for (std::size_t c = 0; c < 3; ++c)
        if (std::abs(int{a->rgba[i + c]} - int{b->rgba[i + c]}) > 8) {
          ++differing;
          break;
        }
    EXPECT_LE(differing, 64 * 48 / 100) << "frame " << k;
  }
  const CliRun bad = run_cli("render " + dir_.string() + " --gl vulkan");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
}

TEST_F(RenderCommand, LowerFrameRateTakesEveryOtherLoggedFrame) {
  SOFTPLAN_GL_CONTEXT_OR_SKIP(gl, 16, 16);
  // Logged at 10 frames/s (t = 0, 0.1, 0.2); at 5 frames/s the frames at t = 0 and 0.2 remain.
  const fs::path out = dir_ / "five";
  const CliRun run =
      run_cli("render " + dir_.string() + " --width 32 --height 24 --fps 5 --out " + out.string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_TRUE(fs::exists(out / frame_file_name(1)));
  EXPECT_FALSE(fs::exists(out / frame_file_name(2)));
}

TEST_F(RenderCommand, VideoWithoutFfmpegSaysSoAndKeepsTheFrames) {
  SOFTPLAN_GL_CONTEXT_OR_SKIP(gl, 16, 16);
  const fs::path out = dir_ / "video_frames";
  const CliRun run = run_cli(
      "render " + dir_.string() + " --width 64 --height 48 --video --out " + out.string(), "PATH=");
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find("ffmpeg was not found on PATH"), std::string::npos) << run.output;
  EXPECT_TRUE(fs::exists(out / frame_file_name(2)));
  EXPECT_FALSE(fs::exists(out / "run.mp4"));
}

TEST(RenderCommandInput, MissingLogOrSceneIsBadInput) {
  const CliRun missing = run_cli("render /nonexistent/run_dir");
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_NE(missing.output.find("/nonexistent/run_dir/frames.bin"), std::string::npos)
      << missing.output;
  const CliRun bad_size = run_cli("render /tmp --width 0");
  EXPECT_EQ(bad_size.exit_code, 2) << bad_size.output;

  // A log whose scene file has gone: bad input, and the message points to --scene.
  const fs::path dir =
      fs::temp_directory_path() / ("softplan_noscene_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  FrameLogHeader header;
  header.scene_path = "/nonexistent/scene.yaml";
  header.node_count = 3;
  header.faces = {{0, 1, 2}};
  Result<FrameLogWriter> log = FrameLogWriter::create((dir / kFrameLogFileName).string(), header);
  ASSERT_TRUE(log.ok());
  ASSERT_TRUE(log->close().ok());
  const CliRun no_scene = run_cli("render " + dir.string());
  EXPECT_EQ(no_scene.exit_code, 2) << no_scene.output;
  EXPECT_NE(no_scene.output.find("--scene"), std::string::npos) << no_scene.output;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace softplan::render
