#pragma once
// Internal to the Python module: the wrapped types shared by the binding files.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <span>
#include <string>
#include <vector>

#include "softplan/scene/scene.hpp"
#include "softplan/scene/scene_loader.hpp"

namespace softplan {
struct SoftBodyModel;
class Simulator;
}  // namespace softplan

namespace softplan::python {

namespace py = pybind11;

// A loaded scene and what it was loaded from, so that overrides re-validate the whole file.
struct PyScene {
  std::string path;
  // The scene file's absolute path when it was loaded: a pickled scene resolves relative mesh
  // paths against it wherever (and from whichever working folder) it is unpickled.
  std::string absolute_path;
  std::string text;
  std::vector<SceneOverride> overrides;
  Scene scene;
  std::vector<std::string> notices;
};

// #V by 3 (or any list of points), a NumPy copy.
py::array_t<double> vec3_array(std::span<const Vec3> values);

// Raises softplan.SceneError carrying the located messages; SceneFileNotFoundError or
// SceneIsADirectoryError (also a FileNotFoundError / IsADirectoryError) when an error is about a
// scene or mesh file that is missing or a folder.
[[noreturn]] void raise_scene_error(const std::vector<Diagnostic>& diagnostics);

void bind_scene(py::module_& m);
void bind_simulator(py::module_& m);
void bind_run(py::module_& m);
void bind_render(py::module_& m);

// softplan.render of a body state (render_bindings.cpp): an (H, W, 3) uint8 picture drawn as
// `softplan run --frames --no-hud` draws a frame; camera: None or the dict softplan.render takes.
py::array_t<std::uint8_t> render_state(const Scene& scene, const SoftBodyModel& model,
                                       std::span<const Vec3> positions, double time, int width,
                                       int height, const py::object& camera);

// One soft obstacle of a state: its model and node positions (#V of the model).
struct SoftObstacleState {
  const SoftBodyModel* model = nullptr;
  std::span<const Vec3> positions;
};
// The same of a simulator's current state: the robot and every soft obstacle.
py::array_t<std::uint8_t> render_simulator(const Scene& scene, const Simulator& sim, int width,
                                           int height, const py::object& camera);

}  // namespace softplan::python
