#include "softplan/render/camera.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace softplan::render {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

struct Basis {
  Vec3 right;
  Vec3 up;
  Vec3 back;  // from the target towards the camera (the eye-space +z)
};

Basis camera_basis(const Vec3& position, const Vec3& target, const Vec3& up_hint) {
  Vec3 back = normalized(position - target);
  if (squared_norm(back) == 0.0) back = {0, 0, 1};
  Vec3 right = cross(up_hint, back);
  if (squared_norm(right) < 1e-12 * squared_norm(up_hint)) {
    // Looking along the up hint: any perpendicular will do.
    right = cross(std::abs(back.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0}, back);
  }
  right = normalized(right);
  return {right, cross(back, right), back};
}

std::array<Vec3, 8> corners(const Aabb& box) {
  std::array<Vec3, 8> c;
  for (int i = 0; i < 8; ++i) {
    c[i] = {(i & 1) != 0 ? box.max.x : box.min.x, (i & 2) != 0 ? box.max.y : box.min.y,
            (i & 4) != 0 ? box.max.z : box.min.z};
  }
  return c;
}

bool finite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

std::string number_text(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%g", v + 0.0);  // + 0.0: no "-0"
  return buffer;
}

std::string vec_text(const Vec3& v) {
  return "[" + number_text(v.x) + ", " + number_text(v.y) + ", " + number_text(v.z) + "]";
}

}  // namespace

Vec3 scene_up(const Scene& scene) {
  const Vec3 up = normalized(-scene.world.gravity);
  return squared_norm(up) > 0.0 ? up : Vec3{0, 1, 0};
}

Camera frame_box(const Aabb& box, const Vec3& direction, const Vec3& up, double fov_deg,
                 double aspect, double margin) {
  Camera camera;
  camera.fov_deg = fov_deg;
  camera.up = up;
  camera.target = 0.5 * (box.min + box.max);
  Vec3 view = normalized(direction);
  if (squared_norm(view) == 0.0) view = normalized(Vec3{-6, -4, -8});
  const Basis basis = camera_basis(camera.target - view, camera.target, up);
  const double tan_y = std::tan(0.5 * fov_deg * kDegree) / (1.0 + margin);
  const double tan_x = tan_y * aspect;
  // A corner at offset (x, y, z) in the camera basis (z towards the camera) is inside the view
  // when |x| ≤ tan_x (d − z) and |y| ≤ tan_y (d − z), d the camera's distance to the target.
  double distance = 0.0;
  for (const Vec3& c : corners(box)) {
    const Vec3 o = c - camera.target;
    const double x = dot(o, basis.right);
    const double y = dot(o, basis.up);
    const double z = dot(o, basis.back);
    distance = std::max({distance, z + std::abs(x) / tan_x, z + std::abs(y) / tan_y});
  }
  if (distance <= 0.0) distance = 1.0;  // a point box
  camera.position = camera.target + basis.back * distance;
  fit_clip_planes(camera, box);
  return camera;
}

Camera scene_camera(const Scene& scene, double aspect) {
  const CameraSettings& settings = scene.render.camera;
  const Vec3 up = scene_up(scene);
  Camera camera;
  if (settings.automatic) {
    const Vec3 direction = settings.target - settings.position;
    camera = frame_box(scene.world.bounds, direction, up, settings.fov_deg, aspect);
  } else {
    camera.position = settings.position;
    camera.target = settings.target;
    camera.up = up;
    camera.fov_deg = settings.fov_deg;
  }
  fit_clip_planes(camera, scene.world.bounds);
  return camera;
}

std::optional<std::string> camera_problem(const Camera& camera) {
  if (!finite(camera.position))
    return "the camera position " + vec_text(camera.position) + " is not finite";
  if (!finite(camera.target))
    return "the camera target " + vec_text(camera.target) + " is not finite";
  if (!finite(camera.up) || !(squared_norm(camera.up) > 0.0))
    return "the up vector " + vec_text(camera.up) + " is zero or not finite";
  if (!(camera.fov_deg > 0.0 && camera.fov_deg < 180.0))
    return "the field of view " + number_text(camera.fov_deg) + " degrees is not in (0, 180)";
  const Vec3 view = camera.target - camera.position;
  if (!(norm(view) > 0.0)) {
    return "the camera position " + vec_text(camera.position) +
           " equals its target: there is no view direction";
  }
  if (!std::isfinite(norm(view))) {
    return "the camera position " + vec_text(camera.position) + " and target " +
           vec_text(camera.target) + " are too far apart";
  }
  // A view along the up vector (a top-down view) is allowed: camera_basis picks a fixed
  // perpendicular as the picture's up, the same on every run.
  for (const float v : view_matrix(camera)) {
    if (!std::isfinite(v)) {
      return "the camera position " + vec_text(camera.position) +
             " is beyond the renderer's single precision";
    }
  }
  if (!(camera.near_plane > 0.0) || !(camera.far_plane > camera.near_plane) ||
      !std::isfinite(camera.far_plane)) {
    return "the clip planes (near " + number_text(camera.near_plane) + " m, far " +
           number_text(camera.far_plane) + " m) are not 0 < near < far";
  }
  return std::nullopt;
}

