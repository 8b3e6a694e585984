// softplan.load_scene, softplan.Scene (pickled as its text, overrides and folder) and the scene
// exceptions (defined in softplan/_errors.py).

#include <pybind11/stl.h>

#include <bit>
#include <cstdint>
#include <filesystem>
#include <functional>

#include "geometry/mesh_repair.hpp"
#include "python/bindings.hpp"
#include "scene/scene_enums.hpp"
#include "softplan/base/result.hpp"
#include "softplan/run/run_context.hpp"
#include "softplan/scene/scene.hpp"

namespace softplan::python {
namespace {

namespace fs = std::filesystem;

// The exception types of softplan._errors, looked up once per process with the module
// (interpreter-lifetime objects: deliberately never released, so no destructor runs after Python
// has shut down).
PyObject* g_scene_error = nullptr;
PyObject* g_file_not_found = nullptr;
PyObject* g_is_a_directory = nullptr;

// What a pickled Scene holds; a different version is refused rather than misread.
constexpr int kPickleVersion = 1;

py::tuple vec3(const Vec3& v) { return py::make_tuple(v.x, v.y, v.z); }

std::vector<std::string> texts(const std::vector<Diagnostic>& diagnostics, Severity severity) {
  std::vector<std::string> out;
  for (const Diagnostic& d : diagnostics)
    if (d.severity == severity) out.push_back(d.to_string());
  return out;
}

// The file an error is about when that file is missing or a folder: the scene file (the error's
// own file) or a mesh file (the loader's message starts with the mesh's path). The loader's words
// pick the candidates; the file system confirms them, so no other message is mistaken for one.
struct FileProblem {
  PyObject* type = nullptr;
  std::string path;
};

FileProblem file_problem(const Diagnostic& d) {
  std::vector<std::pair<std::string, std::string>> candidates = {{d.where.file, d.message}};
  const std::size_t colon = d.message.find(": ");
  if (colon != std::string::npos)
    candidates.emplace_back(d.message.substr(0, colon), d.message.substr(colon + 2));
  for (const auto& [path, rest] : candidates) {
    if (path.empty() || !(rest.starts_with("cannot open ") || rest.starts_with("is a directory")))
      continue;
    std::error_code ec;
    const fs::file_type type = fs::status(path, ec).type();
    if (type == fs::file_type::not_found) return {g_file_not_found, path};
    if (type == fs::file_type::directory) return {g_is_a_directory, path};
  }
  return {};
}

std::string absolute_of(const std::string& path) {
  std::error_code ec;
  const fs::path absolute = fs::absolute(path, ec);
  return ec ? path : absolute.lexically_normal().string();
}

// The name a scene is (re)loaded under: the path as given while it still means the same file
// (messages and reports keep the user's spelling), else the absolute one (another working folder).
std::string source_name(const std::string& path, const std::string& absolute_path) {
  return absolute_of(path) == absolute_path ? path : absolute_path;
}

// Loads `text` with the overrides and every check a run makes; raises SceneError on errors.
PyScene load(const std::string& path, std::string absolute_path, std::string text,
             std::vector<SceneOverride> overrides) {
  const std::string source = source_name(path, absolute_path);
  Result<Scene> scene = load_scene_with_overrides(text, source, overrides);
  std::vector<Diagnostic> diagnostics = scene.diagnostics();
  if (scene.ok()) {
    const std::vector<Diagnostic> run_checks = run::check_runnable(scene.value());
    diagnostics.insert(diagnostics.end(), run_checks.begin(), run_checks.end());
  }
  if (!scene.ok() || has_errors(diagnostics)) raise_scene_error(diagnostics);
  return PyScene{source,
                 std::move(absolute_path),
                 std::move(text),
                 std::move(overrides),
                 std::move(scene).value(),
                 texts(diagnostics, Severity::kNotice)};
}

PyScene load_file(const std::string& path) {
  Result<std::string> text = read_scene_file(path);
  if (!text.ok()) raise_scene_error(text.diagnostics());
  return load(path, absolute_of(path), std::move(text).value(), {});
}

// A new scene: this one's overrides, then `more` (each (key, YAML text)).
PyScene with_overrides(const PyScene& self,
                       const std::vector<std::pair<std::string, std::string>>& more) {
  std::vector<SceneOverride> all = self.overrides;
  for (const auto& [key, value] : more) all.push_back({key, value});
  return load(self.path, self.absolute_path, self.text, std::move(all));
}

std::vector<std::pair<std::string, std::string>> override_pairs(const PyScene& s) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const SceneOverride& o : s.overrides) out.emplace_back(o.key, o.yaml_value);
  return out;
}

