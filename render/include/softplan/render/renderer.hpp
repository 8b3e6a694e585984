#pragma once
// Renderer: draws one frame of a run — the soft body smooth-shaded and coloured by strain, the
// obstacles, a ground grid, the world bounds and optionally the roadmap overlay — into the current
// GlContext, and returns the picture. It depends only on geometry and scene types: the caller
// hands it plain arrays.
//
//   GlContext& gl = ...;                 // create_offscreen_context(w, h), owned by the caller
//   Result<Renderer> r = Renderer::create(gl, scene, RenderOptions{});
//   Image img = r->render(BodyView{positions, faces, node_strain}, &overlay);
//
// The static scene (obstacles, grid, bounds) is uploaded once by create(); render() re-uploads
// only the body's vertices and the overlay; set_soft_obstacles() the soft obstacles'. All calls
// must come from the thread on which the context is current.

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "softplan/base/result.hpp"
#include "softplan/geometry/tri_mesh.hpp"
#include "softplan/render/camera.hpp"
#include "softplan/render/colormap.hpp"
#include "softplan/render/gl_context.hpp"
#include "softplan/render/image.hpp"
#include "softplan/scene/scene.hpp"

namespace softplan::render {

// One state of the soft body.
struct BodyView {
  std::span<const Vec3> positions;      // #V by 3, m
  std::span<const Face> faces;          // #F by 3, outward (CCW from outside)
  std::span<const double> node_strain;  // #V spring strain per node (node_strain_from_springs),
                                        // or empty: drawn at rest colour
};

// A body's state without its (constant) faces: what is recorded and logged each frame.
struct BodyState {
  std::span<const Vec3> positions;      // #V by 3, m
  std::span<const double> node_strain;  // #V, or empty: drawn at rest colour
};

// The planner's picture (the original report's screenshots): what the follower is doing on the
// roadmap.
struct RoadmapOverlay {
  std::vector<Vec3> milestones;     // #M, m: small green spheres
  std::vector<Edge> links;          // indices into milestones: grey-green lines
  std::vector<Edge> removed_links;  // links removed after a broken constraint: red lines
  std::vector<Vec3> path;           // the planned path as a polyline: thick orange
  std::optional<Vec3> active;       // the active milestone / attractor: a yellow sphere

  friend bool operator==(const RoadmapOverlay&, const RoadmapOverlay&) = default;
};

struct RenderOptions {
  // The picture has the context's size (create_offscreen_context(width, height)).
  std::optional<Camera> camera;  // default: scene_camera(scene, aspect)
  bool draw_grid = true;         // on the lowest up-facing plane, or the bottom of the bounds
  bool draw_bounds = true;       // the world bounds as a faint wire box
  bool draw_overlay = true;      // the RoadmapOverlay passed to render(), when there is one
  // Obstacles drawn at 35 % opacity over the body, so that a wall in front of it hides nothing.
  bool translucent_obstacles = false;
  // m: with a path, only milestones and links this close to it are drawn (removed links always):
  // the rest of a 2 800-milestone roadmap is clutter. 0: 6 % of the world's diagonal; < 0: all.
  double overlay_radius = 0.0;
  double milestone_radius = 0.0;  // m; 0 = 0.8 % of the bounds' diagonal
  Rgb background{0.96F, 0.96F, 0.97F};
};

// Flat colours of the scene's parts (before lighting), exposed for tests and the docs.
struct Palette {
  static constexpr Rgb kPlane{0.78F, 0.76F, 0.72F};
  static constexpr Rgb kBox{0.62F, 0.50F, 0.38F};
  static constexpr Rgb kSphere{0.45F, 0.62F, 0.45F};
  static constexpr Rgb kMesh{0.60F, 0.60F, 0.66F};
  static constexpr Rgb kGrid{0.32F, 0.32F, 0.36F};
  static constexpr Rgb kBounds{0.35F, 0.35F, 0.45F};
  static constexpr Rgb kMilestone{0.10F, 0.75F, 0.20F};
  static constexpr Rgb kLink{0.35F, 0.60F, 0.40F};
  static constexpr Rgb kRemovedLink{0.90F, 0.10F, 0.10F};
  static constexpr Rgb kPath{1.00F, 0.50F, 0.00F};
  static constexpr Rgb kActive{1.00F, 0.90F, 0.05F};
};

class Renderer {
 public:
  // Compiles the shaders and uploads the static scene. `context` must be current on this thread
  // and outlive the renderer. Errors: a shader that does not compile, a GL error while uploading.
  static Result<Renderer> create(GlContext& context, const Scene& scene, RenderOptions options);

  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;
  ~Renderer();

  // Draws the frame and returns it (the body may be empty: the scene alone).
  Image render(const BodyView& body, const RoadmapOverlay* overlay = nullptr);
  // Same, into `out` (resized as needed), so a caller can reuse one buffer per frame.
  void render_into(const BodyView& body, const RoadmapOverlay* overlay, Image& out);

  // The soft obstacles (scene order), drawn as given here from the next render on — each coloured
  // by its own node strain on the body's colour map and limit, lit from both sides; none until
  // called. The buffers are kept and refilled, so calling it every frame costs an upload.
  void set_soft_obstacles(std::span<const BodyView> bodies);

  // The moving obstacles (Obstacle::motion) are drawn where they are at `time` (s, the
  // simulator's clock) from the next render on; at 0 until called.
  void set_time(double time);

  [[nodiscard]] const Camera& camera() const;
  void set_camera(const Camera& camera);
  [[nodiscard]] int width() const;
  [[nodiscard]] int height() const;
  [[nodiscard]] double strain_limit() const;

  struct Impl;

 private:
  explicit Renderer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace softplan::render
