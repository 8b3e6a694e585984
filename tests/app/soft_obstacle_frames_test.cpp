// `softplan run --frames` draws and logs every soft obstacle the simulator steps (RunFrames),
// judged with a test-double simulator that holds a body and soft obstacles at known positions:
// the obstacles' pixels are in the PNG, their strain (from their own springs) colours them, and
// the frame log keeps each obstacle's name, faces, positions and strains.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "app/run_frames.hpp"
#include "geometry/generators.hpp"
#include "reliability/cli_runner.hpp"
#include "sim/soft_body_model.hpp"
#include "softplan/render/frame_log.hpp"
#include "softplan/render/frame_recorder.hpp"
#include "softplan/render/image.hpp"
#include "softplan/run/step_record.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan {
namespace {

namespace fs = std::filesystem;

// A simulator that does not simulate: a body and soft obstacles where the test puts them.
class StillWorld final : public Simulator {
 public:
  StillWorld(SoftBodyModel body, std::vector<SoftBodyModel> obstacles)
      : body_(std::move(body)), obstacles_(std::move(obstacles)) {
    x_ = body_.rest_positions;
    v_.assign(x_.size(), Vec3{});
    for (const SoftBodyModel& m : obstacles_) {
      obstacle_x_.push_back(m.rest_positions);
      obstacle_v_.emplace_back(m.rest_positions.size());
    }
  }
  std::vector<Vec3>& obstacle_positions(std::size_t i) { return obstacle_x_[i]; }

  [[nodiscard]] std::string_view backend_name() const override { return "still"; }
  [[nodiscard]] const SoftBodyModel& model() const override { return body_; }
  const SimStatus& step(double dt) override {
    time_ += dt;
    ++steps_;
    return status_;
  }
  [[nodiscard]] std::span<const Vec3> positions() const override { return x_; }
  [[nodiscard]] std::span<const Vec3> velocities() const override { return v_; }
  [[nodiscard]] double time() const override { return time_; }
  [[nodiscard]] std::int64_t step_count() const override { return steps_; }
  void set_external_forces(std::span<const Vec3> /*forces*/) override {}
  void drive_node(std::int32_t /*node*/, const Vec3& /*target*/, const Vec3& /*v*/) override {}
  void release_driven_node() override {}
  [[nodiscard]] SimSnapshot snapshot() const override { return {}; }
  [[nodiscard]] SnapshotCheck restore(const SimSnapshot& /*snapshot*/) override {
    return {"the still world keeps no snapshots"};
  }
  [[nodiscard]] const StepStats& last_stats() const override { return stats_; }
  [[nodiscard]] const SimStatus& status() const override { return status_; }
  [[nodiscard]] std::size_t soft_obstacle_count() const override { return obstacles_.size(); }
  [[nodiscard]] const SoftBodyModel* soft_obstacle_model(std::size_t i) const override {
    return i < obstacles_.size() ? &obstacles_[i] : nullptr;
  }
  [[nodiscard]] std::span<const Vec3> soft_obstacle_positions(std::size_t i) const override {
    return i < obstacle_x_.size() ? std::span<const Vec3>(obstacle_x_[i]) : std::span<const Vec3>();
  }
  [[nodiscard]] std::span<const Vec3> soft_obstacle_velocities(std::size_t i) const override {
    return i < obstacle_v_.size() ? std::span<const Vec3>(obstacle_v_[i]) : std::span<const Vec3>();
  }

