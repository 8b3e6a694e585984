// Soft obstacles in everything that shows a run: the frame log keeps every body (version 2, still
// reading version 1), the renderer draws each one strain-coloured and two-sided, the recorder
// logs and draws what it is given, and the GLB holds one animated mesh per body.

#include <gtest/gtest.h>
#include <tiny_gltf.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "geometry/generators.hpp"
#include "render/gl_test_support.hpp"
#include "softplan/render/frame_log.hpp"
#include "softplan/render/frame_recorder.hpp"
#include "softplan/render/gltf_export.hpp"
#include "softplan/render/image.hpp"
#include "softplan/render/renderer.hpp"

namespace softplan::render {
namespace {

namespace fs = std::filesystem;
using testing::empty_scene;
using testing::hue_deg;
using testing::is_background;

constexpr int kWidth = 160;
constexpr int kHeight = 120;

fs::path scratch(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("softplan_soft_obstacles_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// A world of a robot (an icosphere) and two soft obstacles (an icosphere and a sheet).
struct World {
  TriMesh robot = make_icosphere(1, 0.2);
  TriMesh blob = make_icosphere(2, 0.3);
  TriMesh sheet = make_sheet(0.8, 0.6, 4);

  FrameLogHeader header() const {
    FrameLogHeader h;
    h.scene_path = "/nowhere/world.yaml";
    h.fps = 10.0;
    h.strain_limit = 0.25;
    h.node_count = static_cast<std::uint32_t>(robot.vertices.size());
    h.faces = robot.faces;
    h.soft_obstacles.push_back(
        {"blob", static_cast<std::uint32_t>(blob.vertices.size()), blob.faces});
    h.soft_obstacles.push_back(
        {"curtain", static_cast<std::uint32_t>(sheet.vertices.size()), sheet.faces});
    return h;
  }
};

// Positions and strains that differ in every frame, node and body, with values a float cannot
// hold exactly (so that a double written as such, or a lost body, shows).
std::vector<Vec3> moved(const TriMesh& mesh, double t, double shift) {
  std::vector<Vec3> x = mesh.vertices;
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] = x[i] + Vec3{shift + 0.1 * t, 0.001 * static_cast<double>(i), 1.0 / 3.0 * t};
  return x;
}
std::vector<double> strains(std::size_t n, double t) {
  std::vector<double> s(n);
  for (std::size_t i = 0; i < n; ++i) s[i] = 0.01 * static_cast<double>(i % 7) + t / 3.0;
  return s;
}

// p as the log stores it: each coordinate rounded to the nearest float.
Vec3 as_float(const Vec3& p) {
  const float x = static_cast<float>(p.x);
  const float y = static_cast<float>(p.y);
  const float z = static_cast<float>(p.z);
  return {static_cast<double>(x), static_cast<double>(y), static_cast<double>(z)};
}

// Whether `got` is exactly `want` stored as float32, component by component (printed as numbers).
::testing::AssertionResult stored_as_float(const Vec3& got, const Vec3& want) {
  const Vec3 w = as_float(want);
  if (got.x == w.x && got.y == w.y && got.z == w.z) return ::testing::AssertionSuccess();
  char text[160];
  std::snprintf(text, sizeof text, "got (%.9g, %.9g, %.9g), want (%.9g, %.9g, %.9g)", got.x, got.y,
                got.z, w.x, w.y, w.z);
  return ::testing::AssertionFailure() << text;
}

TEST(SoftObstacleFrameLog, EveryBodyRoundTripsBitExactlyAsFloat32) {
  const World w;
  const fs::path dir = scratch("round_trip");
  const std::string path = (dir / kFrameLogFileName).string();
  {
    Result<FrameLogWriter> writer = FrameLogWriter::create(path, w.header());
    ASSERT_TRUE(writer.ok()) << writer.diagnostics().front().to_string();
    for (int k = 0; k < 3; ++k) {
      const double t = 0.1 * k;
      const std::vector<Vec3> xr = moved(w.robot, t, 0.0);
      const std::vector<double> sr = strains(xr.size(), t);
      const std::vector<Vec3> xb = moved(w.blob, t, 1.0);
      const std::vector<double> sb = strains(xb.size(), t + 1.0);
      const std::vector<Vec3> xs = moved(w.sheet, t, -1.0);
      const std::vector<BodyState> obstacles{{xb, sb}, {xs, {}}};  // the sheet without strain
      ASSERT_TRUE(writer->write_frame(t, xr, sr, obstacles));
    }
    ASSERT_TRUE(writer->close().ok());
  }
  Result<FrameLogReader> reader = FrameLogReader::open(path);
  ASSERT_TRUE(reader.ok()) << reader.diagnostics().front().to_string();
  EXPECT_EQ(reader->header().version, 2U);
  ASSERT_EQ(reader->header().soft_obstacles.size(), 2U);
  EXPECT_EQ(reader->header().soft_obstacles, w.header().soft_obstacles);
  LoggedFrame frame;
  for (int k = 0; k < 3; ++k) {
    const double t = 0.1 * k;
    ASSERT_TRUE(reader->next(frame).value()) << "frame " << k;
    EXPECT_EQ(frame.time, t);
    ASSERT_EQ(frame.soft_obstacles.size(), 2U);
    const std::vector<Vec3> xb = moved(w.blob, t, 1.0);
    const std::vector<double> sb = strains(xb.size(), t + 1.0);
    const std::vector<Vec3> xs = moved(w.sheet, t, -1.0);
    ASSERT_EQ(frame.soft_obstacles[0].positions.size(), xb.size());
    ASSERT_EQ(frame.soft_obstacles[1].positions.size(), xs.size());
    for (std::size_t i = 0; i < xb.size(); ++i) {
      EXPECT_TRUE(stored_as_float(frame.soft_obstacles[0].positions[i], xb[i]))
          << "blob node " << i;
      EXPECT_EQ(frame.soft_obstacles[0].node_strain[i], static_cast<float>(sb[i]));
    }
    for (std::size_t i = 0; i < xs.size(); ++i) {
      EXPECT_TRUE(stored_as_float(frame.soft_obstacles[1].positions[i], xs[i]))
          << "sheet node " << i;
      EXPECT_EQ(frame.soft_obstacles[1].node_strain[i], 0.0);
    }
    const std::vector<Vec3> xr = moved(w.robot, t, 0.0);
    EXPECT_TRUE(stored_as_float(frame.positions.front(), xr.front()));
    EXPECT_TRUE(stored_as_float(frame.positions.back(), xr.back()));
  }
  EXPECT_FALSE(reader->next(frame).value());
  EXPECT_FALSE(reader->truncated());
}

TEST(SoftObstacleFrameLog, AFrameWithTheWrongBodiesIsRefusedAndTheLogStaysReadable) {
  const World w;
  const fs::path dir = scratch("wrong_bodies");
  const std::string path = (dir / kFrameLogFileName).string();
  Result<FrameLogWriter> writer = FrameLogWriter::create(path, w.header());
  ASSERT_TRUE(writer.ok());
  const std::vector<Vec3> xb = moved(w.blob, 0.0, 1.0);
  const std::vector<Vec3> xs = moved(w.sheet, 0.0, 1.0);
  const std::vector<BodyState> good{{xb, {}}, {xs, {}}};
  ASSERT_TRUE(writer->write_frame(0.0, w.robot.vertices, {}, good));
  const std::vector<BodyState> one{{xb, {}}};
  EXPECT_FALSE(writer->write_frame(0.1, w.robot.vertices, {}, one));
  const Result<std::size_t> closed = writer->close();
  ASSERT_FALSE(closed.ok());
  EXPECT_NE(closed.diagnostics().front().message.find("1 soft obstacles for 2"), std::string::npos)
      << closed.diagnostics().front().message;
  Result<FrameLogReader> reader = FrameLogReader::open(path);
  ASSERT_TRUE(reader.ok());
  LoggedFrame frame;
  EXPECT_TRUE(reader->next(frame).value());
  EXPECT_FALSE(reader->next(frame).value());
}

TEST(SoftObstacleFrameLog, AFaceOutsideAnObstaclesNodesIsRefusedByTheWriter) {
  const World w;
  FrameLogHeader h = w.header();
  h.soft_obstacles[1].faces.push_back({0, 1, static_cast<std::int32_t>(w.sheet.vertices.size())});
  const Result<FrameLogWriter> writer =
      FrameLogWriter::create((scratch("bad_face") / kFrameLogFileName).string(), h);
  ASSERT_FALSE(writer.ok());
  EXPECT_NE(writer.diagnostics().front().message.find("soft obstacle curtain"), std::string::npos)
      << writer.diagnostics().front().message;
}

// The bytes the version-1 writer wrote (before soft obstacles): header and one frame of a
// triangle's three nodes.
std::vector<std::uint8_t> version_one_log() {
  std::vector<std::uint8_t> out;
  const auto put = [&out](const void* p, std::size_t n) {
    const auto* b = static_cast<const std::uint8_t*>(p);
    out.insert(out.end(), b, b + n);
  };
  const auto u32 = [&put](std::uint32_t v) { put(&v, 4); };
  const auto f32 = [&put](float v) { put(&v, 4); };
  const auto f64 = [&put](double v) { put(&v, 8); };
  put("SPFRAMES", 8);
  u32(1);
  const std::string scene = "/old/scene.yaml";
  u32(static_cast<std::uint32_t>(scene.size()));
  put(scene.data(), scene.size());
  f64(25.0);
  f64(0.3);
  u32(3);  // nodes
  u32(1);  // faces
  u32(0);
  u32(1);
  u32(2);
  out.push_back('F');
  u32(8 + 16 * 3);
  f64(0.04);
  for (const float v : {0.0F, 1.0F, 2.0F, 3.0F, 4.0F, 5.0F, 6.0F, 7.0F, 8.5F}) f32(v);
  for (const float v : {0.1F, 0.2F, 0.3F}) f32(v);
  return out;
}

TEST(SoftObstacleFrameLog, AVersionOneLogStillReadsWithNoSoftObstacles) {
  const fs::path dir = scratch("version_one");
  const std::string path = (dir / kFrameLogFileName).string();
  const std::vector<std::uint8_t> bytes = version_one_log();
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
  Result<FrameLogReader> reader = FrameLogReader::open(path);
  ASSERT_TRUE(reader.ok()) << reader.diagnostics().front().to_string();
  EXPECT_EQ(reader->header().version, 1U);
  EXPECT_EQ(reader->header().scene_path, "/old/scene.yaml");
  EXPECT_EQ(reader->header().node_count, 3U);
  EXPECT_TRUE(reader->header().soft_obstacles.empty());
  LoggedFrame frame;
  ASSERT_TRUE(reader->next(frame).value());
  EXPECT_EQ(frame.time, 0.04);
  EXPECT_EQ(frame.positions[2], (Vec3{6.0, 7.0, 8.5}));
  EXPECT_EQ(frame.node_strain[1], 0.2F);
  EXPECT_TRUE(frame.soft_obstacles.empty());
  EXPECT_FALSE(reader->next(frame).value());
}

TEST(SoftObstacleFrameLog, AVersionFourLogIsRefusedByName) {
  std::vector<std::uint8_t> bytes = version_one_log();
  const std::uint32_t four = 4;  // newer than this build (3: a volumetric body)
  std::memcpy(bytes.data() + 8, &four, 4);
  const fs::path path = scratch("version_four") / kFrameLogFileName;
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
  const Result<FrameLogReader> reader = FrameLogReader::open(path.string());
  ASSERT_FALSE(reader.ok());
  EXPECT_NE(reader.diagnostics().front().message.find("version 4 is not supported"),
            std::string::npos);
}

TEST(SoftObstacleFrameLog, AWorldWithoutSoftObstaclesIsStillLoggedAsVersionOneByteForByte) {
  const fs::path dir = scratch("still_version_one");
  const std::string path = (dir / kFrameLogFileName).string();
  FrameLogHeader h;
  h.scene_path = "/old/scene.yaml";
  h.fps = 25.0;
  h.strain_limit = 0.3;
  h.node_count = 3;
  h.faces = {{0, 1, 2}};
  {
    Result<FrameLogWriter> writer = FrameLogWriter::create(path, h);
    ASSERT_TRUE(writer.ok());
    const std::vector<Vec3> x{{0, 1, 2}, {3, 4, 5}, {6, 7, 8.5}};
    const std::vector<double> strain{0.1F, 0.2F, 0.3F};
    ASSERT_TRUE(writer->write_frame(0.04, x, strain));
    ASSERT_TRUE(writer->close().ok());
  }
  std::ifstream in(path, std::ios::binary);
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), {});
  const std::vector<std::uint8_t> old = version_one_log();
  ASSERT_EQ(bytes.size(), old.size());
  EXPECT_EQ(std::memcmp(bytes.data(), old.data(), old.size()), 0);
}

TEST(SoftObstacleFrameLog, AHeaderClaimingMoreObstaclesThanTheFileHoldsIsCorrupt) {
  const World w;
  const fs::path dir = scratch("corrupt_count");
  const std::string path = (dir / kFrameLogFileName).string();
  const FrameLogHeader h = w.header();
  {
    Result<FrameLogWriter> writer = FrameLogWriter::create(path, h);
    ASSERT_TRUE(writer.ok());
    ASSERT_TRUE(writer->close().ok());
  }
  // The obstacle count follows the robot's faces: magic, version, path, fps, limit, #V, #F, faces.
  const std::size_t at = 8 + 4 + 4 + h.scene_path.size() + 8 + 8 + 4 + 4 + 12 * h.faces.size();
  std::fstream file(path, std::ios::binary | std::ios::in | std::ios::out);
  file.seekp(static_cast<std::streamoff>(at));
  const std::uint32_t huge = 4'000'000'000U;
  file.write(reinterpret_cast<const char*>(&huge), 4);
  file.close();
  const Result<FrameLogReader> reader = FrameLogReader::open(path);
  ASSERT_FALSE(reader.ok());
  EXPECT_NE(reader.diagnostics().front().message.find("4000000000 soft obstacles"),
            std::string::npos)
      << reader.diagnostics().front().message;
}

// ---- the renderer ----

RenderOptions bare_options() {
  RenderOptions o;
  o.draw_grid = false;
  o.draw_bounds = false;
  return o;
}

std::size_t foreground_pixels(const Image& image, const Rgb& background) {
  std::size_t n = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      if (!is_background(image.at(x, y), background)) ++n;
  return n;
}

// The mean hue of the pixels in the columns [x0, x1) that are not background.
double mean_hue(const Image& image, int x0, int x1, const Rgb& background) {
  double sum = 0.0;
  int n = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = x0; x < x1; ++x) {
      const Rgba8 p = image.at(x, y);
      if (is_background(p, background)) continue;
      sum += hue_deg(p.r / 255.0, p.g / 255.0, p.b / 255.0);
      ++n;
    }
  }
  return n > 0 ? sum / n : -1.0;
}