Result<Camera> checked_scene_camera(const Scene& scene, double aspect) {
  auto error = [&scene](std::string message) {
    return Result<Camera>(
        make_error(SourceLocation{scene.source_path, 0, 0}, "render.camera", std::move(message)));
  };
  const CameraSettings& settings = scene.render.camera;
  if (!finite(settings.position))
    return error("position " + vec_text(settings.position) + " is not finite");
  if (!finite(settings.target))
    return error("target " + vec_text(settings.target) + " is not finite");
  if (!(settings.fov_deg > 0.0 && settings.fov_deg < 180.0))
    return error("fov_deg " + number_text(settings.fov_deg) + " is not in (0, 180)");
  if (!(norm(settings.position - settings.target) > 0.0)) {
    return error("the camera position " + vec_text(settings.position) +
                 (settings.automatic
                      ? " equals its target: there is no direction to frame the world bounds from"
                      : " equals its target: there is no view direction"));
  }
  if (!(aspect > 0.0) || !std::isfinite(aspect)) {
    return error("the image aspect ratio " + number_text(aspect) + " is not a positive number");
  }
  const Camera camera = scene_camera(scene, aspect);
  if (std::optional<std::string> problem = camera_problem(camera)) {
    const char* framing = settings.automatic ? " (framing the world bounds automatically)" : "";
    return error(*problem + framing);
  }
  return camera;
}

void fit_clip_planes(Camera& camera, const Aabb& box) {
  const Basis basis = camera_basis(camera.position, camera.target, camera.up);
  // The depth range of the box, padded, and at least the box's size past the camera so that
  // obstacles reaching out of the bounds are not cut.
  const Vec3 size = box.max - box.min;
  const double diagonal = std::max(norm(size), 1e-3);
  double nearest = 1e300;
  double farthest = 0.0;
  for (const Vec3& c : corners(box)) {
    const double depth = -dot(c - camera.position, basis.back);
    nearest = std::min(nearest, depth);
    farthest = std::max(farthest, depth);
  }
  farthest = std::max(farthest, 0.0) + diagonal;
  // Depth precision of a 24-bit buffer goes as far/near: keep the ratio at most 10⁴.
  camera.far_plane = farthest;
  camera.near_plane = std::max({nearest - diagonal, farthest * 1e-4, 1e-4});
}

Mat4 view_matrix(const Camera& camera) {
  const Basis b = camera_basis(camera.position, camera.target, camera.up);
  const Vec3& p = camera.position;
  auto f = [](double v) { return static_cast<float>(v); };
  return {f(b.right.x),        f(b.up.x),        f(b.back.x),        0.0F,  //
          f(b.right.y),        f(b.up.y),        f(b.back.y),        0.0F,  //
          f(b.right.z),        f(b.up.z),        f(b.back.z),        0.0F,  //
          f(-dot(b.right, p)), f(-dot(b.up, p)), f(-dot(b.back, p)), 1.0F};
}

Mat4 projection_matrix(const Camera& camera, double aspect) {
  // gluPerspective.
  const double f = 1.0 / std::tan(0.5 * camera.fov_deg * kDegree);
  const double n = camera.near_plane;
  const double fa = camera.far_plane;
  Mat4 m{};
  m[0] = static_cast<float>(f / aspect);
  m[5] = static_cast<float>(f);
  m[10] = static_cast<float>((fa + n) / (n - fa));
  m[11] = -1.0F;
  m[14] = static_cast<float>(2.0 * fa * n / (n - fa));
  return m;
}

PixelPosition project_to_pixel(const Camera& camera, int width, int height, const Vec3& point) {
  const Basis b = camera_basis(camera.position, camera.target, camera.up);
  const Vec3 o = point - camera.position;
  const double ex = dot(o, b.right);
  const double ey = dot(o, b.up);
  const double ez = dot(o, b.back);
  PixelPosition out;
  if (ez >= 0.0) return out;
  const double aspect = static_cast<double>(width) / height;
  const double f = 1.0 / std::tan(0.5 * camera.fov_deg * kDegree);
  const double ndc_x = f / aspect * ex / -ez;
  const double ndc_y = f * ey / -ez;
  const double n = camera.near_plane;
  const double fa = camera.far_plane;
  const double ndc_z = ((fa + n) / (n - fa) * ez + 2.0 * fa * n / (n - fa)) / -ez;
  out.x = 0.5 * (ndc_x + 1.0) * width;
  out.y = 0.5 * (1.0 - ndc_y) * height;
  out.depth = 0.5 * (ndc_z + 1.0);
  out.visible = std::abs(ndc_x) <= 1.0 && std::abs(ndc_y) <= 1.0 && std::abs(ndc_z) <= 1.0;
  return out;
}

}  // namespace softplan::render
