// softplan.render: a picture of the body (and of the soft obstacles of a simulator's state) in its
// scene as a NumPy (H, W, 3) uint8 array, drawn by
// the renderer of `softplan run --frames` the way it draws a frame (RunFrames: node strain from
// the springs, the obstacles where they are at the state's time, no roadmap overlay, no heads-up
// annotation), with the GIL released while it draws.

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "python/bindings.hpp"
#include "run/surface_strain.hpp"
#include "sim/soft_body_model.hpp"
#include "softplan/render/camera.hpp"
#include "softplan/render/colormap.hpp"
#include "softplan/render/gl_context.hpp"
#include "softplan/render/renderer.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan::python {
namespace {

Vec3 camera_vector(const py::dict& camera, const char* key) {
  const std::vector<double> v = camera[key].cast<std::vector<double>>();
  if (v.size() != 3) throw py::value_error(std::string("camera[\"") + key + "\"] needs 3 numbers");
  return {v[0], v[1], v[2]};
}

// None: the scene's camera (the CLI's default); a dict {"eye", "target", "up", "fov_deg"}: that
// camera, its clip planes fitted to the world bounds as the scene's own camera is.
std::optional<render::Camera> parse_camera(const Scene& scene, const py::object& spec) {
  if (spec.is_none()) return std::nullopt;
  if (!py::isinstance<py::dict>(spec))
    throw py::value_error("camera must be None or a dict with eye, target[, up, fov_deg]");
  const py::dict camera = spec.cast<py::dict>();
  for (const auto& item : camera) {
    const std::string key = py::str(item.first);
    if (key != "eye" && key != "target" && key != "up" && key != "fov_deg")
      throw py::value_error("unknown camera key `" + key + "`; expected eye, target, up, fov_deg");
  }
  if (!camera.contains("eye") || !camera.contains("target"))
    throw py::value_error("camera needs \"eye\" and \"target\"");
  render::Camera out;
  out.position = camera_vector(camera, "eye");
  out.target = camera_vector(camera, "target");
  out.up = camera.contains("up") ? camera_vector(camera, "up") : render::scene_up(scene);
  out.fov_deg =
      camera.contains("fov_deg") ? camera["fov_deg"].cast<double>() : scene.render.camera.fov_deg;
  if (const std::optional<std::string> problem = render::camera_problem(out))
    throw py::value_error("camera: " + *problem);
  render::fit_clip_planes(out, scene.world.bounds);
  return out;
}

// Node strain per node from the springs, or for a volumetric body from its elements' principal
// strain on the boundary faces: RunFrames::record_frame's measure.
std::vector<double> node_strain(const SoftBodyModel& model, std::span<const Vec3> x) {
  if (model.volumetric()) {
    const run::SurfaceStrain strain = run::surface_strain(model, x);
    return render::node_strain_from_faces(model.faces, strain.face, x.size());
  }
  std::vector<Edge> springs;
  std::vector<double> strain;
  springs.reserve(model.springs.size());
  strain.reserve(model.springs.size());
  for (const Spring& s : model.springs) {
    if (static_cast<std::size_t>(s.i) >= x.size() || static_cast<std::size_t>(s.j) >= x.size())
      continue;  // a state that does not match its model draws at rest colour, never out of bounds
    springs.push_back({s.i, s.j});
    strain.push_back((norm(x[s.i] - x[s.j]) - s.rest_length) / s.rest_length);
  }
  return render::node_strain_from_springs(springs, strain, x.size());
}

// The soft obstacles of a simulator's state, strain-coloured from their own springs, as the
// frames draw them; `strains` holds what the views point into.
std::vector<render::BodyView> soft_obstacle_views(std::span<const SoftObstacleState> states,
                                                  std::vector<std::vector<double>>& strains) {
  std::vector<render::BodyView> views;
  strains.assign(states.size(), {});
  for (std::size_t k = 0; k < states.size(); ++k) {
    if (states[k].model == nullptr) continue;
    strains[k] = node_strain(*states[k].model, states[k].positions);
    views.push_back({states[k].positions, states[k].model->faces, strains[k]});
  }
  return views;
}

std::vector<Vec3> points(const py::array_t<double, py::array::c_style | py::array::forcecast>& a,
                         std::size_t n) {
  if (a.ndim() != 2 || a.shape(0) != static_cast<py::ssize_t>(n) || a.shape(1) != 3)
    throw py::value_error("positions must be an array of shape (" + std::to_string(n) + ", 3)");
  const auto v = a.unchecked<2>();
  std::vector<Vec3> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto r = static_cast<py::ssize_t>(i);
    out[i] = {v(r, 0), v(r, 1), v(r, 2)};
    if (!is_finite(out[i])) throw py::value_error("positions must be finite");
  }
  return out;
}

struct Drawn {
  render::Image image;
  std::vector<Diagnostic> errors;
};