TEST(SoftObstacleRenderer, AnObstacleAddsItsPixelsAndLeavingItOutRemovesThem) {
  SOFTPLAN_GL_CONTEXT_OR_SKIP(gl, kWidth, kHeight);
  const Scene scene = empty_scene();
  Result<Renderer> renderer = Renderer::create(*gl, scene, bare_options());
  ASSERT_TRUE(renderer.ok());
  TriMesh robot = make_icosphere(2, 0.3);
  translate_mesh(robot, {-1.0, 0.0, 0.0});
  TriMesh blob = make_icosphere(2, 0.4);
  translate_mesh(blob, {1.0, 0.0, 0.0});
  const std::vector<double> rest(blob.vertices.size(), 0.0);
  const BodyView body{robot.vertices, robot.faces, {}};
  const Rgb bg = RenderOptions{}.background;
  const std::size_t alone = foreground_pixels(renderer->render(body), bg);
  const std::vector<BodyView> obstacles{{blob.vertices, blob.faces, rest}};
  renderer->set_soft_obstacles(obstacles);
  const Image with = renderer->render(body);
  const std::size_t both = foreground_pixels(with, bg);
  // The blob's disc: radius 0.4 at 5 m with a 45° field of view over 120 rows is ≈ 11.6 px, so
  // ≈ 420 pixels; centred 29 px right of the middle, where the robot is not.
  EXPECT_GT(both, alone + 300) << alone << " -> " << both;
  EXPECT_TRUE(is_background(with.at(kWidth / 2 + 32, kHeight / 2 + 25), bg));
  EXPECT_FALSE(is_background(with.at(kWidth / 2 + 32, kHeight / 2), bg));
  renderer->set_soft_obstacles({});
  EXPECT_EQ(foreground_pixels(renderer->render(body), bg), alone);
}

