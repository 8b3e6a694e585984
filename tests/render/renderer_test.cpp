// Pixel tests of the renderer: what lands where in a known scene, depth order, strain colours.
// Small images (160×120) keep them fast under the sanitizers.

#include "softplan/render/renderer.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "geometry/generators.hpp"
#include "render/gl_test_support.hpp"

namespace softplan::render {
namespace {

using testing::empty_scene;
using testing::hue_deg;
using testing::is_background;

constexpr int kWidth = 160;
constexpr int kHeight = 120;

RenderOptions bare_options() {
  RenderOptions o;
  o.draw_grid = false;
  o.draw_bounds = false;
  return o;
}

struct Body {
  TriMesh mesh;
  std::vector<double> strain;
};

Body ball(const Vec3& centre, double radius, double strain = 0.0) {
  Body b;
  b.mesh = make_icosphere(3, radius);
  translate_mesh(b.mesh, centre);
  b.strain.assign(b.mesh.vertices.size(), strain);
  return b;
}

BodyView view_of(const Body& b) { return {b.mesh.vertices, b.mesh.faces, b.strain}; }

Obstacle box_at(const Vec3& centre, double half) {
  Obstacle o;
  o.kind = ObstacleKind::kBox;
  o.center = centre;
  o.half_extents = {half, half, half};
  return o;
}

Obstacle sphere_at(const Vec3& centre, double radius) {
  Obstacle o;
  o.kind = ObstacleKind::kSphere;
  o.center = centre;
  o.radius = radius;
  return o;
}

// The sphere's silhouette radius in pixels: a sphere of radius r at distance d subtends the half
// angle asin(r / d); the vertical field of view maps tan(fov/2) to height/2 pixels.
double silhouette_radius_px(double r, double d, double fov_deg, int height) {
  const double half_angle = std::asin(r / d);
  return std::tan(half_angle) / std::tan(0.5 * fov_deg * std::numbers::pi / 180.0) * 0.5 * height;
}

TEST(Renderer, BodyPixelsLieInsideItsProjectionAndBackgroundElsewhere) {
  SOFTPLAN_GL_CONTEXT_OR_SKIP(gl, kWidth, kHeight);
  const Scene scene = empty_scene();
  Result<Renderer> renderer = Renderer::create(*gl, scene, bare_options());
  ASSERT_TRUE(renderer.ok()) << renderer.diagnostics().front().to_string();
  // Off centre, so that a flipped axis or a mirrored image is caught.
  const Vec3 centre{0.8, 0.4, 0.0};
  const double radius = 0.5;
  const Body body = ball(centre, radius);
  // Through PNG and back: the pixels checked are those a user gets in the file.
  Result<std::vector<std::uint8_t>> png = encode_png(renderer->render(view_of(body)));
  ASSERT_TRUE(png.ok());
  Result<Image> decoded = decode_png(png.value());
  ASSERT_TRUE(decoded.ok());
  const Image& image = decoded.value();
  ASSERT_EQ(image.width, kWidth);
  ASSERT_EQ(image.height, kHeight);

  const PixelPosition c = project_to_pixel(renderer->camera(), kWidth, kHeight, centre);
  ASSERT_TRUE(c.visible);
  // The centre lands right of and above the image centre (x right, y down).
  EXPECT_GT(c.x, kWidth / 2.0);
  EXPECT_LT(c.y, kHeight / 2.0);
  const double distance = norm(centre - scene.render.camera.position);
  const double r_px = silhouette_radius_px(radius, distance, 45.0, kHeight);
  ASSERT_GT(r_px, 8.0);  // big enough to be a meaningful test

  // The icosphere's polygon lies inside the true sphere (inscribed to within 1 − cos of half an
  // edge angle, < 1 %) and perspective stretches it by < 5 % off-axis: 0.85 and 1.15 bound it.
  const Rgb bg = RenderOptions{}.background;
  int inside = 0;
  int inside_body = 0;
  int outside = 0;
  int outside_background = 0;
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      const double d = std::hypot(x + 0.5 - c.x, y + 0.5 - c.y);
      const bool bg_pixel = is_background(image.at(x, y), bg);
      if (d < 0.85 * r_px) {
        ++inside;
        inside_body += bg_pixel ? 0 : 1;
      } else if (d > 1.15 * r_px) {
        ++outside;
        outside_background += bg_pixel ? 1 : 0;
      }
    }
  }
  EXPECT_GT(inside, 200);
  EXPECT_EQ(inside_body, inside);
  EXPECT_EQ(outside_background, outside);
}

