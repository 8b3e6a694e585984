// The camera checks: a camera that cannot show a picture (at its target, looking
// along its up vector, not finite, beyond single precision) is a located error at render.camera,
// from camera_problem / checked_scene_camera and from Renderer::create, never a blank frame.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "render/gl_test_support.hpp"
#include "softplan/render/camera.hpp"
#include "softplan/render/renderer.hpp"

namespace softplan::render {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

Camera good_camera() {
  Camera camera;
  camera.position = {3, 2, 5};
  camera.target = {0, 0, 0};
  camera.up = {0, 1, 0};
  fit_clip_planes(camera, Aabb{{-1, -1, -1}, {1, 1, 1}});
  return camera;
}

Scene scene_with_camera(const Vec3& position, const Vec3& target, bool automatic = false) {
  Scene scene;
  scene.source_path = "camera.yaml";
  scene.render.camera.automatic = automatic;
  scene.render.camera.position = position;
  scene.render.camera.target = target;
  return scene;
}

TEST(CameraCheck, AGoodCameraHasNoProblem) {
  EXPECT_EQ(camera_problem(good_camera()), std::nullopt);
  Scene scene;  // the default: automatic framing from (6, 4, 8)
  Result<Camera> automatic = checked_scene_camera(scene, 4.0 / 3.0);
  ASSERT_TRUE(automatic.ok()) << automatic.diagnostics().front().to_string();
  Result<Camera> fixed = checked_scene_camera(scene_with_camera({1, 2, 3}, {0, 1, 0}), 1.5);
  ASSERT_TRUE(fixed.ok()) << fixed.diagnostics().front().to_string();
  EXPECT_EQ(fixed->position, (Vec3{1, 2, 3}));
}

TEST(CameraCheck, PositionAtTheTargetIsAnError) {
  Camera camera = good_camera();
  camera.target = camera.position;
  const std::optional<std::string> problem = camera_problem(camera);
  ASSERT_TRUE(problem.has_value());
  EXPECT_TRUE(contains(*problem, "equals its target")) << *problem;

  Result<Camera> fixed = checked_scene_camera(scene_with_camera({1, 1, 1}, {1, 1, 1}), 1.0);
  ASSERT_FALSE(fixed.ok());
  const Diagnostic& d = fixed.diagnostics().front();
  EXPECT_EQ(d.key, "render.camera");
  EXPECT_EQ(d.where.file, "camera.yaml");
  EXPECT_TRUE(contains(d.message, "[1, 1, 1] equals its target")) << d.message;
  // Automatic framing has no direction to frame from either.
  Result<Camera> automatic =
      checked_scene_camera(scene_with_camera({1, 1, 1}, {1, 1, 1}, true), 1.0);
  ASSERT_FALSE(automatic.ok());
  EXPECT_TRUE(contains(automatic.diagnostics().front().message, "no direction to frame"));
}

TEST(CameraCheck, AViewAlongTheUpVectorIsAllowed) {
  // Straight down with gravity along -y (a top-down view): camera_basis picks the picture's up.
  EXPECT_TRUE(checked_scene_camera(scene_with_camera({0, 10, 0}, {0, 0, 0}), 1.0).ok());
  EXPECT_TRUE(checked_scene_camera(scene_with_camera({0, -1, 0}, {0, 5, 0}), 1.0).ok());
  EXPECT_TRUE(checked_scene_camera(scene_with_camera({0, 9, 0}, {0, 1, 0}, true), 1.0).ok());
}

TEST(CameraCheck, NanOrInfAnywhereIsAnError) {
  for (const Vec3& bad : {Vec3{kNan, 0, 0}, Vec3{0, kInf, 0}, Vec3{0, 0, -kInf}}) {
    Result<Camera> position = checked_scene_camera(scene_with_camera(bad, {0, 0, 0}), 1.0);
    ASSERT_FALSE(position.ok());
    EXPECT_TRUE(contains(position.diagnostics().front().message, "not finite"));
    Result<Camera> target = checked_scene_camera(scene_with_camera({1, 2, 3}, bad), 1.0);
    ASSERT_FALSE(target.ok());
    EXPECT_TRUE(contains(target.diagnostics().front().message, "not finite"));
    EXPECT_FALSE(checked_scene_camera(scene_with_camera(bad, {0, 0, 0}, true), 1.0).ok());
  }
  Scene fov = scene_with_camera({1, 2, 3}, {0, 0, 0});
  fov.render.camera.fov_deg = kNan;
  EXPECT_FALSE(checked_scene_camera(fov, 1.0).ok());
  fov.render.camera.fov_deg = 180.0;
  EXPECT_FALSE(checked_scene_camera(fov, 1.0).ok());
  EXPECT_FALSE(checked_scene_camera(scene_with_camera({1, 2, 3}, {0, 0, 0}), kNan).ok());
  EXPECT_FALSE(checked_scene_camera(scene_with_camera({1, 2, 3}, {0, 0, 0}), 0.0).ok());
  // Automatic framing of bounds that are not finite.
  Scene bounds;
  bounds.world.bounds = Aabb{{-kInf, 0, 0}, {1, 1, 1}};
  EXPECT_FALSE(checked_scene_camera(bounds, 1.0).ok());
  bounds.world.bounds = Aabb{{kNan, 0, 0}, {1, 1, 1}};
  EXPECT_FALSE(checked_scene_camera(bounds, 1.0).ok());

  Camera camera = good_camera();
  camera.near_plane = kNan;
  EXPECT_TRUE(camera_problem(camera).has_value());
  camera = good_camera();
  camera.far_plane = camera.near_plane;
  EXPECT_TRUE(camera_problem(camera).has_value());
}

TEST(CameraCheck, CoordinatesBeyondSinglePrecisionAreAnError) {
  Result<Camera> far = checked_scene_camera(scene_with_camera({1e39, 0, 0}, {0, 0, 0}), 1.0);
  ASSERT_FALSE(far.ok());
  EXPECT_TRUE(contains(far.diagnostics().front().message, "single precision"))
      << far.diagnostics().front().message;
  Result<Camera> farther = checked_scene_camera(scene_with_camera({1e300, 0, 0}, {0, 0, 0}), 1.0);
  EXPECT_FALSE(farther.ok());
}

TEST(CameraCheck, RendererRefusesABadCameraAtRenderCamera) {
  SOFTPLAN_GL_CONTEXT_OR_SKIP(gl, 32, 24);
  Scene scene = scene_with_camera({0, 1, 0}, {0, 1, 0});  // at its target: no view direction
  Result<Renderer> from_scene = Renderer::create(*gl, scene, RenderOptions{});
  ASSERT_FALSE(from_scene.ok());
  EXPECT_EQ(from_scene.diagnostics().front().key, "render.camera");

  RenderOptions options;
  Camera camera = good_camera();
  camera.position = {kNan, 0, 0};
  options.camera = camera;
  Result<Renderer> explicit_camera = Renderer::create(*gl, Scene{}, options);
  ASSERT_FALSE(explicit_camera.ok());
  EXPECT_EQ(explicit_camera.diagnostics().front().key, "render.camera");

  options.camera = good_camera();
  EXPECT_TRUE(Renderer::create(*gl, Scene{}, options).ok());
}

}  // namespace
}  // namespace softplan::render
