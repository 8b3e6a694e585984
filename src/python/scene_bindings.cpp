// softplan.load_scene, softplan.Scene, softplan.SceneError.

#include <pybind11/stl.h>

#include "python/bindings.hpp"
#include "softplan/run/run_context.hpp"
#include "softplan/scene/scene_enums.hpp"

namespace softplan::python {
namespace {

// The exception type, created once per process with the module (an interpreter-lifetime object:
// deliberately never released, so no destructor runs after Python has shut down).
PyObject* g_scene_error = nullptr;

py::tuple vec3(const Vec3& v) { return py::make_tuple(v.x, v.y, v.z); }

std::vector<std::string> texts(const std::vector<Diagnostic>& diagnostics, Severity severity) {
  std::vector<std::string> out;
  for (const Diagnostic& d : diagnostics)
    if (d.severity == severity) out.push_back(d.to_string());
  return out;
}

// Loads `text` with the overrides and every check a run makes; raises SceneError on errors.
PyScene load(std::string path, std::string text, std::vector<SceneOverride> overrides) {
  Result<Scene> scene = load_scene_with_overrides(text, path, overrides);
  std::vector<Diagnostic> diagnostics = scene.diagnostics();
  if (scene.ok()) {
    const std::vector<Diagnostic> run_checks = run::check_runnable(scene.value());
    diagnostics.insert(diagnostics.end(), run_checks.begin(), run_checks.end());
  }
  if (!scene.ok() || has_errors(diagnostics)) raise_scene_error(diagnostics);
  return PyScene{std::move(path), std::move(text), std::move(overrides), std::move(scene).value(),
                 texts(diagnostics, Severity::kNotice)};
}

PyScene load_file(const std::string& path) {
  Result<std::string> text = read_scene_file(path);
  if (!text.ok()) raise_scene_error(text.diagnostics());
  return load(path, std::move(text).value(), {});
}

// A new scene: this one's overrides, then `more` (each (key, YAML text)).
PyScene with_overrides(const PyScene& self,
                       const std::vector<std::pair<std::string, std::string>>& more) {
  std::vector<SceneOverride> all = self.overrides;
  for (const auto& [key, value] : more) all.push_back({key, value});
  return load(self.path, self.text, std::move(all));
}

py::dict task_dict(const Scene& s) {
  py::dict d;
  if (!s.task) return d;
  d["start"] = vec3(s.task->start);
  d["goal"] = vec3(s.task->goal);
  d["goal_tolerance"] = s.task->goal_tolerance;
  d["goal_test"] = std::string(kGoalTests.name(s.task->goal_test));
  return d;
}

}  // namespace

void raise_scene_error(const std::vector<Diagnostic>& diagnostics) {
  const std::vector<std::string> errors = texts(diagnostics, Severity::kError);
  std::string message;
  for (const std::string& e : errors) message += (message.empty() ? "" : "\n") + e;
  py::object error = py::reinterpret_borrow<py::object>(g_scene_error)(message);
  error.attr("diagnostics") = errors;
  PyErr_SetObject(g_scene_error, error.ptr());
  throw py::error_already_set();
}

void bind_scene(py::module_& m) {
  g_scene_error = PyErr_NewExceptionWithDoc(
      "softplan._softplan.SceneError",
      "A scene (or an override) is invalid; .diagnostics lists the located messages.",
      PyExc_ValueError, nullptr);
  m.attr("SceneError") = py::handle(g_scene_error);

  py::class_<PyScene>(m, "Scene",
                      "A validated scene (load_scene); read-only, overrides give new scenes.")
      .def_property_readonly("path", [](const PyScene& s) { return s.path; })
      .def_property_readonly("name", [](const PyScene& s) { return s.scene.name; })
      .def_property_readonly("has_task", [](const PyScene& s) { return s.scene.task.has_value(); })
      .def_property_readonly("task", [](const PyScene& s) { return task_dict(s.scene); })
      .def_property_readonly("backend", [](const PyScene& s) { return s.scene.simulation.backend; })
      .def_property_readonly("dt", [](const PyScene& s) { return s.scene.simulation.dt; })
      .def_property_readonly("max_time",
                             [](const PyScene& s) { return s.scene.simulation.max_time; })
      .def_property_readonly("integrator",
                             [](const PyScene& s) {
                               return std::string(kIntegrators.name(s.scene.simulation.integrator));
                             })
      .def_property_readonly(
          "planner",
          [](const PyScene& s) { return std::string(kPlannerKinds.name(s.scene.planner.kind)); })
      .def_property_readonly(
          "follower",
          [](const PyScene& s) { return std::string(kFollowerKinds.name(s.scene.follower.kind)); })
      .def_property_readonly("seed", [](const PyScene& s) { return s.scene.planner.seed; })
      .def_property_readonly("body_nodes",
                             [](const PyScene& s) { return s.scene.body.mesh.vertices.size(); })
      .def_property_readonly("body_stiffness",
                             [](const PyScene& s) { return s.scene.body.stiffness; })
      .def_property_readonly("gas_amount", [](const PyScene& s) { return s.scene.body.gas_amount; })
      .def_property_readonly("obstacles",
                             [](const PyScene& s) {
                               std::vector<py::dict> out;
                               for (const Obstacle& o : s.scene.obstacles) {
                                 py::dict d;
                                 d["name"] = o.name;
                                 d["type"] = std::string(kObstacleKinds.name(o.kind));
                                 out.push_back(d);
                               }
                               return out;
                             })
      .def_property_readonly("limits",
                             [](const PyScene& s) {
                               py::dict d;
                               d["max_spring_strain"] = s.scene.constraints.max_spring_strain;
                               d["min_volume_ratio"] = s.scene.constraints.min_volume_ratio;
                               return d;
                             })
      .def_property_readonly("overrides",
                             [](const PyScene& s) {
                               std::vector<std::pair<std::string, std::string>> out;
                               for (const SceneOverride& o : s.overrides)
                                 out.emplace_back(o.key, o.yaml_value);
                               return out;
                             })
      .def_property_readonly("notices", [](const PyScene& s) { return s.notices; })
      .def("_with_overrides", &with_overrides, py::arg("overrides"))
      .def("__repr__", [](const PyScene& s) {
        return "<softplan.Scene " + s.scene.name + " (" + s.path + ")>";
      });

  m.def("_load_scene", &load_file, py::arg("path"));
}

}  // namespace softplan::python