// A flat-coloured solid's hue at the image centre.
double centre_hue(const Image& image) {
  const Rgba8 p = image.at(image.width / 2, image.height / 2);
  return hue_deg(p.r, p.g, p.b);
}

TEST(Renderer, SphereBehindBoxIsHidden) {
  SOFTPLAN_GL_CONTEXT_OR_SKIP(gl, kWidth, kHeight);
  const double box_hue = hue_deg(Palette::kBox.r, Palette::kBox.g, Palette::kBox.b);
  const double sphere_hue = hue_deg(Palette::kSphere.r, Palette::kSphere.g, Palette::kSphere.b);
  ASSERT_GT(std::abs(box_hue - sphere_hue), 60.0);  // the colours tell the two apart

  auto render_scene = [&](std::vector<Obstacle> obstacles) {
    Scene scene = empty_scene();
    scene.obstacles = std::move(obstacles);
    Result<Renderer> renderer = Renderer::create(*gl, scene, bare_options());
    EXPECT_TRUE(renderer.ok());
    return renderer->render(BodyView{});
  };
  // The sphere (at z = −1, bigger than the box's shadow would need) alone is seen at the centre.
  const Image sphere_alone = render_scene({sphere_at({0, 0, -1}, 0.6)});
  EXPECT_NEAR(centre_hue(sphere_alone), sphere_hue, 8.0);
  // Box in front (z = +1), listed after the sphere and before it: the box is seen either way.
  const Image box_front = render_scene({sphere_at({0, 0, -1}, 0.6), box_at({0, 0, 1}, 0.5)});
  EXPECT_NEAR(centre_hue(box_front), box_hue, 8.0);
  const Image box_front_reordered =
      render_scene({box_at({0, 0, 1}, 0.5), sphere_at({0, 0, -1}, 0.6)});
  EXPECT_NEAR(centre_hue(box_front_reordered), box_hue, 8.0);
  // And swapped in depth, the sphere wins.
  const Image sphere_front = render_scene({box_at({0, 0, -1}, 0.5), sphere_at({0, 0, 1}, 0.3)});
  EXPECT_NEAR(centre_hue(sphere_front), sphere_hue, 8.0);
}

TEST(Renderer, UnstretchedBodyShowsTheRestColourAndStretchedOneIsHotter) {
  SOFTPLAN_GL_CONTEXT_OR_SKIP(gl, kWidth, kHeight);
  const Scene scene = empty_scene();
  Result<Renderer> renderer = Renderer::create(*gl, scene, bare_options());
  ASSERT_TRUE(renderer.ok());
  const double limit = scene.constraints.max_spring_strain;
  auto centre_pixel = [&](double strain) {
    const Body body = ball({0, 0, 0}, 0.6, strain);
    const Image image = renderer->render(view_of(body));
    return image.at(kWidth / 2, kHeight / 2);
  };
  // Lighting scales the colour and adds a little white highlight: compare chromaticity (the
  // colour divided by its sum) and hue, both unchanged by the scale.
  auto chroma = [](double r, double g, double b) {
    const double s = r + g + b;
    return std::array<double, 3>{r / s, g / s, b / s};
  };
  const Rgb rest = strain_colour(0.0, limit);
  const Rgba8 at_rest = centre_pixel(0.0);
  const auto expected = chroma(rest.r, rest.g, rest.b);
  const auto measured = chroma(at_rest.r, at_rest.g, at_rest.b);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(measured[i], expected[i], 0.03) << "channel " << i;

  const Rgba8 half = centre_pixel(0.5 * limit);
  const Rgba8 full = centre_pixel(limit);
  const Rgba8 over = centre_pixel(3.0 * limit);
  const double h_rest = hue_deg(at_rest.r, at_rest.g, at_rest.b);
  const double h_half = hue_deg(half.r, half.g, half.b);
  const double h_full = hue_deg(full.r, full.g, full.b);
  EXPECT_GT(h_rest, 200.0);  // blue
  EXPECT_LT(h_full, 30.0);   // red
  EXPECT_GT(h_rest, h_half + 40.0);
  EXPECT_GT(h_half, h_full + 40.0);
  EXPECT_EQ(full.r, over.r);  // beyond the limit: clamped to the limit colour
  EXPECT_GT(full.r, full.b + 100);
  // Compression is shown as rest.
  const Rgba8 compressed = centre_pixel(-0.2);
  EXPECT_EQ(compressed.b, at_rest.b);
}