// FNV-1a 64 over every mesh the scene read (the body's and the obstacles'): what the text alone
// does not fix, so an unpickled scene can tell that a mesh file changed in between.
class Fingerprint {
 public:
  void add(std::uint64_t word) {
    for (int byte = 0; byte < 8; ++byte) {
      hash_ = (hash_ ^ ((word >> (8 * byte)) & 0xffU)) * 0x100000001b3ULL;
    }
  }
  void add(const TriMesh& mesh) {
    add(mesh.vertices.size());
    for (const Vec3& v : mesh.vertices)
      for (const double x : {v.x, v.y, v.z}) add(std::bit_cast<std::uint64_t>(x));
    add(mesh.faces.size());
    for (const Face& f : mesh.faces)
      for (const std::int32_t i : f) add(static_cast<std::uint32_t>(i));
  }
  [[nodiscard]] std::uint64_t value() const { return hash_; }

 private:
  std::uint64_t hash_ = 0xcbf29ce484222325ULL;
};

std::uint64_t geometry_fingerprint(const Scene& s) {
  Fingerprint f;
  f.add(s.body.mesh);
  for (const Obstacle& o : s.obstacles) f.add(o.mesh);
  for (const SoftObstacle& o : s.soft_obstacles) f.add(o.body.mesh);
  return f.value();
}

bool same_scene(const PyScene& a, const PyScene& b) {
  return a.absolute_path == b.absolute_path && a.text == b.text &&
         override_pairs(a) == override_pairs(b) &&
         geometry_fingerprint(a.scene) == geometry_fingerprint(b.scene);
}

py::tuple pickled(const PyScene& s) {
  return py::make_tuple(kPickleVersion, s.path, s.absolute_path, py::bytes(s.text),
                        override_pairs(s), geometry_fingerprint(s.scene));
}

