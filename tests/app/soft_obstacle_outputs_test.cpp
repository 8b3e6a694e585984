// The commands that show a finished run show its soft obstacles: `softplan render` draws them,
// `softplan view` gives each its own animated mesh in run.glb (read back by Assimp), `softplan
// export --format vtk` writes a series per obstacle (read back by VTK's own reader, python3-vtk9).
// The run folders are made here from a frame log written directly (a robot and two soft
// obstacles: a blob and a sheet), so that the outputs are judged against known positions whatever
// the simulators do.

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <gtest/gtest.h>

#include <assimp/Importer.hpp>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "geometry/generators.hpp"
#include "reliability/cli_runner.hpp"
#include "softplan/render/frame_log.hpp"
#include "softplan/render/frame_recorder.hpp"
#include "softplan/render/image.hpp"
#include "support/cli.hpp"

namespace softplan {
namespace {

namespace fs = std::filesystem;
using reliability::fresh_out_dir;
using reliability::run_cli;
using reliability::shell_quote;

// The rigid world the log's scene describes; the bodies come from the log.
constexpr const char* kScene = R"(softplan: 1
world:
  bounds: {min: [-1, -1, -1], max: [1, 1, 1]}
  gravity: [0, -9.81, 0]
body:
  mesh: {type: icosphere, level: 1, radius: 0.15}
  position: [-0.5, 0, 0]
simulation:
  dt: 0.002
  max_time: 0.2
render:
  width: 80
  height: 60
  fps: 10
  camera: {position: [0, 0, 3], target: [0, 0, 0]}
)";

constexpr std::size_t kFrames = 3;

struct Bodies {
  TriMesh robot = make_icosphere(1, 0.15);
  TriMesh blob = make_icosphere(2, 0.3);
  TriMesh sheet = make_sheet(0.5, 0.5, 4);
  Bodies() {
    translate_mesh(robot, {-0.5, 0.0, 0.0});
    translate_mesh(blob, {0.45, 0.0, 0.0});
    translate_mesh(sheet, {0.0, 0.5, 0.0});
  }
};

// The blob at frame k: moved along +y by 0.05 m a frame, its strain growing.
std::vector<Vec3> blob_at(const Bodies& b, std::size_t k) {
  std::vector<Vec3> x = b.blob.vertices;
  for (Vec3& p : x) p = p + Vec3{0.0, 0.05 * static_cast<double>(k), 0.0};
  return x;
}

// RUN/frames.bin of the three bodies (or the robot alone) for `scene`.
void write_log(const fs::path& run, const fs::path& scene, bool with_obstacles) {
  const Bodies b;
  fs::create_directories(run);
  render::FrameLogHeader h;
  h.scene_path = scene.string();
  h.fps = 10.0;
  h.strain_limit = 0.5;
  h.node_count = static_cast<std::uint32_t>(b.robot.vertices.size());
  h.faces = b.robot.faces;
  if (with_obstacles) {
    h.soft_obstacles.push_back(
        {"blob", static_cast<std::uint32_t>(b.blob.vertices.size()), b.blob.faces});
    h.soft_obstacles.push_back(
        {"curtain", static_cast<std::uint32_t>(b.sheet.vertices.size()), b.sheet.faces});
  }
  Result<render::FrameLogWriter> writer =
      render::FrameLogWriter::create((run / render::kFrameLogFileName).string(), h);
  ASSERT_TRUE(writer.ok()) << writer.diagnostics().front().to_string();
  for (std::size_t k = 0; k < kFrames; ++k) {
    const std::vector<Vec3> blob = blob_at(b, k);
    const std::vector<double> strain(blob.size(), 0.1 * static_cast<double>(k));
    std::vector<render::BodyState> obstacles;
    if (with_obstacles) obstacles = {{blob, strain}, {b.sheet.vertices, {}}};
    ASSERT_TRUE(writer->write_frame(0.1 * static_cast<double>(k), b.robot.vertices, {}, obstacles));
  }
  ASSERT_TRUE(writer->close().ok());
}

class SoftObstacleOutputs : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fresh_out_dir("soft_obstacle_outputs");
    const fs::path scene = dir_ / "world.yaml";
    std::ofstream(scene) << kScene;
    with_ = dir_ / "with";
    without_ = dir_ / "without";
    write_log(with_, scene, true);
    write_log(without_, scene, false);
  }
  static inline fs::path dir_;
  static inline fs::path with_;
  static inline fs::path without_;
};

std::size_t foreground_pixels(const fs::path& png) {
  Result<render::Image> image = render::read_png(png.string());
  EXPECT_TRUE(image.ok()) << png;
  if (!image.ok()) return 0;
  const render::Rgba8 corner = image->at(0, 0);  // the background
  std::size_t n = 0;
  for (int y = 0; y < image->height; ++y)
    for (int x = 0; x < image->width; ++x) {
      const render::Rgba8 p = image->at(x, y);
      if (std::abs(p.r - corner.r) + std::abs(p.g - corner.g) + std::abs(p.b - corner.b) > 6) ++n;
    }
  return n;
}