TEST(Renderer, ObstaclesGridAndBoundsAreDrawnInTheAutomaticView) {
  SOFTPLAN_GL_CONTEXT_OR_SKIP(gl, 200, 150);
  Scene scene;
  scene.world.bounds = {{-2, 0, -2}, {2, 2, 2}};
  Obstacle floor;
  floor.kind = ObstacleKind::kPlane;
  floor.normal = {0, 1, 0};
  floor.offset = 0.0;
  scene.obstacles = {floor, box_at({1, 0.5, 0}, 0.5), sphere_at({-1, 0.5, 0}, 0.5)};
  Result<Renderer> renderer = Renderer::create(*gl, scene, RenderOptions{});
  ASSERT_TRUE(renderer.ok());
  const Image image = renderer->render(BodyView{});
  // Each obstacle's centre projects onto a pixel of its own hue (the default view sees both).
  for (const Obstacle& o : {scene.obstacles[1], scene.obstacles[2]}) {
    const PixelPosition p = project_to_pixel(renderer->camera(), 200, 150, o.center);
    ASSERT_TRUE(p.visible);
    const Rgba8 px = image.at(static_cast<int>(p.x), static_cast<int>(p.y));
    const Rgb ref = o.kind == ObstacleKind::kBox ? Palette::kBox : Palette::kSphere;
    EXPECT_NEAR(hue_deg(px.r, px.g, px.b), hue_deg(ref.r, ref.g, ref.b), 10.0);
  }
  // Every corner of the bounds is in view, and the floor covers the bottom centre of the image.
  for (int i = 0; i < 8; ++i) {
    const Vec3 corner{(i & 1) ? 2.0 : -2.0, (i & 2) ? 2.0 : 0.0, (i & 4) ? 2.0 : -2.0};
    EXPECT_TRUE(project_to_pixel(renderer->camera(), 200, 150, corner).visible) << i;
  }
  const PixelPosition floor_point = project_to_pixel(renderer->camera(), 200, 150, {0, 0, 1.8});
  ASSERT_TRUE(floor_point.visible);
  const Rgba8 f = image.at(static_cast<int>(floor_point.x), static_cast<int>(floor_point.y));
  EXPECT_FALSE(testing::is_background(f, RenderOptions{}.background));
}

