// `softplan run --frames` end to end: PNG frames at the scene's frame rate of simulated time, the
// frame log, and `softplan render` replaying that log at another size.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "reliability/cli_runner.hpp"
#include "softplan/render/annotation.hpp"
#include "softplan/render/frame_log.hpp"
#include "softplan/render/image.hpp"
#include "support/cli.hpp"

namespace softplan {
namespace {

namespace fs = std::filesystem;
using reliability::fresh_out_dir;
using reliability::run_cli;
using reliability::shell_quote;

// A short drop: 0.5 s simulated at 10 frames/s gives frames at t = 0, 0.1, …, 0.5.
constexpr const char* kScene = R"(softplan: 1
world:
  bounds: {min: [-1, -1, -1], max: [1, 1.5, 1]}
obstacles:
  - {type: plane, name: ground, normal: [0, 1, 0], offset: 0}
body:
  mesh: {type: icosphere, level: 2, radius: 0.25}
  position: [0, 0.6, 0]
  stiffness: 100
simulation:
  dt: 0.002
  max_time: 0.5
render:
  width: 80
  height: 60
  fps: 10
)";

std::size_t count_png(const fs::path& dir) {
  std::size_t n = 0;
  for (const auto& entry : fs::directory_iterator(dir)) n += entry.path().extension() == ".png";
  return n;
}

TEST(RunFrames, WritesFramesAtTheSceneRateAndALogThatRenderReplays) {
  const fs::path dir = fresh_out_dir("run_frames");
  const fs::path scene = dir / "drop.yaml";
  std::ofstream(scene) << kScene;
  const fs::path out = dir / "run";
  const auto run = run_cli("run " + shell_quote(scene.string()) + " --out " +
                           shell_quote(out.string()) + " --frames");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_TRUE(fs::exists(out / "report.json"));
  ASSERT_TRUE(fs::exists(out / "frames.bin")) << run.output;
  // 0.5 s at 10 frames/s: frames 0..5 (the accumulated clock may land just short of 0.5 s).
  const std::size_t frames = count_png(out / "frames");
  EXPECT_GE(frames, 5u);
  EXPECT_LE(frames, 6u);
  EXPECT_NE(run.output.find("frames: "), std::string::npos) << run.output;

  const auto replay = run_cli("render " + shell_quote(out.string()) + " --out " +
                              shell_quote((dir / "replay").string()) + " --width 40 --height 30");
  ASSERT_EQ(replay.exit_code, 0) << replay.output;
  EXPECT_EQ(count_png(dir / "replay"), frames);
}

// Frames follow the run clock, which a snapshot restore does not rewind: detour breaks a segment
// and restores the milestone's snapshot, and still gets one frame per 1/fps of simulated time.
TEST(RunFrames, RestoreModeKeepsTheFrameRate) {
  const fs::path out = fresh_out_dir("run_frames_restore");
  const double fps = 10.0;
  const auto run =
      run_cli("run " + shell_quote(std::string(SOFTPLAN_SOURCE_DIR) + "/scenes/detour.yaml") +
              " --return restore --frames --fps 10 --width 32 --height 24 --out " +
              shell_quote(out.string()));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json report = reliability::read_json(out / "report.json");
  ASSERT_GE(report["replans"].get<int>(), 1);  // a segment broke: a restore happened
  const double t = report["simulated_seconds"].get<double>();
  const auto due = static_cast<std::size_t>(std::floor(t * fps + 1e-6)) + 1;
  EXPECT_EQ(count_png(out / "frames"), due) << t << " s simulated";
  EXPECT_EQ(test_support::json_schema_errors(out.string()), "");
  fs::remove_all(out);
}

reliability::CommandResult shell(const std::string& command) {
  return test_support::run_shell(command + " 2>&1");
}

TEST(RunFrames, VideoWithoutFfmpegSaysSoAndKeepsTheFrames) {
  const fs::path dir = fresh_out_dir("run_video");
  const fs::path scene = dir / "drop.yaml";
  std::ofstream(scene) << kScene;
  const fs::path out = dir / "run";
  // An empty PATH: no ffmpeg, whatever this machine has installed.
  const auto run =
      shell("PATH= " + shell_quote(SOFTPLAN_CLI) + " run " + shell_quote(scene.string()) +
            " --out " + shell_quote(out.string()) + " --frames --video");
  EXPECT_EQ(run.exit_code, 1) << "the requested video is missing: " << run.output;
  EXPECT_NE(run.output.find("ffmpeg was not found on PATH"), std::string::npos) << run.output;
  EXPECT_GE(count_png(out / "frames"), 5u);
}

// Frames carry the strain colour bar by default; --no-hud leaves it (and the heads-up line) out.
TEST(RunFrames, TheColourBarIsOnUnlessAskedOff) {
  const fs::path dir = fresh_out_dir("run_hud");
  const fs::path scene = dir / "drop.yaml";
  std::ofstream(scene) << kScene;
  for (const bool hud : {true, false}) {
    const fs::path out = dir / (hud ? "hud" : "plain");
    const auto run =
        run_cli("run " + shell_quote(scene.string()) + " --out " + shell_quote(out.string()) +
                " --frames --width 320 --height 240" + (hud ? "" : " --no-hud"));
    ASSERT_EQ(run.exit_code, 0) << run.output;
  }
  Result<render::Image> with =
      render::read_png((dir / "hud" / "frames" / "frame_00000.png").string());
  Result<render::Image> without =
      render::read_png((dir / "plain" / "frames" / "frame_00000.png").string());
  ASSERT_TRUE(with.ok() && without.ok());
  const render::ColourBarBox box = render::colour_bar_box(with->width, with->height);
  const render::Rgba8 top = with->at(box.x + box.width - 2, box.y_top);
  const render::Rgb limit = render::strain_colour(1.0, 1.0);
  EXPECT_NEAR(top.r, limit.r * 255.0F, 2.0F) << "the bar's top is the limit colour";
  EXPECT_NEAR(top.g, limit.g * 255.0F, 2.0F);
  const render::Rgba8 plain = without->at(box.x + box.width - 2, box.y_top);
  EXPECT_FALSE(plain.r == top.r && plain.g == top.g && plain.b == top.b);
}

// In a planning run every frame shows the roadmap, the first one too; a run that never plans
// still gets one frame.
TEST(RunFrames, PlanningFramesCarryTheRoadmapFromTheFirst) {
  const fs::path dir = fresh_out_dir("run_plan_frames");
  const fs::path out = dir / "run";
  const auto run =
      run_cli("run " + shell_quote(reliability::source_path("scenes/plate_hole_fits.yaml")) +
              " --out " + shell_quote(out.string()) + " --frames --fps 4 --width 160 --height 120");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  Result<render::FrameLogReader> log =
      render::FrameLogReader::open((out / render::kFrameLogFileName).string());
  ASSERT_TRUE(log.ok());
  render::LoggedFrame frame;
  int frames = 0;
  while (log->next(frame).value()) {
    ++frames;
    EXPECT_NE(frame.overlay, nullptr) << "frame " << frames - 1 << " at t = " << frame.time;
    ASSERT_TRUE(frame.status.has_value());
    EXPECT_GE(frame.status->replans, 0);
  }
  EXPECT_GT(frames, 10);

  const fs::path none = dir / "no_path";
  const auto never = run_cli("run " + shell_quote(reliability::source_path("scenes/no_path.yaml")) +
                             " --out " + shell_quote(none.string()) + " --frames");
  EXPECT_EQ(never.exit_code, 7) << never.output;
  EXPECT_EQ(count_png(none / "frames"), 1u) << never.output;
}

// With Debian's ffmpeg (scripts/install-deps.sh installs it): run.mp4 holds every PNG frame.
TEST(RunFrames, VideoHasEveryFrame) {
  const fs::path dir = fresh_out_dir("run_video_real");
  const fs::path scene = dir / "drop.yaml";
  std::ofstream(scene) << kScene;
  const fs::path out = dir / "run";
  const auto run = run_cli("run " + shell_quote(scene.string()) + " --out " +
                           shell_quote(out.string()) + " --frames --video");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  ASSERT_TRUE(fs::exists(out / "run.mp4")) << run.output;
  const auto probe = shell(
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=nb_read_frames -of csv=p=0 " +
      shell_quote((out / "run.mp4").string()));
  ASSERT_EQ(probe.exit_code, 0) << probe.output;
  EXPECT_EQ(std::stoul(probe.output), count_png(out / "frames")) << probe.output;
}

// Issue item 8: a `%` in the folder's name once reached ffmpeg's image2 pattern and the video was
// lost. The folder names below (a `%`, blanks, quotes, `$`, a newline, a leading `-`) each get a
// video of every frame from the real ffmpeg.
TEST(RunFrames, VideoInAFolderOfAnyName) {
  const fs::path dir = fresh_out_dir("run_video_names");
  const fs::path scene = dir / "drop.yaml";
  std::ofstream(scene) << kScene;
  for (const std::string name : {"100%done", "50% of $HOME \"x\" 'y'", "new\nline %s", "-x%d"}) {
    const fs::path out = dir / name;
    const auto run = run_cli("run " + shell_quote(scene.string()) + " --out " +
                             shell_quote(out.string()) + " --frames --video");
    ASSERT_EQ(run.exit_code, 0) << name << ": " << run.output;
    ASSERT_TRUE(fs::exists(out / "run.mp4")) << name << ": " << run.output;
    EXPECT_FALSE(fs::exists(out / "run.mp4.partial")) << name;
    const auto probe = shell(
        "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
        "stream=nb_read_frames -of csv=p=0 " +
        shell_quote((out / "run.mp4").string()));
    ASSERT_EQ(probe.exit_code, 0) << probe.output;
    EXPECT_EQ(std::stoul(probe.output), count_png(out / "frames")) << name;
  }
}

// A link planted at the video's name is replaced by the video; the file it pointed at keeps its
// bytes (ffmpeg writes to a temporary softplan made, never to a path it could follow).
TEST(RunFrames, VideoNeverWritesThroughALink) {
  const fs::path dir = fresh_out_dir("run_video_link");
  const fs::path scene = dir / "drop.yaml";
  std::ofstream(scene) << kScene;
  std::ofstream(dir / "target") << "precious";
  const fs::path out = dir / "run";
  const auto first = run_cli("run " + shell_quote(scene.string()) + " --out " +
                             shell_quote(out.string()) + " --frames --video");
  ASSERT_EQ(first.exit_code, 0) << first.output;
  fs::remove(out / "run.mp4");
  fs::create_symlink(dir / "target", out / "run.mp4");
  const auto again = run_cli("run " + shell_quote(scene.string()) + " --out " +
                             shell_quote(out.string()) + " --frames --video");
  // run.mp4 is a listed name, but a link is never softplan's: the run is refused.
  EXPECT_EQ(again.exit_code, 2) << again.output;
  std::ifstream target(dir / "target");
  std::string text;
  std::getline(target, text);
  EXPECT_EQ(text, "precious");
}

}  // namespace
}  // namespace softplan
