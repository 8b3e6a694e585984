// `softplan export RUN_DIR --format vtk` end to end: a short drop run with --frames, exported and
// read back by VTK's own XML reader (export_read_vtk.py, python3-vtk9), compared with the frame
// log: frames, times, node and face counts, the strain range, positions and the finite-difference
// velocities; the obstacles' extent; the errors and the output folder's manifest rules.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "reliability/cli_runner.hpp"
#include "softplan/render/frame_log.hpp"
#include "support/cli.hpp"

namespace softplan {
namespace {

namespace fs = std::filesystem;
using reliability::fresh_out_dir;
using reliability::run_cli;
using reliability::shell_quote;

// A drop onto a ground plane beside a box and a sphere: 0.5 s at 10 frames/s, frames 0..5.
constexpr const char* kScene = R"(softplan: 1
world:
  bounds: {min: [-1, -1, -1], max: [1, 1.5, 1]}
obstacles:
  - {type: plane, name: ground, normal: [0, 1, 0], offset: 0}
  - {type: box, name: crate, center: [0.6, 0.2, 0], half_extents: [0.1, 0.2, 0.1]}
  - {type: sphere, name: ball, center: [-0.6, 0.2, 0], radius: 0.15}
body:
  mesh: {type: icosphere, level: 2, radius: 0.25}
  position: [0, 0.6, 0]
  stiffness: 100
simulation:
  dt: 0.002
  max_time: MAX_TIME
render:
  width: 40
  height: 30
  fps: 10
)";

// The frame log, read back whole (a few frames).
struct Log {
  render::FrameLogHeader header;
  std::vector<render::LoggedFrame> frames;
};

Log read_log(const fs::path& run) {
  Log log;
  Result<render::FrameLogReader> reader =
      render::FrameLogReader::open((run / render::kFrameLogFileName).string());
  EXPECT_TRUE(reader.ok());
  if (!reader.ok()) return log;
  log.header = reader->header();
  render::LoggedFrame frame;
  while (reader->next(frame).value()) log.frames.push_back(frame);
  return log;
}

// Node `i`'s velocity at frame k as docs/export.md defines it: central inside, one-sided at the
// ends.
Vec3 expected_velocity(const Log& log, std::size_t k, std::size_t i) {
  const std::size_t a = k == 0 ? 0 : k - 1;
  const std::size_t b = std::min(k + 1, log.frames.size() - 1);
  return (log.frames[b].positions[i] - log.frames[a].positions[i]) /
         (log.frames[b].time - log.frames[a].time);
}

fs::path make_run(const fs::path& dir, const std::string& name, const std::string& max_time) {
  std::string text = kScene;
  text.replace(text.find("MAX_TIME"), 8, max_time);
  const fs::path scene = dir / (name + ".yaml");
  std::ofstream(scene) << text;
  const fs::path run = dir / name;
  const auto result = run_cli("run " + shell_quote(scene.string()) + " --out " +
                              shell_quote(run.string()) + " --frames");
  EXPECT_EQ(result.exit_code, 0) << result.output;
  return run;
}

class ExportCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fresh_out_dir("export");
    run_ = make_run(dir_, "drop", "0.5");
    const auto exported = run_cli("export " + shell_quote(run_.string()) + " --format vtk");
    ASSERT_EQ(exported.exit_code, 0) << exported.output;
    const auto read = test_support::run_shell(
        shell_quote(SOFTPLAN_PYTHON) + " " +
        shell_quote(reliability::source_path("tests/app/export_read_vtk.py")) + " " +
        shell_quote((run_ / "vtk").string()));
    ASSERT_EQ(read.exit_code, 0) << read.output;
    vtk_ = nlohmann::json::parse(read.output);
    log_ = read_log(run_);
  }
  static inline fs::path dir_;
  static inline fs::path run_;
  static inline nlohmann::json vtk_;
  static inline Log log_;
};

