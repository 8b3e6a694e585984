#pragma once
// The virtual camera: a pin-hole looking from `position` at `target`, with a vertical field of
// view. Positions in metres, angles in degrees.

#include <array>
#include <optional>
#include <string>

#include "softplan/base/result.hpp"
#include "softplan/geometry/tri_mesh.hpp"
#include "softplan/geometry/vec3.hpp"
#include "softplan/scene/scene.hpp"

namespace softplan::render {

struct Camera {
  Vec3 position{6, 4, 8};
  Vec3 target{0, 0, 0};
  Vec3 up{0, 1, 0};          // approximate; re-orthogonalised against the view direction
  double fov_deg = 45.0;     // vertical, (0, 180)
  double near_plane = 0.01;  // m, set by fit_clip_planes
  double far_plane = 100.0;  // m
};

// The "up" of a scene: against gravity, or +y when there is none.
Vec3 scene_up(const Scene& scene);

// A camera looking at the centre of `box` along `direction` (from the camera towards the target;
// need not be unit), as close as it can be while every corner of the box lies inside the view of
// the given aspect ratio (width / height) with `margin` (a fraction of the half-size) to spare.
Camera frame_box(const Aabb& box, const Vec3& direction, const Vec3& up, double fov_deg,
                 double aspect, double margin = 0.05);

// The camera of the scene's render settings: the explicit one, or when `automatic` (the default)
// the world bounds framed from the direction of the default camera position (6, 4, 8) (the
// configured position's direction when one is given).
Camera scene_camera(const Scene& scene, double aspect);

// Why `camera` cannot render a picture, or nullopt when it can: a position, target or
// up vector that is not finite, a position equal to its target (no view direction), a zero up
// vector, a field of view outside (0, 180), clip planes that are not 0 < near < far, or
// coordinates beyond the single precision of the view matrix. The sentence names the values. An
// up vector parallel to the view direction (a top-down view) is allowed: view_matrix picks a
// fixed perpendicular as the picture's up.
[[nodiscard]] std::optional<std::string> camera_problem(const Camera& camera);

// scene_camera, checked: the scene's render.camera settings (finite, position != target, fov in
// (0, 180)) and the camera made from them (camera_problem). An error is located at the scene file,
// key render.camera; the renderer and the commands call this before the first frame, so that a
// degenerate camera is bad input rather than a blank picture.
[[nodiscard]] Result<Camera> checked_scene_camera(const Scene& scene, double aspect);

// Near and far clip planes that contain `box` (the whole scene) as seen from the camera.
void fit_clip_planes(Camera& camera, const Aabb& box);

// Column-major 4×4 matrices (OpenGL convention): world -> eye, and eye -> clip.
using Mat4 = std::array<float, 16>;
Mat4 view_matrix(const Camera& camera);
Mat4 projection_matrix(const Camera& camera, double aspect);

// Where a world point lands in an image of width × height pixels: x to the right, y DOWN from
// the top-left corner (the Image convention), depth in [0, 1]. `visible` is false for a point
// behind the camera or outside the clip volume.
struct PixelPosition {
  double x = 0.0;
  double y = 0.0;
  double depth = 0.0;
  bool visible = false;
};
PixelPosition project_to_pixel(const Camera& camera, int width, int height, const Vec3& point);

}  // namespace softplan::render
