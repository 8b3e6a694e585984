// The two GlContext implementations (gl_context.hpp): OSMesa and surfaceless EGL each render the
// same scene, and the pictures agree within a tolerance (both are Mesa's llvmpipe; they differ
// only where a line or an edge falls on a pixel's boundary). Both are installed by
// scripts/install-deps.sh, so a backend that cannot be made is a failure, not a skip.

#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <string>

#include "geometry/generators.hpp"
#include "softplan/render/gl_context.hpp"
#include "softplan/render/renderer.hpp"

namespace softplan::render {
namespace {

// A floor, a box, a sphere obstacle and a strained ball, in the automatic view, with grid and
// bounds: every kind of draw call the renderer makes.
Result<Image> render_with(GlBackend backend, std::string& description) {
  Result<std::unique_ptr<GlContext>> context = create_offscreen_context(200, 150, backend);
  if (!context.ok()) return Result<Image>::failure(context.diagnostics());
  description = context.value()->description();
  Scene scene;
  scene.world.bounds = {{-2, 0, -2}, {2, 2, 2}};
  Obstacle floor;
  floor.kind = ObstacleKind::kPlane;
  floor.normal = {0, 1, 0};
  Obstacle box;
  box.kind = ObstacleKind::kBox;
  box.center = {1, 0.5, 0};
  box.half_extents = {0.5, 0.5, 0.5};
  Obstacle sphere;
  sphere.kind = ObstacleKind::kSphere;
  sphere.center = {-1, 0.5, 0};
  sphere.radius = 0.5;
  scene.obstacles = {floor, box, sphere};
  Result<Renderer> renderer = Renderer::create(*context.value(), scene, RenderOptions{});
  if (!renderer.ok()) return Result<Image>::failure(renderer.diagnostics());
  TriMesh ball = make_icosphere(3, 0.4);
  translate_mesh(ball, {0, 1.2, 0.5});
  std::vector<double> strain(ball.vertices.size());
  for (std::size_t i = 0; i < strain.size(); ++i) strain[i] = 0.5 * ball.vertices[i].x + 0.2;
  return renderer->render(BodyView{ball.vertices, ball.faces, strain});
}

TEST(GlBackend, EachBackendMakesAContextThatSaysWhatItIs) {
  for (const auto& [backend, prefix] :
       {std::pair{GlBackend::kOsMesa, "OSMesa: "}, std::pair{GlBackend::kEgl, "EGL: "}}) {
    Result<std::unique_ptr<GlContext>> context = create_offscreen_context(64, 48, backend);
    ASSERT_TRUE(context.ok()) << kGlBackends.name(backend) << ": "
                              << context.diagnostics().front().to_string();
    const std::string description = context.value()->description();
    EXPECT_EQ(description.rfind(prefix, 0), 0U) << description;
    EXPECT_NE(description.find("Core Profile"), std::string::npos) << description;
    EXPECT_EQ(context.value()->finish().size(), 64U * 48U * 4U);
  }
  // auto takes OSMesa where it loads (Debian 12), so that pictures stay as they were.
  Result<std::unique_ptr<GlContext>> automatic = create_offscreen_context(8, 8);
  ASSERT_TRUE(automatic.ok());
  EXPECT_EQ(automatic.value()->description().rfind("OSMesa: ", 0), 0U);
}

TEST(GlBackend, OsMesaAndEglGiveTheSamePicture) {
  std::string osmesa_name;
  std::string egl_name;
  const Result<Image> osmesa = render_with(GlBackend::kOsMesa, osmesa_name);
  ASSERT_TRUE(osmesa.ok()) << osmesa.diagnostics().front().to_string();
  const Result<Image> egl = render_with(GlBackend::kEgl, egl_name);
  ASSERT_TRUE(egl.ok()) << egl.diagnostics().front().to_string();
  ASSERT_EQ(osmesa->width, egl->width);
  ASSERT_EQ(osmesa->height, egl->height);
  // Rows in the same order (EGL reads bottom-up; the context flips) and the same colours: a
  // pixel differs by more than 8 levels in a channel in at most 1 % of the picture.
  int differing = 0;
  double total = 0.0;
  for (std::size_t i = 0; i < osmesa->rgba.size(); i += 4) {
    int worst = 0;
    for (std::size_t c = 0; c < 3; ++c) {
      const int d = std::abs(int{osmesa->rgba[i + c]} - int{egl->rgba[i + c]});
      worst = std::max(worst, d);
      total += d;
    }
    differing += worst > 8 ? 1 : 0;
  }
  const int pixels = osmesa->width * osmesa->height;
  EXPECT_LE(differing, pixels / 100) << osmesa_name << " vs " << egl_name;
  EXPECT_LT(total / (3.0 * pixels), 1.0) << "mean difference per channel, of 255";
}

TEST(GlBackend, ABadSizeIsAnErrorForEveryBackend) {
  for (const GlBackend backend : {GlBackend::kAuto, GlBackend::kOsMesa, GlBackend::kEgl}) {
    const Result<std::unique_ptr<GlContext>> context = create_offscreen_context(0, 10, backend);
    ASSERT_FALSE(context.ok());
    EXPECT_NE(context.diagnostics().front().message.find("outside [1, 16384]"), std::string::npos);
  }
}

}  // namespace
}  // namespace softplan::render