TEST_F(ExportCommand, EveryFrameIsADataSetAtItsTime) {
  ASSERT_GE(log_.frames.size(), 5U);
  const nlohmann::json& frames = vtk_["frames"];
  ASSERT_EQ(frames.size(), log_.frames.size());
  for (std::size_t k = 0; k < frames.size(); ++k) {
    EXPECT_EQ(frames[k]["timestep"].get<double>(), log_.frames[k].time) << k;
    EXPECT_EQ(frames[k]["time_value"].get<double>(), log_.frames[k].time) << k;
  }
}

TEST_F(ExportCommand, EachFrameIsTheBodySurface) {
  for (const nlohmann::json& f : vtk_["frames"]) {
    EXPECT_EQ(f["points"].get<std::size_t>(), log_.header.node_count);
    EXPECT_EQ(f["strain_tuples"].get<std::size_t>(), log_.header.node_count);
    EXPECT_EQ(f["velocity_shape"], nlohmann::json::array({log_.header.node_count, 3}));
    EXPECT_EQ(f["triangles"].get<std::size_t>(), log_.header.faces.size());
    EXPECT_TRUE(f["all_triangles"].get<bool>());
    EXPECT_EQ(f["max_index"].get<std::size_t>() + 1, log_.header.node_count);
  }
}

TEST_F(ExportCommand, TheStrainRangeIsTheLogs) {
  float log_min = std::numeric_limits<float>::max();
  float log_max = std::numeric_limits<float>::lowest();
  for (const render::LoggedFrame& f : log_.frames) {
    for (const double s : f.node_strain) {
      log_min = std::min(log_min, static_cast<float>(s));
      log_max = std::max(log_max, static_cast<float>(s));
    }
  }
  float vtk_min = std::numeric_limits<float>::max();
  float vtk_max = std::numeric_limits<float>::lowest();
  for (const nlohmann::json& f : vtk_["frames"]) {
    vtk_min = std::min(vtk_min, f["strain_min"].get<float>());
    vtk_max = std::max(vtk_max, f["strain_max"].get<float>());
  }
  EXPECT_GT(log_max, 0.01F) << "the drop strains the body";
  EXPECT_EQ(vtk_min, log_min);
  EXPECT_EQ(vtk_max, log_max);
}

TEST_F(ExportCommand, PositionsAndVelocitiesAreTheLogsFiniteDifferences) {
  const nlohmann::json& frames = vtk_["frames"];
  ASSERT_EQ(frames.size(), log_.frames.size());
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const Vec3 p = log_.frames[k].positions[0];
    const Vec3 v = expected_velocity(log_, k, 0);
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(frames[k]["node0_position"][c].get<float>(), static_cast<float>(p[c])) << k;
      EXPECT_NEAR(frames[k]["node0_velocity"][c].get<double>(), v[c], 1e-6 * (1 + std::abs(v[c])))
          << "frame " << k << " component " << c;
    }
  }
  // Before it reaches the ground (0.35 m of free fall: 0.27 s) the body falls at g t.
  EXPECT_NEAR(frames[1]["node0_velocity"][1].get<double>(), -9.81 * 0.1, 0.15);
}

TEST_F(ExportCommand, TheObstaclesAreTrianglesOfEachObstacle) {
  EXPECT_TRUE(vtk_["obstacle_all_triangles"].get<bool>());
  EXPECT_EQ(vtk_["obstacle_ids"], nlohmann::json::array({0, 1, 2}));
  // 2 for the plane, 12 for the box, the renderer's 24 × 48 sphere.
  EXPECT_EQ(vtk_["obstacle_triangles"].get<int>(), 2 + 12 + (2 * 24 - 2) * 48);
  // The plane y = 0 as a square reaching one bounds diagonal from the bounds' centre; the box
  // reaches highest (y = 0.4).
  const double diagonal = std::sqrt(2.0 * 2.0 + 2.5 * 2.5 + 2.0 * 2.0);
  const std::vector<double> expected{-diagonal, diagonal, 0.0, 0.4, -diagonal, diagonal};
  for (std::size_t i = 0; i < 6; ++i)
    EXPECT_NEAR(vtk_["obstacle_bounds"][i].get<double>(), expected[i], 1e-6) << i;
}