// The scene again from its text, overrides and folder, its meshes re-read; a mesh that changed
// since is an error, never a silently different scene.
PyScene unpickled(const py::tuple& state) {
  if (state.size() != 6 || !py::isinstance<py::int_>(state[0]) ||
      state[0].cast<int>() != kPickleVersion)
    throw py::value_error("not a pickled softplan.Scene of this softplan version");
  std::vector<SceneOverride> overrides;
  for (const auto& [key, value] : state[4].cast<std::vector<std::pair<std::string, std::string>>>())
    overrides.push_back({key, value});
  PyScene s = load(state[1].cast<std::string>(), state[2].cast<std::string>(),
                   state[3].cast<std::string>(), std::move(overrides));
  if (geometry_fingerprint(s.scene) != state[5].cast<std::uint64_t>())
    raise_scene_error({make_error(SourceLocation{s.path, 0, 0}, "",
                                  "a mesh file changed since this scene was pickled (an "
                                  "unpickled scene re-reads its meshes)")});
  return s;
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

// Each soft obstacle's name, mesh type, node count and position (docs/scene-format.md).
std::vector<py::dict> soft_obstacle_dicts(const Scene& s) {
  std::vector<py::dict> out;
  for (const SoftObstacle& o : s.soft_obstacles) {
    py::dict d;
    d["name"] = o.name;
    d["type"] = std::string(kSoftObstacleMeshKinds.name(o.body.mesh_kind));
    d["nodes"] = o.body.mesh.vertices.size();
    d["position"] = vec3(o.body.position);
    out.push_back(std::move(d));
  }
  return out;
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
  d["max_principal_strain"] = s.constraints.max_principal_strain;
  d["min_element_volume_ratio"] = s.constraints.min_element_volume_ratio;
  return d;
}

// A volumetric body's `body.material` under its file keys.
py::dict material_dict(const MaterialSettings& material) {
  py::dict m;
  m["model"] = std::string(kElasticModels.name(material.model));
  m["youngs_modulus"] = material.youngs_modulus;
  m["poisson_ratio"] = material.poisson_ratio;
  m["density"] = material.density;
  m["damping"] = material.damping;
  return m;
}

// simulation.threads as the file spells it: "auto" (0) or the count.
py::object threads_value(int threads) {
  if (threads == 0) return py::str("auto");
  return py::int_(threads);
}

// The planner's settings under their file keys.
py::dict planner_dict(const PlannerSettings& p) {
  py::dict planner;
  planner["type"] = std::string(kPlannerKinds.name(p.kind));
  planner["clearance"] = p.clearance;
  planner["initial_milestones"] = p.initial_milestones;
  planner["max_milestones"] = p.max_milestones;
  planner["k_nearest"] = p.k_nearest;
  planner["motion_resolution"] = p.motion_resolution;
  // As the file writes it: `auto` (unset) or a boolean.
  planner["shortcut"] =
      p.shortcut ? py::object(py::bool_(*p.shortcut)) : py::object(py::str("auto"));
  planner["tree_seed"] = p.tree_seed;
  planner["max_replans"] = p.max_replans;
  planner["seed"] = p.seed;
  planner["soft_cost"] = p.soft_cost;
  planner["soft_obstacles"] = std::string(kSoftObstaclePolicies.name(p.soft_obstacles));
  return planner;
}

// The scene's settings under their file keys (defaults filled in), SI units.
py::dict settings_dict(const Scene& s) {
  py::dict world, body, follower, simulation, render;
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
  if (b.material) body["material"] = material_dict(*b.material);  // a volumetric body's only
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
  simulation["threads"] = threads_value(m.threads);
  render["width"] = s.render.width;
  render["height"] = s.render.height;
  render["fps"] = s.render.fps;
  py::dict d;
  d["name"] = s.name;
  d["world"] = world;
  d["body"] = body;
  d["task"] = task_dict(s);
  d["planner"] = planner_dict(s.planner);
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
  FileProblem problem;
  for (const Diagnostic& d : diagnostics)
    if (d.severity == Severity::kError && problem.type == nullptr) problem = file_problem(d);
  py::object error;
  if (problem.type != nullptr) {
    error = py::reinterpret_borrow<py::object>(problem.type)(message, errors, problem.path);
  } else {
    error = py::reinterpret_borrow<py::object>(g_scene_error)(message, errors);
  }
  PyErr_SetObject(reinterpret_cast<PyObject*>(Py_TYPE(error.ptr())), error.ptr());
  throw py::error_already_set();
}

// long: one chained definition of the Scene class, a line or two per documented property
void bind_scene(py::module_& m) {
  const py::module_ errors = py::module_::import("softplan._errors");
  g_scene_error = py::object(errors.attr("SceneError")).release().ptr();
  g_file_not_found = py::object(errors.attr("SceneFileNotFoundError")).release().ptr();
  g_is_a_directory = py::object(errors.attr("SceneIsADirectoryError")).release().ptr();
  m.attr("SceneError") = py::handle(g_scene_error);
  m.attr("SceneFileNotFoundError") = py::handle(g_file_not_found);
  m.attr("SceneIsADirectoryError") = py::handle(g_is_a_directory);

  py::class_<PyScene>(m, "Scene",
                      "A validated scene (load_scene); read-only, overrides give new scenes. It "
                      "pickles as its YAML text, overrides and folder (docs/python.md).")
      .def_property_readonly(
          "path", [](const PyScene& s) { return s.path; },
          "The scene file as given to load_scene (absolute once unpickled in another folder).")
      .def_property_readonly(
          "name", [](const PyScene& s) { return s.scene.name; },
          "The scene's name (default: the file's stem), used in outputs.")
      .def_property_readonly(
          "has_task", [](const PyScene& s) { return s.scene.task.has_value(); },
          "Whether the scene has a task (a planning run) or not (a free run).")
      .def_property_readonly(
          "task", [](const PyScene& s) { return task_dict(s.scene); },
          "start, goal (m), goal_tolerance (m) and goal_test; {} for a free scene.")
      .def_property_readonly(
          "backend", [](const PyScene& s) { return s.scene.simulation.backend; },
          "simulation.backend: the simulator a run uses unless told otherwise.")
      .def_property_readonly(
          "dt",
          [](const PyScene& s) -> py::object {
            if (s.scene.simulation.dt_auto) return py::str("auto");
            return py::float_(s.scene.simulation.dt);
          },
          "simulation.dt in s, or \"auto\" (resolved by Simulator.dt once the body is built)")
      .def_property_readonly(
          "max_time", [](const PyScene& s) { return s.scene.simulation.max_time; },
          "simulation.max_time: the simulated seconds a run may take, s.")
      .def_property_readonly(
          "integrator",
          [](const PyScene& s) {
            return std::string(kIntegrators.name(s.scene.simulation.integrator));
          },
          "simulation.integrator's name.")
      .def_property_readonly(
          "planner",
          [](const PyScene& s) { return std::string(kPlannerKinds.name(s.scene.planner.kind)); },
          "planner.type's name.")
      .def_property_readonly(
          "follower",
          [](const PyScene& s) { return std::string(kFollowerKinds.name(s.scene.follower.kind)); },
          "follower.type's name.")
      .def_property_readonly(
          "seed", [](const PyScene& s) { return s.scene.planner.seed; },
          "planner.seed: the planner's random seed.")
      .def_property_readonly(
          "body_nodes", [](const PyScene& s) { return s.scene.body.mesh.vertices.size(); },
          "The number of nodes of the body's rest mesh.")
      .def_property_readonly(
          "body_stiffness", [](const PyScene& s) { return s.scene.body.stiffness; },
          "body.stiffness, N/m.")
      .def_property_readonly(
          "gas_amount", [](const PyScene& s) { return s.scene.body.gas_amount; },
          "body.gas_amount (n·R·T of the enclosed gas), J.")
      .def_property_readonly(
          "obstacles", [](const PyScene& s) { return obstacle_dicts(s.scene); },
          "One dict per obstacle: name, type; a mesh adds path, sides, triangles, solids, sheets "
          "and repairs.")
      .def_property_readonly(
          "soft_obstacles", [](const PyScene& s) { return soft_obstacle_dicts(s.scene); },
          "One dict per soft obstacle (soft_obstacles, in file order): name, type (the mesh "
          "type), nodes and position.")
      .def_property_readonly(
          "limits", [](const PyScene& s) { return limits_dict(s.scene); },
          "The constraints: max_spring_strain, min_volume_ratio, max_principal_strain and "
          "min_element_volume_ratio (the last two apply to volumetric bodies).")
      .def_property_readonly("overrides", &override_pairs,
                             "The overrides applied so far, as (key, YAML text) pairs, in order.")
      .def_property_readonly(
          "notices", [](const PyScene& s) { return s.notices; },
          "The loader's notices (\"file:line:col: notice: ...\"), e.g. mesh repairs.")
      .def_property_readonly(
          "settings", [](const PyScene& s) { return settings_dict(s.scene); },
          "Every setting under its scene-file key (defaults filled in), as nested dicts.")
      .def("_with_overrides", &with_overrides, py::arg("overrides"))
      .def("__eq__", &same_scene, py::is_operator(),
           "Equal: the same text, overrides and folder, and meshes of the same geometry.")
      .def(
          "__hash__",
          [](const PyScene& s) {
            return std::hash<std::string>{}(s.absolute_path + '\n' + s.text);
          },
          "A hash consistent with ==.")
      .def(py::pickle(&pickled, &unpickled))
      .def("__repr__", [](const PyScene& s) {
        return "<softplan.Scene " + s.scene.name + " (" + s.path + ")>";
      });

  m.def("_load_scene", &load_file, py::arg("path"));
}

}  // namespace softplan::python
