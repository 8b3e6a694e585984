// `softplan run --frames` colours a volumetric body's surface by the max principal strain of the
// element each boundary face bounds (RunFrames, run::surface_strain), judged with a test-double
// simulator holding a tet_box whose +x end is stretched by hand (no simulation): the faces of the
// most-strained elements are drawn in the limit's colour (constraints.max_principal_strain), the
// unstrained end in the rest colour, and the frame log says what the strain measures.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "app/run_frames.hpp"
#include "geometry/tet_generators.hpp"
#include "geometry/tet_topology.hpp"
#include "reliability/cli_runner.hpp"
#include "run/surface_strain.hpp"
#include "sim/soft_body_model.hpp"
#include "softplan/render/camera.hpp"
#include "softplan/render/frame_log.hpp"
#include "softplan/render/frame_recorder.hpp"
#include "softplan/render/image.hpp"
#include "softplan/run/step_record.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan {
namespace {

namespace fs = std::filesystem;

// A simulator that does not simulate: the body where the test puts it.
class StillBody final : public Simulator {
 public:
  explicit StillBody(SoftBodyModel body) : body_(std::move(body)) {
    x_ = body_.rest_positions;
    v_.assign(x_.size(), Vec3{});
  }
  std::vector<Vec3>& positions_to_set() { return x_; }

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
    return {"the still body keeps no snapshots"};
  }
  [[nodiscard]] const StepStats& last_stats() const override { return stats_; }
  [[nodiscard]] const SimStatus& status() const override { return status_; }

 private:
  SoftBodyModel body_;
  std::vector<Vec3> x_;
  std::vector<Vec3> v_;
  double time_ = 0.0;
  std::int64_t steps_ = 0;
  StepStats stats_;
  SimStatus status_;
};

constexpr double kHalf = 0.3;          // m, the box's half size
constexpr double kStrainLimit = 0.5;   // constraints.max_principal_strain
constexpr double kSpringLimit = 50.0;  // far away: colouring by it would show rest everywhere

// A 0.6 m tet_box (4 cells a side) seen from +z, with a material: a volumetric body.
Scene tet_scene() {
  Scene scene;
  scene.source_path = "<test>";
  scene.world.bounds = {{-2, -2, -2}, {2, 2, 2}};
  scene.world.gravity = {0, 0, 0};
  scene.body.material = MaterialSettings{};
  scene.body.tet_mesh = make_tet_box({2 * kHalf, 2 * kHalf, 2 * kHalf}, 4);
  scene.body.mesh = tet_surface_mesh(scene.body.tet_mesh);
  scene.render.width = 320;
  scene.render.height = 240;
  scene.render.fps = 10.0;
  scene.render.camera.automatic = false;
  scene.render.camera.position = {0, 0, 2.5};
  scene.render.camera.target = {0, 0, 0};
  scene.constraints.max_spring_strain = kSpringLimit;
  scene.constraints.max_principal_strain = kStrainLimit;
  return scene;
}

// The last column of cells (x ≥ 0.15 m) stretched along x by the strain limit: its elements at
// F = diag(1.5, 1, 1), every other element at rest.
void stretch_last_column(std::vector<Vec3>& x) {
  for (Vec3& p : x) {
    if (p.x > 0.5 * kHalf + 1e-9) p.x = 0.5 * kHalf + (p.x - 0.5 * kHalf) * (1.0 + kStrainLimit);
  }
}

struct Recorded {
  fs::path dir;
  bool ok = false;
};

// One frame of `sim` through RunFrames into a fresh folder.
Recorded record_one(const std::string& name, const Scene& scene, const StillBody& sim) {
  Recorded out;
  out.dir = reliability::fresh_out_dir("volumetric_frames_" + name);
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

// The centroid of the +z-facing boundary face (at x) of an element whose strain is `strain`
// (within 1e-9) and whose face centroid lies in x ∈ [x_min, x_max]; false when there is none.
bool top_face_centroid(const SoftBodyModel& model, const std::vector<Vec3>& x,
                       const run::SurfaceStrain& strain, double want, double x_min, double x_max,
                       Vec3& centroid) {
  for (std::size_t f = 0; f < model.faces.size(); ++f) {
    const Face& face = model.faces[f];
    const Vec3 a = x[face[0]];
    const Vec3 b = x[face[1]];
    const Vec3 c = x[face[2]];
    const Vec3 mid = (a + b + c) / 3.0;
    if (cross(b - a, c - a).z <= 0.0 || mid.x < x_min || mid.x > x_max) continue;
    if (std::abs(strain.face[f] - want) > 1e-9) continue;
    centroid = mid;
    return true;
  }
  return false;
}

render::Rgba8 pixel_at(const render::Image& image, const Scene& scene, const Vec3& point) {
  const render::Camera camera =
      render::scene_camera(scene, static_cast<double>(scene.render.width) / scene.render.height);
  const render::PixelPosition p =
      render::project_to_pixel(camera, scene.render.width, scene.render.height, point);
  EXPECT_TRUE(p.visible);
  return image.at(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y)));
}

