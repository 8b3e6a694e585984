#include "softplan/render/camera.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace softplan::render {
namespace {

TEST(Camera, TargetProjectsToTheImageCentre) {
  Camera camera;
  camera.position = {3, 2, 5};
  camera.target = {0.5, -0.2, 0.1};
  const PixelPosition p = project_to_pixel(camera, 320, 240, camera.target);
  ASSERT_TRUE(p.visible);
  EXPECT_NEAR(p.x, 160.0, 1e-9);
  EXPECT_NEAR(p.y, 120.0, 1e-9);
  // A point above the target is higher in the image (smaller y); behind the camera is invisible.
  EXPECT_LT(project_to_pixel(camera, 320, 240, camera.target + Vec3{0, 0.5, 0}).y, 120.0);
  EXPECT_FALSE(project_to_pixel(camera, 320, 240, camera.position + Vec3{3, 2, 5}).visible);
}

TEST(Camera, FramingShowsEveryCornerOfTheBoundsAndFillsTheView) {
  const Aabb box{{-5, -1, -3}, {5, 4, 3}};
  for (const double aspect : {4.0 / 3.0, 16.0 / 9.0, 0.5}) {
    const int width = static_cast<int>(240 * aspect);
    const Camera camera = frame_box(box, {-6, -4, -8}, {0, 1, 0}, 45.0, width / 240.0, 0.05);
    double widest = 0.0;
    for (int i = 0; i < 8; ++i) {
      const Vec3 c{(i & 1) ? box.max.x : box.min.x, (i & 2) ? box.max.y : box.min.y,
                   (i & 4) ? box.max.z : box.min.z};
      const PixelPosition p = project_to_pixel(camera, width, 240, c);
      EXPECT_TRUE(p.visible) << "corner " << i << " aspect " << aspect;
      widest = std::max(
          {widest, std::abs(p.x - width / 2.0) / (width / 2.0), std::abs(p.y - 120.0) / 120.0});
    }
    // Tight: the outermost corner sits at the margin (1 / 1.05 of the half-size).
    EXPECT_NEAR(widest, 1.0 / 1.05, 0.01) << "aspect " << aspect;
  }
}

TEST(Camera, SceneCameraIsAutomaticByDefaultAndExplicitOnRequest) {
  Scene scene;
  const Camera automatic = scene_camera(scene, 4.0 / 3.0);
  EXPECT_NEAR(automatic.target.x, 0.0, 1e-12);
  // Along the default direction (6, 4, 8) from the bounds' centre.
  const Vec3 d = normalized(automatic.position - automatic.target);
  EXPECT_NEAR(dot(d, normalized(Vec3{6, 4, 8})), 1.0, 1e-9);
  scene.render.camera.automatic = false;
  scene.render.camera.position = {1, 2, 3};
  scene.render.camera.target = {0, 1, 0};
  const Camera fixed = scene_camera(scene, 4.0 / 3.0);
  EXPECT_EQ(fixed.position, (Vec3{1, 2, 3}));
  EXPECT_EQ(fixed.target, (Vec3{0, 1, 0}));
  EXPECT_LT(fixed.near_plane, fixed.far_plane);
  EXPECT_GT(fixed.near_plane, 0.0);
}

TEST(Camera, LookingStraightDownStillHasAnUpVector) {
  Camera camera;
  camera.position = {0, 10, 0};
  camera.target = {0, 0, 0};
  const PixelPosition p = project_to_pixel(camera, 100, 100, {0.5, 0, 0.5});
  EXPECT_TRUE(p.visible);
  EXPECT_TRUE(std::isfinite(p.x) && std::isfinite(p.y));
  for (const float v : view_matrix(camera)) EXPECT_TRUE(std::isfinite(v));
}

}  // namespace
}  // namespace softplan::render