 private:
  SoftBodyModel body_;
  std::vector<SoftBodyModel> obstacles_;
  std::vector<Vec3> x_;
  std::vector<Vec3> v_;
  std::vector<std::vector<Vec3>> obstacle_x_;
  std::vector<std::vector<Vec3>> obstacle_v_;
  double time_ = 0.0;
  std::int64_t steps_ = 0;
  StepStats stats_;
  SimStatus status_;
};

// A world seen from +z: the body on the left, the soft obstacle (a blob, or a sheet) on the right.
Scene still_scene() {
  Scene scene;
  scene.source_path = "<test>";
  scene.world.bounds = {{-2, -2, -2}, {2, 2, 2}};
  scene.world.gravity = {0, 0, 0};
  scene.body.mass = 1.0;
  scene.body.stiffness = 100.0;
  scene.body.gas_amount = 0.0;
  scene.render.width = 160;
  scene.render.height = 120;
  scene.render.fps = 10.0;
  scene.render.camera.automatic = false;
  scene.render.camera.position = {0, 0, 5};
  scene.render.camera.target = {0, 0, 0};
  scene.constraints.max_spring_strain = 0.5;
  return scene;
}

SoftBodyModel model_of(TriMesh mesh, const Vec3& at, const BodySettings& settings) {
  translate_mesh(mesh, at);
  return build_soft_body_model(mesh, settings);
}

// The pixels of the right half (where the obstacle is) that differ from the same frame without
// it, and their mean red minus blue (the strain colour map runs from blue at rest to red at the
// limit).
struct RightHalf {
  std::size_t pixels = 0;
  double red_minus_blue = 0.0;
};
RightHalf right_half(const fs::path& png, const fs::path& reference) {
  Result<render::Image> image = render::read_png(png.string());
  Result<render::Image> alone = render::read_png(reference.string());
  EXPECT_TRUE(image.ok() && alone.ok()) << png;
  RightHalf out;
  if (!image.ok() || !alone.ok()) return out;
  double sum = 0.0;
  for (int y = 0; y < image->height; ++y) {
    for (int x = image->width / 2 + 8; x < image->width; ++x) {
      const render::Rgba8 p = image->at(x, y);
      const render::Rgba8 q = alone->at(x, y);
      if (std::abs(p.r - q.r) + std::abs(p.g - q.g) + std::abs(p.b - q.b) <= 6) continue;
      ++out.pixels;
      sum += static_cast<double>(p.r) - static_cast<double>(p.b);
    }
  }
  if (out.pixels > 0) out.red_minus_blue = sum / static_cast<double>(out.pixels);
  return out;
}

// Whether `got` is `want` stored as float32, coordinate by coordinate.
bool stored_as_float(const Vec3& got, const Vec3& want) {
  const float x = static_cast<float>(want.x);
  const float y = static_cast<float>(want.y);
  const float z = static_cast<float>(want.z);
  return got.x == static_cast<double>(x) && got.y == static_cast<double>(y) &&
         got.z == static_cast<double>(z);
}

struct Recorded {
  fs::path dir;
  bool ok = false;
};

// One frame of `sim` through RunFrames into a fresh folder.
Recorded record_one(const std::string& name, const Scene& scene, const StillWorld& sim) {
  Recorded out;
  out.dir = reliability::fresh_out_dir("soft_obstacle_frames_" + name);
  app::FrameOptions options;
  options.hud = false;
  Result<std::unique_ptr<app::RunFrames>> frames =
      app::RunFrames::create(scene, sim.model(), sim, out.dir.string(), options);
  if (!frames.ok()) {
    ADD_FAILURE() << frames.diagnostics().front().to_string();
    return out;
  }
  run::StepRecord record;
  record.sim = &sim;
  record.time = 0.0;
  frames.value()->on_step(record);
  Result<std::string> done = frames.value()->finish();
  EXPECT_TRUE(done.ok()) << (done.ok() ? "" : done.diagnostics().front().to_string());
  out.ok = done.ok();
  return out;
}

TEST(SoftObstacleFrames, TheObstacleIsInTheFrameAndItsStrainColoursIt) {
  const Scene scene = still_scene();
  SoftBodyModel body = model_of(make_icosphere(1, 0.3), {-1.0, 0.0, 0.0}, scene.body);
  SoftBodyModel blob = model_of(make_icosphere(2, 0.45), {1.0, 0.0, 0.0}, scene.body);
  const StillWorld alone(body, {});
  const Recorded without = record_one("alone", scene, alone);
  StillWorld world(body, {blob});
  const Recorded rest = record_one("rest", scene, world);
  // Stretched 30 % about its centre: every spring at 0.3, 60 % of the limit.
  for (Vec3& p : world.obstacle_positions(0))
    p = Vec3{1.0, 0.0, 0.0} + 1.3 * (p - Vec3{1.0, 0.0, 0.0});
  const Recorded stretched = record_one("stretched", scene, world);
  ASSERT_TRUE(without.ok && rest.ok && stretched.ok);
  const std::string png = render::frame_file_name(0);
  const fs::path reference = without.dir / "frames" / png;
  const RightHalf b = right_half(rest.dir / "frames" / png, reference);
  const RightHalf c = right_half(stretched.dir / "frames" / png, reference);
  // The blob: 0.45 m at 5 m over 120 rows at 45° is a disc of ≈ 13 px radius, ≈ 500 pixels.
  EXPECT_GT(b.pixels, 400U);
  EXPECT_GT(c.pixels, b.pixels);  // bigger
  EXPECT_LT(b.red_minus_blue, -50.0) << "at rest: blue";
  EXPECT_GT(c.red_minus_blue, b.red_minus_blue + 50.0) << "stretched: towards red";

  // The log keeps the obstacle: its name, faces and (float32) positions, its spring strain.
  Result<render::FrameLogReader> log =
      render::FrameLogReader::open((stretched.dir / render::kFrameLogFileName).string());
  ASSERT_TRUE(log.ok());
  ASSERT_EQ(log->header().soft_obstacles.size(), 1U);
  EXPECT_EQ(log->header().soft_obstacles[0].name, "soft obstacle 0");  // no scene item: numbered
  EXPECT_EQ(log->header().soft_obstacles[0].faces, blob.faces);
  render::LoggedFrame frame;
  ASSERT_TRUE(log->next(frame).value());
  ASSERT_EQ(frame.soft_obstacles.size(), 1U);
  const Vec3 p = world.obstacle_positions(0)[7];
  EXPECT_TRUE(stored_as_float(frame.soft_obstacles[0].positions[7], p));
  EXPECT_NEAR(frame.soft_obstacles[0].node_strain[7], 0.3, 1e-6);
}

TEST(SoftObstacleFrames, TheLogNamesEachObstacleAsTheSceneDoes) {
  Scene scene = still_scene();
  SoftObstacle curtain;
  curtain.name = "curtain";
  scene.soft_obstacles.push_back(curtain);
  const SoftBodyModel body = model_of(make_icosphere(1, 0.3), {-1.0, 0.0, 0.0}, scene.body);
  const SoftBodyModel sheet = model_of(make_sheet(0.8, 0.8, 4), {1.0, 0.0, 0.0}, scene.body);
  const StillWorld world(body, {sheet});
  const Recorded made = record_one("named", scene, world);
  ASSERT_TRUE(made.ok);
  Result<render::FrameLogReader> log =
      render::FrameLogReader::open((made.dir / render::kFrameLogFileName).string());
  ASSERT_TRUE(log.ok());
  ASSERT_EQ(log->header().soft_obstacles.size(), 1U);
  EXPECT_EQ(log->header().soft_obstacles[0].name, "curtain");
  EXPECT_EQ(log->header().soft_obstacles[0].node_count, sheet.node_count());
  // The sheet, seen face on, covers its ≈ 23 × 23 px.
  const StillWorld alone(body, {});
  const Recorded without = record_one("named_alone", scene, alone);
  ASSERT_TRUE(without.ok);
  const std::string png = render::frame_file_name(0);
  EXPECT_GT(right_half(made.dir / "frames" / png, without.dir / "frames" / png).pixels, 400U);
}

TEST(SoftObstacleFrames, NodeStrainOfAStretchedBodyIsItsSpringStrain) {
  const Scene scene = still_scene();
  const SoftBodyModel blob = model_of(make_icosphere(1, 0.5), {}, scene.body);
  std::vector<Vec3> x = blob.rest_positions;
  for (const double s : app::node_strain_of(blob, x)) EXPECT_NEAR(s, 0.0, 1e-12);
  for (Vec3& p : x) p = 1.2 * p;
  for (const double s : app::node_strain_of(blob, x)) EXPECT_NEAR(s, 0.2, 1e-12);
}

}  // namespace
}  // namespace softplan