TEST(Renderer, OverlayDrawsMilestonesPathAndActiveSphere) {
  SOFTPLAN_GL_CONTEXT_OR_SKIP(gl, kWidth, kHeight);
  Scene scene = empty_scene();
  RenderOptions options = bare_options();
  options.milestone_radius = 0.15;
  options.overlay_radius =
      -1.0;  // the whole roadmap (the default keeps only what is near the path)
  Result<Renderer> renderer = Renderer::create(*gl, scene, options);
  ASSERT_TRUE(renderer.ok());
  RoadmapOverlay overlay;
  overlay.milestones = {{-1.2, -0.8, 0}, {1.2, -0.8, 0}, {0, 1.0, 0}};
  overlay.links = {{0, 1}, {1, 2}};
  overlay.removed_links = {{0, 2}};
  overlay.path = {{-1.2, -0.8, 0}, {1.2, -0.8, 0}, {1.2, 1.0, 0}};
  overlay.active = Vec3{1.2, -0.8, 0};  // the body follows the segment path[0] -> path[1]
  const Image with = renderer->render(BodyView{}, &overlay);
  auto pixel_at = [&](const Image& img, const Vec3& p) {
    const PixelPosition q = project_to_pixel(renderer->camera(), kWidth, kHeight, p);
    return img.at(static_cast<int>(q.x), static_cast<int>(q.y));
  };
  const double green = hue_deg(Palette::kMilestone.r, Palette::kMilestone.g, Palette::kMilestone.b);
  const double yellow = hue_deg(Palette::kActive.r, Palette::kActive.g, Palette::kActive.b);
  // Milestones 0 and 1 carry the path line through their centres: look just above them.
  const Rgba8 m0 = pixel_at(with, overlay.milestones[0] + Vec3{0, 0.08, 0});
  EXPECT_NEAR(hue_deg(m0.r, m0.g, m0.b), green, 10.0);
  const Rgba8 m2 = pixel_at(with, overlay.milestones[2]);
  EXPECT_NEAR(hue_deg(m2.r, m2.g, m2.b), green, 10.0);
  const Rgba8 active = pixel_at(with, *overlay.active + Vec3{0.15, -0.05, 0});
  EXPECT_NEAR(hue_deg(active.r, active.g, active.b), yellow, 10.0);
  // The removed link's midpoint is red, the path's midpoint orange, and both vanish without the
  // overlay.
  const Rgba8 removed = pixel_at(with, {-0.6, 0.1, 0});
  EXPECT_GT(removed.r, removed.g + 80);
  // The active segment is the boldest line, in the active milestone's yellow; the rest of the
  // path orange.
  const Rgba8 segment = pixel_at(with, {0, -0.8, 0});
  EXPECT_NEAR(hue_deg(segment.r, segment.g, segment.b), yellow, 10.0);
  const Rgba8 path = pixel_at(with, {1.2, 0.1, 0});
  EXPECT_NEAR(hue_deg(path.r, path.g, path.b), hue_deg(1.0, 0.5, 0.0), 10.0);
  const Image without = renderer->render(BodyView{}, nullptr);
  EXPECT_TRUE(is_background(pixel_at(without, {0, -0.8, 0}), options.background));
  EXPECT_TRUE(is_background(pixel_at(without, overlay.milestones[0]), options.background));
}

// By default only the roadmap near the path is drawn: a milestone far from it is left out.
TEST(Renderer, TheRoadmapFarFromThePathIsLeftOut) {
  SOFTPLAN_GL_CONTEXT_OR_SKIP(gl, kWidth, kHeight);
  Scene scene = empty_scene();
  RenderOptions options = bare_options();
  options.milestone_radius = 0.15;
  Result<Renderer> renderer = Renderer::create(*gl, scene, options);
  ASSERT_TRUE(renderer.ok());
  RoadmapOverlay overlay;
  overlay.milestones = {{-1.2, -0.8, 0}, {1.2, -0.8, 0}, {0, 1.0, 0}};
  overlay.path = {{-1.2, -0.8, 0}, {1.2, -0.8, 0}};
  const Image image = renderer->render(BodyView{}, &overlay);
  const PixelPosition far = project_to_pixel(renderer->camera(), kWidth, kHeight, {0, 1.0, 0});
  EXPECT_TRUE(is_background(image.at(static_cast<int>(far.x), static_cast<int>(far.y)),
                            options.background));
  const PixelPosition near =
      project_to_pixel(renderer->camera(), kWidth, kHeight, {-1.2, -0.8 + 0.08, 0});
  EXPECT_FALSE(is_background(image.at(static_cast<int>(near.x), static_cast<int>(near.y)),
                             options.background));
}