// The picture, or the renderer's errors. `first`: the state a following camera starts from.
Drawn draw(const Scene& scene, const SoftBodyModel& model, std::span<const Vec3> x,
           std::span<const Vec3> first, double time, int width, int height,
           const std::optional<render::Camera>& camera,
           std::span<const SoftObstacleState> soft_obstacles = {}) {
  Drawn out;
  Result<std::unique_ptr<render::GlContext>> gl = render::create_offscreen_context(width, height);
  if (!gl.ok()) {
    out.errors = gl.diagnostics();
    return out;
  }
  render::RenderOptions options;
  options.draw_overlay = false;
  options.camera = camera;
  Result<render::Renderer> renderer = render::Renderer::create(*gl.value(), scene, options);
  if (!renderer.ok()) {
    out.errors = renderer.diagnostics();
    return out;
  }
  if (!first.empty() && scene.render.camera.follow && !camera) {
    const std::vector<double> strain0 = node_strain(model, first);
    renderer->render_into(render::BodyView{first, model.faces, strain0}, nullptr, out.image);
  }
  const std::vector<double> strain = node_strain(model, x);
  std::vector<std::vector<double>> obstacle_strains;
  const std::vector<render::BodyView> obstacles =
      soft_obstacle_views(soft_obstacles, obstacle_strains);
  if (!obstacles.empty()) renderer->set_soft_obstacles(obstacles);
  renderer->set_time(time);
  renderer->render_into(render::BodyView{x, model.faces, strain}, nullptr, out.image);
  return out;
}

py::array_t<std::uint8_t> rgb_array(const render::Image& image) {
  py::array_t<std::uint8_t> out({static_cast<py::ssize_t>(image.height),
                                 static_cast<py::ssize_t>(image.width), py::ssize_t{3}});
  std::uint8_t* o = out.mutable_data();
  const std::size_t pixels = static_cast<std::size_t>(image.width) * image.height;
  for (std::size_t p = 0; p < pixels; ++p) {
    o[3 * p] = image.rgba[4 * p];
    o[3 * p + 1] = image.rgba[4 * p + 1];
    o[3 * p + 2] = image.rgba[4 * p + 2];
  }
  return out;
}

void check_size(int width, int height) {
  if (width < 1 || width > 16384 || height < 1 || height > 16384)
    throw py::value_error("width and height must be whole numbers in [1, 16384]");
}

py::array_t<std::uint8_t> finish(const Drawn& drawn) {
  if (!drawn.errors.empty()) {
    std::string message;
    for (const Diagnostic& d : drawn.errors)
      message += (message.empty() ? "" : "\n") + d.to_string();
    throw std::runtime_error("cannot render: " + message);
  }
  return rgb_array(drawn.image);
}

// A scene's body at `positions` (#V × 3, m) at simulated time `time`; `first`: where a following
// camera starts (None: at `positions`).
py::array_t<std::uint8_t> render_positions(
    const PyScene& scene, const py::array_t<double, py::array::c_style | py::array::forcecast>& x,
    double time, int width, int height, const py::object& camera, const py::object& first) {
  check_size(width, height);
  if (!std::isfinite(time)) throw py::value_error("time must be finite");
  Result<SoftBodyModel> model = build_soft_body_model(scene.scene);
  if (!model.ok()) raise_scene_error(model.diagnostics());
  const std::vector<Vec3> now = points(x, model->node_count());
  std::vector<Vec3> start;
  if (!first.is_none())
    start = points(first.cast<py::array_t<double, py::array::c_style | py::array::forcecast>>(),
                   model->node_count());
  const std::optional<render::Camera> view = parse_camera(scene.scene, camera);
  Drawn drawn;
  {
    py::gil_scoped_release release;
    drawn = draw(scene.scene, model.value(), now, start, time, width, height, view);
  }
  return finish(drawn);
}

}  // namespace

py::array_t<std::uint8_t> render_state(const Scene& scene, const SoftBodyModel& model,
                                       std::span<const Vec3> positions, double time, int width,
                                       int height, const py::object& camera) {
  check_size(width, height);
  const std::optional<render::Camera> view = parse_camera(scene, camera);
  Drawn drawn;
  {
    py::gil_scoped_release release;
    drawn = draw(scene, model, positions, {}, time, width, height, view);
  }
  return finish(drawn);
}

py::array_t<std::uint8_t> render_simulator(const Scene& scene, const Simulator& sim, int width,
                                           int height, const py::object& camera) {
  check_size(width, height);
  const std::optional<render::Camera> view = parse_camera(scene, camera);
  std::vector<SoftObstacleState> obstacles;
  for (std::size_t k = 0; k < sim.soft_obstacle_count(); ++k)
    obstacles.push_back({sim.soft_obstacle_model(k), sim.soft_obstacle_positions(k)});
  Drawn drawn;
  {
    py::gil_scoped_release release;
    drawn =
        draw(scene, sim.model(), sim.positions(), {}, sim.time(), width, height, view, obstacles);
  }
  return finish(drawn);
}

void bind_render(py::module_& m) {
  m.def("_render_positions", &render_positions, py::arg("scene"), py::arg("positions"),
        py::arg("time"), py::arg("width"), py::arg("height"), py::arg("camera") = py::none(),
        py::arg("first") = py::none());
}

}  // namespace softplan::python
