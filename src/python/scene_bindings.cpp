// softplan.load_scene, softplan.Scene, softplan.SceneError.

#include <pybind11/stl.h>

#include "geometry/mesh_repair.hpp"
#include "python/bindings.hpp"
#include "scene/scene_enums.hpp"
#include "softplan/base/result.hpp"
#include "softplan/run/run_context.hpp"
#include "softplan/scene/scene.hpp"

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

// Each obstacle's name and type; a mesh also says what it turned out to be
// (docs/scene-format.md).
std::vector<py::dict> obstacle_dicts(const Scene& s) {
  std::vector<py::dict> out;
  for (const Obstacle& o : s.obstacles) {
    py::dict d;
    d["name"] = o.name;
    d["type"] = std::string(kObstacleKinds.name(o.kind));
    if (o.kind == ObstacleKind::kMesh) {
      d["path"] = o.mesh_path;
      d["sides"] = std::string(kMeshSidesTable.name(o.sides));
      d["triangles"] = o.mesh.faces.size();
      d["solids"] = o.mesh_repairs.solids;
      d["sheets"] = o.mesh_repairs.sheets;
      d["repairs"] = describe_repairs(o.mesh_repairs);
    }
    out.push_back(d);
  }
  return out;
}

py::dict limits_dict(const Scene& s) {
  py::dict d;
  d["max_spring_strain"] = s.constraints.max_spring_strain;
  d["min_volume_ratio"] = s.constraints.min_volume_ratio;
  return d;
}

// The scene's settings under their file keys (defaults filled in), SI units.
py::dict settings_dict(const Scene& s) {
  py::dict world, body, planner, follower, simulation, render;
  world["bounds"] = py::dict(py::arg("min") = vec3(s.world.bounds.min),
                             py::arg("max") = vec3(s.world.bounds.max));
  world["gravity"] = vec3(s.world.gravity);
  const BodySettings& b = s.body;
  body["position"] = vec3(b.position);
  body["velocity"] = vec3(b.velocity);
  body["mass"] = b.mass;
  body["stiffness"] = b.stiffness;
  body["damping"] = b.damping;
  body["bending_stiffness"] = b.bending_stiffness;
  body["gas_amount"] = b.gas_amount;
  body["volume_method"] = std::string(kVolumeMethods.name(b.volume_method));
  body["pressure_distribution"] = std::string(kPressureDistributions.name(b.pressure_distribution));
  body["friction"] = b.friction;
  body["restitution"] = b.restitution;
  const PlannerSettings& p = s.planner;
  planner["type"] = std::string(kPlannerKinds.name(p.kind));
  planner["clearance"] = p.clearance;
  planner["initial_milestones"] = p.initial_milestones;
  planner["max_milestones"] = p.max_milestones;
  planner["k_nearest"] = p.k_nearest;
  planner["motion_resolution"] = p.motion_resolution;
  planner["shortcut"] = p.shortcut;
  planner["max_replans"] = p.max_replans;
  planner["seed"] = p.seed;
  const FollowerSettings& f = s.follower;
  follower["type"] = std::string(kFollowerKinds.name(f.kind));
  follower["speed"] = f.speed;
  follower["force"] = f.force;
  follower["constraint_stiffness"] = f.constraint_stiffness;
  follower["activation_radius"] = f.activation_radius;
  follower["stall_time"] = f.stall_time;
  follower["stall_distance"] = f.stall_distance;
  const SimulationSettings& m = s.simulation;
  simulation["backend"] = m.backend;
  // dt: auto is resolved when a run builds the body's model (Simulator.dt); here it is "auto".
  if (m.dt_auto) {
    simulation["dt"] = "auto";
  } else {
    simulation["dt"] = m.dt;
  }
  simulation["dt_safety"] = m.dt_safety;
  simulation["integrator"] = std::string(kIntegrators.name(m.integrator));
  simulation["max_time"] = m.max_time;
  simulation["drag"] = m.drag;
  simulation["contact_mode"] = std::string(kContactModes.name(m.contact_mode));
  simulation["contact_margin"] = m.contact_margin;
  simulation["repulsion_stiffness"] = m.repulsion_stiffness;
  simulation["edge_contacts"] = m.edge_contacts;
  simulation["continuous_contacts"] = m.continuous_contacts;
  simulation["max_speed"] = m.max_speed;
  simulation["max_volume_ratio"] = m.max_volume_ratio;
  simulation["newton_iterations"] = m.newton_iterations;
  simulation["newton_tolerance"] = m.newton_tolerance;
  simulation["linear_solver"] = std::string(kLinearSolvers.name(m.linear_solver));
  simulation["recovery_halvings"] = m.recovery_halvings;
  simulation["cg_iterations"] = m.cg_iterations;
  simulation["cg_tolerance"] = m.cg_tolerance;
  simulation["seed"] = m.seed;
  render["width"] = s.render.width;
  render["height"] = s.render.height;
  render["fps"] = s.render.fps;
  py::dict d;
  d["name"] = s.name;
  d["world"] = world;
  d["body"] = body;
  d["task"] = task_dict(s);
  d["planner"] = planner;
  d["follower"] = follower;
  d["simulation"] = simulation;
  d["constraints"] = limits_dict(s);
  d["render"] = render;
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
      .def_property_readonly(
          "dt",
          [](const PyScene& s) -> py::object {
            if (s.scene.simulation.dt_auto) return py::str("auto");
            return py::float_(s.scene.simulation.dt);
          },
          "simulation.dt in s, or \"auto\" (resolved by Simulator.dt once the body is built)")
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
      .def_property_readonly("obstacles", [](const PyScene& s) { return obstacle_dicts(s.scene); })
      .def_property_readonly("limits", [](const PyScene& s) { return limits_dict(s.scene); })
      .def_property_readonly("overrides",
                             [](const PyScene& s) {
                               std::vector<std::pair<std::string, std::string>> out;
                               for (const SceneOverride& o : s.overrides)
                                 out.emplace_back(o.key, o.yaml_value);
                               return out;
                             })
      .def_property_readonly("notices", [](const PyScene& s) { return s.notices; })
      .def_property_readonly(
          "settings", [](const PyScene& s) { return settings_dict(s.scene); },
          "Every setting under its scene-file key (defaults filled in), as nested dicts.")
      .def("_with_overrides", &with_overrides, py::arg("overrides"))
      .def("__repr__", [](const PyScene& s) {
        return "<softplan.Scene " + s.scene.name + " (" + s.path + ")>";
      });

  m.def("_load_scene", &load_file, py::arg("path"));
}

}  // namespace softplan::python