TEST(SoftObstacleRenderer, AStretchedObstacleTurnsFromTheRestColourTowardsTheLimitColour) {
  SOFTPLAN_GL_CONTEXT_OR_SKIP(gl, kWidth, kHeight);
  const Scene scene = empty_scene();  // strain limit 0.5
  Result<Renderer> renderer = Renderer::create(*gl, scene, bare_options());
  ASSERT_TRUE(renderer.ok());
  TriMesh blob = make_icosphere(2, 0.5);
  const Rgb bg = RenderOptions{}.background;
  const std::vector<double> rest(blob.vertices.size(), 0.0);
  const std::vector<double> stretched(blob.vertices.size(), 0.5);
  renderer->set_soft_obstacles(std::vector<BodyView>{{blob.vertices, blob.faces, rest}});
  const double rest_hue = mean_hue(renderer->render(BodyView{}), 0, kWidth, bg);
  renderer->set_soft_obstacles(std::vector<BodyView>{{blob.vertices, blob.faces, stretched}});
  const double limit_hue = mean_hue(renderer->render(BodyView{}), 0, kWidth, bg);
  // strain_colour(0): a mid blue (hue ≈ 230°); at the limit: a red (hue < 20°).
  EXPECT_GT(rest_hue, 200.0);
  EXPECT_LT(limit_hue, 30.0);
}