// Translucent obstacles let the body show through a wall in front of it.
TEST(Renderer, TranslucentObstaclesShowTheBodyBehindThem) {
  SOFTPLAN_GL_CONTEXT_OR_SKIP(gl, kWidth, kHeight);
  Scene scene = empty_scene();
  scene.obstacles = {box_at({0, 0, 1.5}, 0.6)};  // between the camera (z = 5) and the ball
  const Body body = ball({0, 0, 0}, 0.5, 0.0);
  auto centre = [&](bool translucent) {
    RenderOptions options = bare_options();
    options.translucent_obstacles = translucent;
    Result<Renderer> renderer = Renderer::create(*gl, scene, options);
    EXPECT_TRUE(renderer.ok());
    const Image image = renderer->render(view_of(body));
    return image.at(kWidth / 2, kHeight / 2);
  };
  const Rgba8 opaque = centre(false);
  const Rgba8 seen_through = centre(true);
  const Rgb rest = strain_colour(0.0, 0.5);  // the ball's blue
  EXPECT_NEAR(hue_deg(opaque.r, opaque.g, opaque.b),
              hue_deg(Palette::kBox.r, Palette::kBox.g, Palette::kBox.b), 10.0);
  EXPECT_GT(seen_through.b, opaque.b + 30) << "the blue ball shows through";
  EXPECT_LT(std::abs(hue_deg(seen_through.r, seen_through.g, seen_through.b) -
                     hue_deg(rest.r, rest.g, rest.b)),
            std::abs(hue_deg(opaque.r, opaque.g, opaque.b) - hue_deg(rest.r, rest.g, rest.b)));
}

// render.camera: follow keeps the body where it was in the picture as it moves; the fixed
// camera sees it move.
TEST(Renderer, AFollowingCameraKeepsTheBodyInPlace) {
  SOFTPLAN_GL_CONTEXT_OR_SKIP(gl, kWidth, kHeight);
  // Where the body's centre lands in the picture: the mean column and row of its blue pixels.
  auto body_centre_px = [](const Image& image) {
    double sx = 0.0;
    double sy = 0.0;
    int n = 0;
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x) {
        const Rgba8 p = image.at(x, y);
        if (p.b > p.r + 60 && p.b > p.g + 40) {
          sx += x;
          sy += y;
          ++n;
        }
      }
    return std::array<double, 3>{n > 0 ? sx / n : -1.0, n > 0 ? sy / n : -1.0, double(n)};
  };
  for (const bool follow : {false, true}) {
    Scene scene = empty_scene(3.0);
    scene.render.camera.automatic = true;
    scene.render.camera.follow = follow;
    Result<Renderer> renderer = Renderer::create(*gl, scene, bare_options());
    ASSERT_TRUE(renderer.ok());
    const auto first = body_centre_px(renderer->render(view_of(ball({-1.0, 0, 0}, 0.4))));
    const auto moved = body_centre_px(renderer->render(view_of(ball({1.0, 0.5, 0}, 0.4))));
    ASSERT_GT(first[2], 50.0);
    ASSERT_GT(moved[2], 50.0);
    const double shift = std::hypot(moved[0] - first[0], moved[1] - first[1]);
    if (follow) {
      EXPECT_LT(shift, 1.5) << "the camera moved with the body";
    } else {
      EXPECT_GT(shift, 20.0) << "a fixed camera sees the body move";
    }
  }
}

TEST(Renderer, ResizedContextGivesTheRequestedSize) {
  SOFTPLAN_GL_CONTEXT_OR_SKIP(gl, 64, 48);
  Result<Renderer> renderer = Renderer::create(*gl, empty_scene(), RenderOptions{});
  ASSERT_TRUE(renderer.ok());
  const Image image = renderer->render(BodyView{});
  EXPECT_EQ(image.width, 64);
  EXPECT_EQ(image.height, 48);
  EXPECT_EQ(image.rgba.size(), std::size_t{64 * 48 * 4});
}

TEST(Renderer, FacesWithIndicesOutOfRangeAreSkippedNotRead) {
  SOFTPLAN_GL_CONTEXT_OR_SKIP(gl, kWidth, kHeight);
  Result<Renderer> renderer = Renderer::create(*gl, empty_scene(), bare_options());
  ASSERT_TRUE(renderer.ok());
  const std::vector<Vec3> positions{{-1, -1, 0}, {1, -1, 0}, {0, 1, 0}};
  const std::vector<Face> faces{{0, 1, 2}, {0, 1, 7}, {-1, 1, 2}};
  const Image image = renderer->render(BodyView{positions, faces, {}});
  // The valid triangle is drawn (its centroid is not background).
  const PixelPosition c = project_to_pixel(renderer->camera(), kWidth, kHeight, {0, -1.0 / 3, 0});
  EXPECT_FALSE(is_background(image.at(static_cast<int>(c.x), static_cast<int>(c.y)),
                             RenderOptions{}.background));
}

}  // namespace
}  // namespace softplan::render