TEST(VolumetricFrames, TheMostStrainedElementsFacesGetTheLimitColour) {
  const Scene scene = tet_scene();
  StillBody sim(build_volumetric_model(scene.body.tet_mesh, scene.body));
  stretch_last_column(sim.positions_to_set());
  const std::vector<Vec3> x = sim.positions_to_set();
  const run::SurfaceStrain strain = run::surface_strain(sim.model(), x);
  ASSERT_EQ(strain.element.size(), sim.model().tets.size());
  ASSERT_EQ(strain.face.size(), sim.model().faces.size());
  EXPECT_NEAR(strain.reading.max_principal_strain, kStrainLimit, 1e-9);

  const Recorded made = record_one("stretched", scene, sim);
  ASSERT_TRUE(made.ok);
  Result<render::Image> image =
      render::read_png((made.dir / "frames" / render::frame_file_name(0)).string());
  ASSERT_TRUE(image.ok());
  // A face of a most-strained element (the stretched column, x in [0.15, 0.45] m) and one of the
  // far end's elements (x < −0.15 m: all its corners on unstrained faces only).
  Vec3 hot;
  Vec3 cold;
  ASSERT_TRUE(top_face_centroid(sim.model(), x, strain, kStrainLimit, 0.2, 0.4, hot));
  ASSERT_TRUE(top_face_centroid(sim.model(), x, strain, 0.0, -0.3, -0.17, cold));
  const render::Rgba8 h = pixel_at(image.value(), scene, hot);
  const render::Rgba8 c = pixel_at(image.value(), scene, cold);
  // The limit colour is (0.85, 0.23, 0.06) and rest (0.29, 0.35, 0.87), before lighting.
  EXPECT_GT(static_cast<int>(h.r) - static_cast<int>(h.b), 80)
      << "stretched: red " << int{h.r} << " blue " << int{h.b};
  EXPECT_GT(static_cast<int>(c.b) - static_cast<int>(c.r), 80)
      << "at rest: red " << int{c.r} << " blue " << int{c.b};
}

TEST(VolumetricFrames, TheLogKeepsPrincipalStrainAndItsLimit) {
  const Scene scene = tet_scene();
  StillBody sim(build_volumetric_model(scene.body.tet_mesh, scene.body));
  stretch_last_column(sim.positions_to_set());
  const Recorded made = record_one("log", scene, sim);
  ASSERT_TRUE(made.ok);
  Result<render::FrameLogReader> log =
      render::FrameLogReader::open((made.dir / render::kFrameLogFileName).string());
  ASSERT_TRUE(log.ok()) << log.diagnostics().front().to_string();
  EXPECT_EQ(log->header().version, 3U);
  EXPECT_EQ(log->header().strain_measure, render::StrainMeasure::kPrincipal);
  EXPECT_DOUBLE_EQ(log->header().strain_limit, kStrainLimit);
  EXPECT_EQ(log->header().faces, sim.model().faces);
  render::LoggedFrame frame;
  ASSERT_TRUE(log->next(frame).value());
  ASSERT_EQ(frame.node_strain.size(), sim.model().node_count());
  const std::vector<Vec3>& x = sim.positions_to_set();
  const auto node_at = [&x](const Vec3& p) {
    for (std::size_t i = 0; i < x.size(); ++i)
      if (norm(x[i] - p) < 1e-9) return i;
    ADD_FAILURE() << "no node at " << p.x << " " << p.y << " " << p.z;
    return std::size_t{0};
  };
  const double end = 0.5 * kHalf + 0.5 * kHalf * (1.0 + kStrainLimit);  // the stretched end's x
  // A corner of the stretched end, and one of the far end (float32 in the log).
  EXPECT_NEAR(frame.node_strain[node_at({end, kHalf, kHalf})], kStrainLimit, 1e-6);
  EXPECT_NEAR(frame.node_strain[node_at({-kHalf, kHalf, kHalf})], 0.0, 1e-9);
  // Inside the stretched column but on no boundary face: no colour of its own.
  EXPECT_EQ(frame.node_strain[node_at({0.5 * kHalf, 0.0, 0.0})], 0.0);
  // On the top face where the stretched column begins: its faces' strain.
  EXPECT_NEAR(frame.node_strain[node_at({0.5 * kHalf, 0.0, kHalf})], kStrainLimit, 1e-6);
  ASSERT_TRUE(frame.status.has_value());
  EXPECT_NEAR(frame.status->max_strain, kStrainLimit, 1e-9);
}

TEST(VolumetricFrames, TheSceneSaysWhatTheColoursMeasure) {
  Scene scene = tet_scene();
  scene.body.material.reset();
  EXPECT_EQ(render::strain_measure_of(scene), render::StrainMeasure::kSpring);
  EXPECT_DOUBLE_EQ(render::strain_limit_of(scene), kSpringLimit);
  scene.body.material = MaterialSettings{};
  EXPECT_EQ(render::strain_measure_of(scene), render::StrainMeasure::kPrincipal);
  EXPECT_DOUBLE_EQ(render::strain_limit_of(scene), kStrainLimit);
}

}  // namespace
}  // namespace softplan