TEST(SoftObstacleRenderer, ASheetIsDrawnFromEitherSide) {
  SOFTPLAN_GL_CONTEXT_OR_SKIP(gl, kWidth, kHeight);
  const Scene scene = empty_scene();
  Result<Renderer> renderer = Renderer::create(*gl, scene, bare_options());
  ASSERT_TRUE(renderer.ok());
  const Rgb bg = RenderOptions{}.background;
  TriMesh sheet = make_sheet(1.0, 1.0, 4);  // faces +z, towards the camera
  TriMesh turned = sheet;
  for (Face& f : turned.faces) std::swap(f[1], f[2]);  // faces −z, away from it
  renderer->set_soft_obstacles(std::vector<BodyView>{{sheet.vertices, sheet.faces, {}}});
  const std::size_t front = foreground_pixels(renderer->render(BodyView{}), bg);
  renderer->set_soft_obstacles(std::vector<BodyView>{{turned.vertices, turned.faces, {}}});
  const std::size_t back = foreground_pixels(renderer->render(BodyView{}), bg);
  // A 1 m square at 5 m: ≈ 29 px a side.
  EXPECT_GT(front, 600U);
  EXPECT_EQ(back, front);
}

// ---- the recorder ----

TEST(SoftObstacleRecorder, TheLogAndThePngsHoldTheObstaclesItIsGiven) {
  SOFTPLAN_GL_CONTEXT_OR_SKIP(gl, kWidth, kHeight);
  Scene scene = empty_scene();
  scene.render.fps = 10.0;
  Result<Renderer> renderer = Renderer::create(*gl, scene, bare_options());
  ASSERT_TRUE(renderer.ok());
  TriMesh robot = make_icosphere(1, 0.3);
  translate_mesh(robot, {-1.0, 0.0, 0.0});
  TriMesh blob = make_icosphere(2, 0.4);
  translate_mesh(blob, {1.0, 0.0, 0.0});
  const fs::path dir = scratch("recorder");
  RecorderOptions options;
  options.output_dir = dir.string();
  options.annotate = false;
  options.soft_obstacles.push_back(
      {"blob", static_cast<std::uint32_t>(blob.vertices.size()), blob.faces});
  Result<std::unique_ptr<FrameRecorder>> rec =
      FrameRecorder::create(scene, robot.faces, robot.vertices.size(), &renderer.value(), options);
  ASSERT_TRUE(rec.ok()) << rec.diagnostics().front().to_string();
  const std::vector<double> strain(blob.vertices.size(), 0.25);
  std::vector<Vec3> away = blob.vertices;
  for (Vec3& p : away) p = p + Vec3{0.0, 10.0, 0.0};  // out of the picture
  ASSERT_TRUE(rec.value()->record_now(0.0, robot.vertices, {}, nullptr, nullptr,
                                      std::vector<BodyState>{{blob.vertices, strain}}));
  ASSERT_TRUE(rec.value()->record_now(0.1, robot.vertices, {}, nullptr, nullptr,
                                      std::vector<BodyState>{{away, strain}}));
  ASSERT_TRUE(rec.value()->finish().ok());
  const Rgb bg = RenderOptions{}.background;
  Result<Image> shown = read_png((dir / "frames" / frame_file_name(0)).string());
  Result<Image> gone = read_png((dir / "frames" / frame_file_name(1)).string());
  ASSERT_TRUE(shown.ok() && gone.ok());
  EXPECT_GT(foreground_pixels(shown.value(), bg), foreground_pixels(gone.value(), bg) + 300);
  Result<FrameLogReader> log = FrameLogReader::open((dir / kFrameLogFileName).string());
  ASSERT_TRUE(log.ok());
  ASSERT_EQ(log->header().soft_obstacles.size(), 1U);
  EXPECT_EQ(log->header().soft_obstacles[0].name, "blob");
  LoggedFrame frame;
  ASSERT_TRUE(log->next(frame).value());
  ASSERT_EQ(frame.soft_obstacles.size(), 1U);
  EXPECT_TRUE(stored_as_float(frame.soft_obstacles[0].positions[5], blob.vertices[5]));
  EXPECT_EQ(frame.soft_obstacles[0].node_strain[5], 0.25);
  ASSERT_TRUE(log->next(frame).value());
  EXPECT_TRUE(stored_as_float(frame.soft_obstacles[0].positions[5], away[5]));
}