TEST_F(SoftObstacleOutputs, RenderDrawsTheObstaclesOfTheLog) {
  for (const fs::path& run : {with_, without_}) {
    const auto r = run_cli("render " + shell_quote(run.string()) + " --no-hud --no-grid");
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  const std::size_t with = foreground_pixels(with_ / "frames" / render::frame_file_name(0));
  const std::size_t without = foreground_pixels(without_ / "frames" / render::frame_file_name(0));
  // The blob (r 0.3 m at 3 m, 60 rows over 45°: ≈ 4.3 px a decimetre, ≈ 13 px across) and the
  // curtain (0.5 m square, ≈ 22 px a side) add a few hundred pixels.
  EXPECT_GT(with, without + 200) << with << " vs " << without;
}

const aiMesh* find_mesh(const aiScene& scene, const std::string& name) {
  for (unsigned i = 0; i < scene.mNumMeshes; ++i)
    if (scene.mMeshes[i]->mName.C_Str() == name) return scene.mMeshes[i];
  return nullptr;
}

TEST_F(SoftObstacleOutputs, ViewsGlbHoldsOneAnimatedMeshPerBody) {
  const auto r = run_cli("view " + shell_quote(with_.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  Assimp::Importer importer;
  const aiScene* scene =
      importer.ReadFile((with_ / "view" / "run.glb").string(), aiProcess_ValidateDataStructure);
  ASSERT_NE(scene, nullptr) << importer.GetErrorString();
  const Bodies b;
  const std::pair<std::string, std::size_t> expected[] = {
      {"body", b.robot.vertices.size()},
      {"soft obstacle blob", b.blob.vertices.size()},
      {"soft obstacle curtain", b.sheet.vertices.size()}};
  for (const auto& [name, vertices] : expected) {
    const aiMesh* mesh = find_mesh(*scene, name);
    ASSERT_NE(mesh, nullptr) << name;
    EXPECT_EQ(mesh->mNumVertices, vertices) << name;
    EXPECT_EQ(mesh->mNumAnimMeshes, kFrames) << name << ": one morph target per frame";
    EXPECT_TRUE(mesh->HasVertexColors(0)) << name;
  }
  // The blob's last morph target is its last frame (Assimp gives the targets as absolute
  // positions).
  const aiMesh* blob = find_mesh(*scene, "soft obstacle blob");
  const aiAnimMesh* last = blob->mAnimMeshes[kFrames - 1];
  ASSERT_TRUE(last->HasPositions());
  const std::vector<Vec3> x = blob_at(b, kFrames - 1);
  EXPECT_NEAR(last->mVertices[3].y, x[3].y, 1e-6);
}

// The page in headless Chromium (as tests/app/view_cli_test.cpp runs it): ready without a script
// error, three animated bodies, each soft obstacle listed by name in the controls.
TEST_F(SoftObstacleOutputs, ThePageAnimatesAndListsEveryBody) {
  const auto r = run_cli("view " + shell_quote(with_.string()) + " -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path page = with_ / "view" / "index.html";
  const std::string dom =
      test_support::run_shell(
          "timeout 120 chromium --headless --no-sandbox --use-angle=swiftshader "
          "--enable-unsafe-swiftshader --window-size=320,240 --virtual-time-budget=5000 "
          "--user-data-dir=" +
          shell_quote((dir_ / "profile").string()) + " --dump-dom " +
          shell_quote("file://" + page.string() + "#t=0.25") + " 2>/dev/null")
          .output;
  EXPECT_NE(dom.find("data-state=\"ready\""), std::string::npos) << dom.substr(0, 2000);
  EXPECT_NE(dom.find("data-errors=\"0\""), std::string::npos) << dom.substr(0, 2000);
  EXPECT_NE(dom.find("data-bodies=\"3\""), std::string::npos) << dom.substr(0, 2000);
  EXPECT_NE(dom.find("data-frame=\"2\""), std::string::npos) << dom.substr(0, 2000);
  EXPECT_NE(dom.find("soft obstacle blob"), std::string::npos);
  EXPECT_NE(dom.find("soft obstacle curtain"), std::string::npos);
}

TEST_F(SoftObstacleOutputs, ExportWritesASeriesPerObstacleThatVtkReads) {
  const auto r = run_cli("export " + shell_quote(with_.string()) + " --format vtk");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("soft obstacle curtain"), std::string::npos) << r.output;
  const auto read = test_support::run_shell(
      shell_quote(SOFTPLAN_PYTHON) + " " +
      shell_quote(reliability::source_path("tests/app/soft_obstacle_read_vtk.py")) + " " +
      shell_quote((with_ / "vtk").string()) + " 2");
  ASSERT_EQ(read.exit_code, 0) << read.output;
  const nlohmann::json vtk = nlohmann::json::parse(read.output);
  const Bodies b;
  ASSERT_EQ(vtk.size(), 2U);
  EXPECT_NE(vtk[0]["comment"].get<std::string>().find("blob"), std::string::npos);
  EXPECT_NE(vtk[1]["comment"].get<std::string>().find("curtain"), std::string::npos);
  const std::size_t counts[2][2] = {{b.blob.vertices.size(), b.blob.faces.size()},
                                    {b.sheet.vertices.size(), b.sheet.faces.size()}};
  for (std::size_t j = 0; j < 2; ++j) {
    const nlohmann::json& frames = vtk[j]["frames"];
    ASSERT_EQ(frames.size(), kFrames);
    for (std::size_t k = 0; k < kFrames; ++k) {
      EXPECT_EQ(frames[k]["points"], counts[j][0]);
      EXPECT_EQ(frames[k]["triangles"], counts[j][1]);
      EXPECT_NEAR(frames[k]["timestep"].get<double>(), 0.1 * static_cast<double>(k), 1e-12);
    }
  }
  // The blob moves 0.05 m a frame along +y: 0.5 m/s, its strain 0.1 a frame.
  const nlohmann::json& blob = vtk[0]["frames"];
  EXPECT_NEAR(blob[1]["node0_velocity"][1].get<double>(), 0.5, 1e-5);
  EXPECT_NEAR(blob[1]["node0_position"][1].get<double>(), blob_at(b, 1)[0].y, 1e-6);
  EXPECT_NEAR(blob[2]["strain_max"].get<double>(), 0.2, 1e-6);
  EXPECT_NEAR(vtk[1]["frames"][2]["node0_velocity"][1].get<double>(), 0.0, 1e-9);
}

TEST_F(SoftObstacleOutputs, ExportOfARunWithoutObstaclesWritesNoObstacleFiles) {
  const auto r = run_cli("export " + shell_quote(without_.string()) + " --format vtk");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(without_ / "vtk" / "run.pvd"));
  EXPECT_FALSE(fs::exists(without_ / "vtk" / "soft_obstacle_0.pvd"));
}

// End to end on a real backend: a ball dropped onto an anchored soft pillow, run with --frames:
// the frame log, the replay's GLB and the frames show the pillow.
constexpr const char* kPillowScene = R"(softplan: 1
world:
  bounds: {min: [-1, -1, -1], max: [1, 1, 1]}
  gravity: [0, -9.81, 0]
obstacles:
  - {type: plane, name: ground, normal: [0, 1, 0], offset: -0.8}
body:
  mesh: {type: icosphere, level: 1, radius: 0.12}
  position: [0, 0.1, 0]
  stiffness: 200
soft_obstacles:
  - name: pillow
    mesh: {type: icosphere, level: 2, radius: 0.2}
    position: [0, -0.3, 0]
    mass: 0.5
    stiffness: 100
    gas_amount: 5
    anchors: [{min: [-1, -0.55, -1], max: [1, -0.45, 1]}]
simulation:
  max_time: 0.2
render:
  width: 80
  height: 60
  fps: 10
)";

TEST(SoftObstacleRun, ARunWithFramesLogsAndDrawsItsSoftObstacle) {
  const fs::path dir = fresh_out_dir("soft_obstacle_run");
  const fs::path scene = dir / "pillow.yaml";
  std::ofstream(scene) << kPillowScene;
  const fs::path run = dir / "run";
  const auto r = run_cli("run " + shell_quote(scene.string()) + " --out " +
                         shell_quote(run.string()) + " --frames");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  Result<render::FrameLogReader> log =
      render::FrameLogReader::open((run / render::kFrameLogFileName).string());
  ASSERT_TRUE(log.ok());
  ASSERT_EQ(log->header().soft_obstacles.size(), 1U);
  EXPECT_EQ(log->header().soft_obstacles[0].name, "pillow");
  EXPECT_EQ(log->header().soft_obstacles[0].node_count, 162U);  // an icosphere of level 2
  render::LoggedFrame frame;
  std::size_t frames = 0;
  while (log->next(frame).value()) {
    ASSERT_EQ(frame.soft_obstacles.size(), 1U);
    EXPECT_EQ(frame.soft_obstacles[0].positions.size(), 162U);
    ++frames;
  }
  EXPECT_GE(frames, 2U);  // t = 0, 0.1 (and 0.2)
  const auto view = run_cli("view " + shell_quote(run.string()));
  ASSERT_EQ(view.exit_code, 0) << view.output;
  Assimp::Importer importer;
  const aiScene* glb =
      importer.ReadFile((run / "view" / "run.glb").string(), aiProcess_ValidateDataStructure);
  ASSERT_NE(glb, nullptr) << importer.GetErrorString();
  const aiMesh* pillow = find_mesh(*glb, "soft obstacle pillow");
  ASSERT_NE(pillow, nullptr);
  EXPECT_EQ(pillow->mNumVertices, 162U);
}

}  // namespace
}  // namespace softplan
