#include "softplan/render/frame_recorder.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "geometry/generators.hpp"
#include "render/gl_test_support.hpp"

namespace softplan::render {
namespace {

std::filesystem::path temp_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("softplan_recorder_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

TEST(FrameRecorder, FileNamesAreZeroPaddedAndOrdered) {
  EXPECT_EQ(frame_file_name(0), "frame_00000.png");
  EXPECT_EQ(frame_file_name(123), "frame_00123.png");
  EXPECT_LT(frame_file_name(9), frame_file_name(10));
}

TEST(FrameRecorder, TakesFramesAtTheFrameRateOfSimulatedTime) {
  // Log only (no renderer): the timing logic alone.
  const auto dir = temp_dir("timing");
  Scene scene = testing::empty_scene();
  scene.render.fps = 30.0;
  const TriMesh mesh = make_icosphere(0, 0.5);
  RecorderOptions options;
  options.output_dir = dir.string();
  Result<std::unique_ptr<FrameRecorder>> rec =
      FrameRecorder::create(scene, mesh.faces, mesh.vertices.size(), nullptr, options);
  ASSERT_TRUE(rec.ok()) << rec.diagnostics().front().to_string();
  // 0.5 s at dt = 1/600 (601 calls, times as a run accumulates them): frames at k/30, k = 0..15.
  double t = 0.0;
  const double dt = 1.0 / 600.0;
  std::vector<double> taken;
  for (int step = 0; step <= 300; ++step) {
    if (rec.value()->wants(t)) taken.push_back(t);
    ASSERT_TRUE(rec.value()->record(t, mesh.vertices, {}));
    t += dt;
  }
  ASSERT_EQ(taken.size(), 16U);
  for (std::size_t k = 0; k < taken.size(); ++k)
    EXPECT_NEAR(taken[k], static_cast<double>(k) / 30.0, 1e-9) << k;
  // A step longer than a frame gives one frame, and the next comes at the next k / fps.
  EXPECT_TRUE(rec.value()->wants(0.71));
  ASSERT_TRUE(rec.value()->record(0.71, mesh.vertices, {}));
  EXPECT_FALSE(rec.value()->wants(0.72));
  EXPECT_TRUE(rec.value()->wants(22.0 / 30.0));
  Result<RecordingSummary> summary = rec.value()->finish();
  ASSERT_TRUE(summary.ok());
  EXPECT_EQ(summary->frames, 17U);
  EXPECT_EQ(summary->png_files, 0U);
  Result<FrameLogReader> reader = FrameLogReader::open(summary->log_path);
  ASSERT_TRUE(reader.ok());
  LoggedFrame frame;
  int frames = 0;
  while (reader->next(frame).value()) ++frames;
  EXPECT_EQ(frames, 17);
  std::filesystem::remove_all(dir);
}

TEST(FrameRecorder, WritesValidPngsOfTheContextSizeOffTheCallingThread) {
  SOFTPLAN_GL_CONTEXT_OR_SKIP(gl, 160, 120);
  const auto dir = temp_dir("png");
  Scene scene = testing::empty_scene();
  scene.render.fps = 10.0;
  Result<Renderer> renderer = Renderer::create(*gl, scene, RenderOptions{});
  ASSERT_TRUE(renderer.ok());
  TriMesh mesh = make_icosphere(2, 0.5);
  RecorderOptions options;
  options.output_dir = dir.string();
  options.queue_capacity = 2;  // exercises the back-pressure path
  Result<std::unique_ptr<FrameRecorder>> rec =
      FrameRecorder::create(scene, mesh.faces, mesh.vertices.size(), &renderer.value(), options);
  ASSERT_TRUE(rec.ok());
  RoadmapOverlay overlay;
  overlay.milestones = {{-1, 0, 0}, {1, 0, 0}};
  overlay.links = {{0, 1}};
  std::vector<double> strain(mesh.vertices.size(), 0.0);
  for (int k = 0; k < 6; ++k) {
    strain.assign(strain.size(), 0.1 * k);
    ASSERT_TRUE(rec.value()->record(k * 0.1, mesh.vertices, strain, k >= 3 ? &overlay : nullptr));
    translate_mesh(mesh, {0.2, 0, 0});
  }
  Result<RecordingSummary> summary = rec.value()->finish();
  ASSERT_TRUE(summary.ok()) << summary.diagnostics().front().to_string();
  EXPECT_EQ(summary->png_files, 6U);
  for (std::size_t k = 0; k < 6; ++k) {
    const auto png = std::filesystem::path(summary->png_dir) / frame_file_name(k);
    Result<Image> image = read_png(png.string());
    ASSERT_TRUE(image.ok()) << png;
    EXPECT_EQ(image->width, 160);
    EXPECT_EQ(image->height, 120);
  }
  EXPECT_FALSE(
      std::filesystem::exists(std::filesystem::path(summary->png_dir) / frame_file_name(6)));
  // Finishing twice is harmless; recording after finishing is refused.
  EXPECT_TRUE(rec.value()->finish().ok());
  EXPECT_FALSE(rec.value()->record_now(1.0, mesh.vertices, strain));
  std::filesystem::remove_all(dir);
}

TEST(RunRecording, WritesTheLogAndThePngsOfARun) {
  SOFTPLAN_GL_CONTEXT_OR_SKIP(gl, 16, 16);  // skip cleanly where GL is missing
  // RunRecording makes its own context, as `softplan run` will (a second one in this process:
  // slower, not wrong).
  const auto dir = temp_dir("run");
  Scene scene = testing::empty_scene();
  scene.render.width = 96;
  scene.render.height = 64;
  scene.render.fps = 20.0;
  const TriMesh mesh = make_icosphere(1, 0.4);
  for (const bool pngs : {false, true}) {
    Result<std::unique_ptr<RunRecording>> rec = RunRecording::start(
        scene, mesh.faces, mesh.vertices.size(), (dir / (pngs ? "a" : "b")).string(), pngs);
    ASSERT_TRUE(rec.ok()) << rec.diagnostics().front().to_string();
    EXPECT_EQ(rec.value()->gl_description().empty(), !pngs);
    for (int step = 0; step <= 10; ++step) {  // 0.1 s at dt = 0.01: frames at 0, 0.05, 0.1
      rec.value()->recorder().record(0.01 * step, mesh.vertices, {});
    }
    Result<RecordingSummary> summary = rec.value()->finish();
    ASSERT_TRUE(summary.ok());
    EXPECT_EQ(summary->frames, 3U);
    EXPECT_EQ(summary->png_files, pngs ? 3U : 0U);
    EXPECT_TRUE(std::filesystem::exists(summary->log_path));
    if (pngs) {
      Result<Image> last =
          read_png((std::filesystem::path(summary->png_dir) / frame_file_name(2)).string());
      ASSERT_TRUE(last.ok());
      EXPECT_EQ(last->width, 96);
      EXPECT_EQ(last->height, 64);
    }
  }
  std::filesystem::remove_all(dir);
}

TEST(FrameRecorder, UnwritableOutputIsAnErrorAtCreate) {
  Scene scene = testing::empty_scene();
  RecorderOptions options;
  options.output_dir = "/proc/softplan_cannot_write_here";
  const TriMesh mesh = make_icosphere(0, 0.5);
  EXPECT_FALSE(FrameRecorder::create(scene, mesh.faces, 12, nullptr, options).ok());
  scene.render.fps = 0.0;
  options.output_dir = temp_dir("fps").string();
  EXPECT_FALSE(FrameRecorder::create(scene, mesh.faces, 12, nullptr, options).ok());
}

}  // namespace
}  // namespace softplan::render