// ---- the GLB ----

TEST(SoftObstacleGlb, EachObstacleIsItsOwnMeshWithAMorphTargetPerFrameAndAnAnimationChannel) {
  const World w;
  const FrameLogHeader header = w.header();
  std::vector<LoggedFrame> frames(3);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const double t = 0.1 * static_cast<double>(k);
    frames[k].time = t;
    frames[k].positions = moved(w.robot, t, 0.0);
    frames[k].node_strain = strains(w.robot.vertices.size(), t);
    frames[k].soft_obstacles.push_back({moved(w.blob, t, 1.0), strains(w.blob.vertices.size(), t)});
    frames[k].soft_obstacles.push_back(
        {moved(w.sheet, t, -1.0), std::vector<double>(w.sheet.vertices.size(), 0.0)});
  }
  const Scene scene = empty_scene();
  Camera camera;
  camera.position = {0, 0, 5};
  Result<std::vector<std::uint8_t>> glb =
      export_run_glb(scene, header, frames, nullptr, camera, 4.0 / 3.0);
  ASSERT_TRUE(glb.ok()) << glb.diagnostics().front().to_string();
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string error;
  std::string warning;
  ASSERT_TRUE(loader.LoadBinaryFromMemory(&model, &error, &warning, glb->data(),
                                          static_cast<unsigned>(glb->size())))
      << error;
  const auto mesh_named = [&model](const std::string& name) -> const tinygltf::Mesh* {
    for (const tinygltf::Mesh& m : model.meshes)
      if (m.name == name) return &m;
    return nullptr;
  };
  const std::pair<std::string, std::size_t> expected[] = {
      {"body", w.robot.vertices.size()},
      {"soft obstacle blob", w.blob.vertices.size()},
      {"soft obstacle curtain", w.sheet.vertices.size()}};
  for (const auto& [name, nodes] : expected) {
    const tinygltf::Mesh* mesh = mesh_named(name);
    ASSERT_NE(mesh, nullptr) << name;
    const tinygltf::Primitive& prim = mesh->primitives.at(0);
    EXPECT_EQ(model.accessors.at(prim.attributes.at("POSITION")).count, nodes) << name;
    EXPECT_EQ(prim.targets.size(), frames.size()) << name;
    EXPECT_EQ(mesh->extras.Get("softplan_frame_colors").ArrayLen(), frames.size()) << name;
  }
  // The sheet's last frame: its first node moved as the frames say (the morph target holds the
  // displacement from the first frame).
  const tinygltf::Mesh* curtain = mesh_named("soft obstacle curtain");
  ASSERT_NE(curtain, nullptr);
  const tinygltf::Primitive& sheet = curtain->primitives.at(0);
  const tinygltf::Accessor& last = model.accessors.at(sheet.targets.back().at("POSITION"));
  const tinygltf::BufferView& view = model.bufferViews.at(last.bufferView);
  float d[3];
  std::memcpy(d, model.buffers[0].data.data() + view.byteOffset + last.byteOffset, sizeof d);
  EXPECT_FLOAT_EQ(d[0], static_cast<float>(0.1 * 0.2));
  EXPECT_FLOAT_EQ(d[2], static_cast<float>(0.2 / 3.0));
  // One weights channel per body in the one animation.
  ASSERT_EQ(model.animations.size(), 1U);
  int weight_channels = 0;
  for (const tinygltf::AnimationChannel& c : model.animations[0].channels)
    if (c.target_path == "weights") ++weight_channels;
  EXPECT_EQ(weight_channels, 3);
}

}  // namespace
}  // namespace softplan::render