TEST_F(ExportCommand, ARunWithoutFramesIsToldToUseThem) {
  const fs::path plain = dir_ / "plain";
  fs::create_directories(plain);
  const auto result = run_cli("export " + shell_quote(plain.string()) + " --format vtk");
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("has no frames.bin: make the run with --frames"), std::string::npos)
      << result.output;
  EXPECT_FALSE(fs::exists(plain / "vtk"));
}

TEST_F(ExportCommand, ALogCutShortExportsItsCompleteFrames) {
  const fs::path cut = dir_ / "cut";
  fs::create_directories(cut);
  const fs::path log = cut / render::kFrameLogFileName;
  fs::copy_file(run_ / render::kFrameLogFileName, log);
  fs::resize_file(log, fs::file_size(log) - 10);  // into the last frame's record
  const auto result = run_cli("export " + shell_quote(cut.string()) + " --format vtk");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("ends in a partial record"), std::string::npos) << result.output;
  const std::size_t kept = log_.frames.size() - 1;
  EXPECT_TRUE(fs::exists(cut / "vtk" / ("body_0000" + std::to_string(kept - 1) + ".vtp")));
  EXPECT_FALSE(fs::exists(cut / "vtk" / ("body_0000" + std::to_string(kept) + ".vtp")));
}

TEST_F(ExportCommand, AnUnknownFormatListsTheFormats) {
  const auto result = run_cli("export " + shell_quote(run_.string()) + " --format obj");
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_NE(result.output.find("unknown format `obj`; expected one of: vtk"), std::string::npos)
      << result.output;
  const auto missing = run_cli("export " + shell_quote(run_.string()));
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
}

TEST_F(ExportCommand, AFolderHoldingAUsersFileIsRefusedUntouched) {
  const fs::path out = dir_ / "mine";
  fs::create_directories(out);
  std::ofstream(out / "notes.txt") << "mine";
  const auto result = run_cli("export " + shell_quote(run_.string()) + " --format vtk --output " +
                              shell_quote(out.string()));
  EXPECT_EQ(result.exit_code, 2) << result.output;
  EXPECT_FALSE(fs::exists(out / "run.pvd"));
  std::ifstream notes(out / "notes.txt");
  std::string text;
  notes >> text;
  EXPECT_EQ(text, "mine");
}

TEST_F(ExportCommand, ExportingAShorterRunReplacesTheFrames) {
  const fs::path out = dir_ / "series";
  const auto first = run_cli("export " + shell_quote(run_.string()) + " --format vtk --output " +
                             shell_quote(out.string()));
  ASSERT_EQ(first.exit_code, 0) << first.output;
  const std::size_t frames = log_.frames.size();
  ASSERT_TRUE(fs::exists(out / ("body_0000" + std::to_string(frames - 1) + ".vtp")));
  const fs::path shorter = make_run(dir_, "short", "0.2");
  const auto second = run_cli("export " + shell_quote(shorter.string()) +
                              " --format vtk --output " + shell_quote(out.string()));
  ASSERT_EQ(second.exit_code, 0) << second.output;
  const std::size_t kept = read_log(shorter).frames.size();
  ASSERT_LT(kept, frames);
  for (std::size_t k = 0; k < frames; ++k)
    EXPECT_EQ(fs::exists(out / ("body_0000" + std::to_string(k) + ".vtp")), k < kept) << k;
  std::ifstream manifest(out / ".softplan-outputs");
  std::ostringstream bytes;
  bytes << manifest.rdbuf();
  const std::string listed = bytes.str();
  EXPECT_EQ(listed.find("body_0000" + std::to_string(kept) + ".vtp"), std::string::npos) << listed;
}

}  // namespace
}  // namespace softplan
