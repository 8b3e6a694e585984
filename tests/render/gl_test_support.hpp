#pragma once
// One GL context for the whole test binary (one per process is what llvmpipe supports well),
// made on first use. Tests that need it skip with the reason when it cannot be made — unless
// SOFTPLAN_REQUIRE_GL is set (CI and the project's machines), where that is a failure.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>

#include "geometry/generators.hpp"
#include "softplan/base/result.hpp"
#include "softplan/render/gl_context.hpp"
#include "softplan/render/image.hpp"
#include "softplan/render/renderer.hpp"
#include "softplan/scene/scene.hpp"

namespace softplan::render::testing {

struct SharedContext {
  std::unique_ptr<GlContext> context;
  std::string failure;
};

inline SharedContext& shared_context() {
  static SharedContext shared = [] {
    SharedContext s;
    Result<std::unique_ptr<GlContext>> made = create_offscreen_context(160, 120);
    if (made.ok()) {
      s.context = std::move(made.value());
    } else {
      for (const Diagnostic& d : made.diagnostics()) s.failure += d.to_string() + "\n";
    }
    return s;
  }();
  return shared;
}

// The context at the given size, or nullptr after recording a skip (or a failure when GL is
// required). Use as: GlContext* gl = context_or_skip(w, h); if (gl == nullptr) return;
#define SOFTPLAN_GL_CONTEXT_OR_SKIP(var, w, h)                                     \
  GlContext* var = ::softplan::render::testing::shared_context().context.get();    \
  if (var == nullptr) {                                                            \
    const std::string reason_ =                                                    \
        "no GL context: " + ::softplan::render::testing::shared_context().failure; \
    if (std::getenv("SOFTPLAN_REQUIRE_GL") != nullptr) FAIL() << reason_;          \
    GTEST_SKIP() << reason_;                                                       \
  }                                                                                \
  ASSERT_TRUE(var->resize(w, h))

// A scene with nothing in it but bounds, an explicit camera on +z looking at the origin.
inline Scene empty_scene(double half_size = 2.0) {
  Scene scene;
  scene.world.bounds = {{-half_size, -half_size, -half_size}, {half_size, half_size, half_size}};
  scene.render.camera.automatic = false;
  scene.render.camera.position = {0, 0, 5};
  scene.render.camera.target = {0, 0, 0};
  scene.render.camera.fov_deg = 45.0;
  scene.constraints.max_spring_strain = 0.5;
  return scene;
}

inline bool is_background(const Rgba8& p, const Rgb& bg) {
  auto near = [](std::uint8_t v, float ref) { return std::abs(v - ref * 255.0F) <= 2.0F; };
  return near(p.r, bg.r) && near(p.g, bg.g) && near(p.b, bg.b);
}

// Hue in degrees [0, 360): 240 blue, 120 green, 0 red.
inline double hue_deg(double r, double g, double b) {
  const double mx = std::max({r, g, b});
  const double mn = std::min({r, g, b});
  const double c = mx - mn;
  if (c <= 0.0) return 0.0;
  double h = 0.0;
  if (mx == r) {
    h = std::fmod((g - b) / c + 6.0, 6.0);
  } else if (mx == g) {
    h = (b - r) / c + 2.0;
  } else {
    h = (r - g) / c + 4.0;
  }
  return 60.0 * h;
}

}  // namespace softplan::render::testing
