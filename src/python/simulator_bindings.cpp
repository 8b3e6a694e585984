// softplan.Simulator: a scene's body on one backend, stepped from Python.

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <stdexcept>

#include "python/bindings.hpp"
#include "run/surface_strain.hpp"
#include "sim/material_monitor.hpp"
#include "sim/soft_body_model.hpp"
#include "softplan/base/result.hpp"
#include "softplan/run/run_context.hpp"

namespace softplan::python {
namespace {

// step() releases the GIL, so another Python thread could reach the same simulator meanwhile:
// while `stepping` is set every other call raises RuntimeError instead of racing the step.
struct PySimulator {
  std::unique_ptr<run::RunContext> context;
  std::unique_ptr<std::atomic<bool>> stepping = std::make_unique<std::atomic<bool>>(false);

  void check_idle() const {
    if (stepping->load())
      throw std::runtime_error(
          "this Simulator is stepping in another thread; give each thread a Simulator of its own");
  }
  Simulator& sim() {
    check_idle();
    return context->simulator();
  }
  [[nodiscard]] const Simulator& sim() const {
    check_idle();
    return context->simulator();
  }
};

// Clears the flag when a step ends, after the GIL is back (its release is destroyed first).
class SteppingGuard {
 public:
  explicit SteppingGuard(std::atomic<bool>& flag) : flag_(flag) {}
  SteppingGuard(const SteppingGuard&) = delete;
  SteppingGuard& operator=(const SteppingGuard&) = delete;
  ~SteppingGuard() { flag_.store(false); }

 private:
  std::atomic<bool>& flag_;
};

struct PySnapshot {
  SimSnapshot snapshot;
};

std::string soft_obstacle_name(const Scene& scene, std::size_t i) {
  return i < scene.soft_obstacles.size() ? scene.soft_obstacles[i].name
                                         : "soft_obstacle_" + std::to_string(i);
}

// An obstacle by its index (negative from the end, as Python's) or by its name.
std::size_t soft_obstacle_index(const PySimulator& s, const py::object& which) {
  const std::size_t count = s.sim().soft_obstacle_count();
  if (py::isinstance<py::str>(which)) {
    const auto name = which.cast<std::string>();
    for (std::size_t i = 0; i < count; ++i)
      if (soft_obstacle_name(s.context->scene(), i) == name) return i;
    throw py::key_error("no soft obstacle named `" + name + "`");
  }
  if (py::isinstance<py::bool_>(which) || !py::isinstance<py::int_>(which))
    throw py::type_error("a soft obstacle is an int index or a str name");
  auto i = which.cast<long long>();
  if (i < 0) i += static_cast<long long>(count);
  if (i < 0 || i >= static_cast<long long>(count))
    throw py::index_error("soft obstacle index " + std::to_string(which.cast<long long>()) +
                          " out of range (" + std::to_string(count) + " soft obstacles)");
  return static_cast<std::size_t>(i);
}

py::array_t<double> soft_obstacle_positions(const PySimulator& s, const py::object& which) {
  return vec3_array(s.sim().soft_obstacle_positions(soft_obstacle_index(s, which)));
}

py::array_t<std::int32_t> soft_obstacle_faces(const PySimulator& s, const py::object& which) {
  const SoftBodyModel* model = s.sim().soft_obstacle_model(soft_obstacle_index(s, which));
  const std::size_t n = model != nullptr ? model->faces.size() : 0;
  py::array_t<std::int32_t> out({static_cast<py::ssize_t>(n), py::ssize_t{3}});
  std::int32_t* f = out.mutable_data();
  for (std::size_t k = 0; k < n; ++k)
    for (const std::int32_t v : model->faces[k]) *f++ = v;
  return out;
}

PySimulator make(const PyScene& scene, const std::string& backend) {
  run::RunOverrides overrides;
  overrides.backend = backend;
  Result<run::RunContext> context = run::RunContext::create(scene.scene, overrides);
  if (!context.ok()) raise_scene_error(context.diagnostics());
  return PySimulator{std::make_unique<run::RunContext>(std::move(context).value())};
}

py::dict status_dict(const SimStatus& s) {
  py::dict d;
  d["ok"] = s.ok();
  d["step"] = s.step;
  d["node"] = s.node;
  d["quantity"] = s.quantity;
  d["value"] = s.value;
  d["message"] = s.message;
  return d;
}

py::dict stats_dict(const StepStats& s) {
  py::dict d;
  d["volume"] = s.volume;
  d["volume_ratio"] = s.volume_ratio;
  d["pressure"] = s.pressure;
  d["max_spring_strain"] = s.max_spring_strain;
  d["kinetic_energy"] = s.kinetic_energy;
  d["contact_count"] = s.contact_count;
  d["edge_contact_count"] = s.edge_contact_count;
  d["max_penetration"] = s.max_penetration;
  d["solver_iterations"] = s.solver_iterations;
  d["newton_iterations"] = s.newton_iterations;
  d["solver_residual"] = s.solver_residual;
  d["linear_residual"] = s.linear_residual;
  d["substeps"] = s.substeps;
  d["retries"] = s.retries;
  py::dict stages;
  for (const StageTime& t : s.stages) stages[py::str(std::string(t.name))] = t.seconds;
  d["stage_seconds"] = stages;
  return d;
}

// Up to n steps of dt (the scene's when omitted), the GIL released; stops at an unstable step.
// Returns the steps taken.
std::int64_t step(PySimulator& self, std::int64_t n, std::optional<double> dt) {
  if (n < 0) throw py::value_error("n must be >= 0");
  const double h = dt.value_or(self.context->scene().simulation.dt);
  if (!(h > 0.0) || !std::isfinite(h)) throw py::value_error("dt must be a positive finite number");
  Simulator& sim = self.sim();
  if (self.stepping->exchange(true)) self.check_idle();
  const SteppingGuard guard(*self.stepping);
  py::gil_scoped_release release;
  std::int64_t taken = 0;
  while (taken < n && sim.step(h).ok()) ++taken;
  return taken;
}

void set_external_forces(PySimulator& self,
                         const py::array_t<double, py::array::c_style | py::array::forcecast>& f) {
  const std::size_t n = self.sim().model().node_count();
  if (f.ndim() != 2 || f.shape(0) != static_cast<py::ssize_t>(n) || f.shape(1) != 3)
    throw py::value_error("forces must be an array of shape (" + std::to_string(n) + ", 3)");
  const auto a = f.unchecked<2>();
  std::vector<Vec3> forces(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto r = static_cast<py::ssize_t>(i);
    forces[i] = {a(r, 0), a(r, 1), a(r, 2)};
    if (!is_finite(forces[i])) throw py::value_error("forces must be finite");
  }
  self.sim().set_external_forces(forces);
}

void restore(PySimulator& self, const PySnapshot& snapshot) {
  const SnapshotCheck check = self.sim().restore(snapshot.snapshot);
  if (!check.ok()) throw py::value_error("cannot restore: " + check.message);
}

// Seconds for n steps in a tight C++ loop on a fresh simulator of the same scene and backend:
// the baseline of the Python step benchmark (bench/bench_python.py).
double time_steps_in_cpp(const PyScene& scene, const std::string& backend, std::int64_t n) {
  PySimulator sim = make(scene, backend);
  const double dt = sim.context->scene().simulation.dt;  // dt: auto resolved
  py::gil_scoped_release release;
  const auto t0 = std::chrono::steady_clock::now();
  for (std::int64_t i = 0; i < n; ++i) sim.sim().step(dt);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

py::array_t<double> double_array(const std::vector<double>& values) {
  py::array_t<double> out(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

// The element each surface triangle bounds, (F,) int32; empty for a pressure body.
py::array_t<std::int32_t> face_tets(const PySimulator& s) {
  const std::vector<std::int32_t>& tets = s.sim().model().face_tets;
  py::array_t<std::int32_t> out(static_cast<py::ssize_t>(tets.size()));
  std::copy(tets.begin(), tets.end(), out.mutable_data());
  return out;
}

}  // namespace

// long: one chained definition of the Simulator class, a line or two per documented property
void bind_simulator(py::module_& m) {
  py::class_<PySnapshot>(m, "Snapshot", "A simulator state, tagged with its backend and model.")
      .def_property_readonly(
          "backend", [](const PySnapshot& s) { return s.snapshot.backend; },
          "The backend whose state this is.")
      .def_property_readonly(
          "time", [](const PySnapshot& s) { return s.snapshot.state.time; },
          "The simulated time of the state, s.")
      .def_property_readonly(
          "step_count", [](const PySnapshot& s) { return s.snapshot.state.step; },
          "The steps taken up to the state.");

  py::class_<PySimulator>(m, "Simulator",
                          "A scene's soft body on one backend (SI units). One thread at a time: "
                          "a call while another thread steps it raises RuntimeError.")
      .def(py::init(&make), py::arg("scene"), py::arg("backend") = "",
           "The scene's body on `backend` (default: the scene's simulation.backend); SceneError "
           "for an unknown backend.")
      .def("step", &step, py::arg("n") = 1, py::arg("dt") = py::none(),
           "Advance n steps (dt: the scene's by default) with the GIL released; stops early when "
           "the simulation goes unstable (see .status). Returns the steps taken.")
      .def_property_readonly(
          "backend", [](const PySimulator& s) { return std::string(s.sim().backend_name()); },
          "The backend's name.")
      .def_property_readonly(
          "node_count", [](const PySimulator& s) { return s.sim().model().node_count(); },
          "The body's number of nodes N.")
      .def_property_readonly(
          "time", [](const PySimulator& s) { return s.sim().time(); }, "The simulated time, s.")
      .def_property_readonly(
          "dt", [](const PySimulator& s) { return s.context->scene().simulation.dt; },
          "The step step() takes by default (s): simulation.dt, with dt: auto resolved")
      .def_property_readonly(
          "step_count", [](const PySimulator& s) { return s.sim().step_count(); },
          "The steps taken so far.")
      .def_property_readonly(
          "positions", [](const PySimulator& s) { return vec3_array(s.sim().positions()); },
          "The node positions, (N, 3) float64, m (a copy).")
      .def_property_readonly(
          "velocities", [](const PySimulator& s) { return vec3_array(s.sim().velocities()); },
          "The node velocities, (N, 3) float64, m/s (a copy).")
      .def_property_readonly(
          "faces",
          [](const PySimulator& s) {
            const std::vector<Face>& faces = s.sim().model().faces;
            py::array_t<std::int32_t> out({static_cast<py::ssize_t>(faces.size()), py::ssize_t{3}});
            auto a = out.mutable_unchecked<2>();
            for (std::size_t f = 0; f < faces.size(); ++f)
              for (int k = 0; k < 3; ++k)
                a(static_cast<py::ssize_t>(f), k) = faces[f][static_cast<std::size_t>(k)];
            return out;
          },
          "The surface triangles, (F, 3) int32 node indices, counter-clockwise from outside "
          "(a volumetric body: its boundary faces).")
      .def_property_readonly("face_tets", &face_tets,
                             "A volumetric body's element each surface triangle bounds, (F,) "
                             "int32 (empty for a pressure body).")
      .def_property_readonly(
          "element_strain",
          [](const PySimulator& s) {
            return double_array(run::surface_strain(s.sim().model(), s.sim().positions()).element);
          },
          "A volumetric body's max principal strain max |sigma - 1| per element, (T,) float64, "
          "as the strain limit judges it (empty for a pressure body).")
      .def_property_readonly(
          "face_strain",
          [](const PySimulator& s) {
            return double_array(run::surface_strain(s.sim().model(), s.sim().positions()).face);
          },
          "The strain each surface triangle is coloured by, (F,) float64: its element's "
          "element_strain (empty for a pressure body).")
      .def_property_readonly(
          "centroid",
          [](const PySimulator& s) {
            const Vec3 c = mass_centroid(s.sim().model(), s.sim().positions());
            return py::make_tuple(c.x, c.y, c.z);
          },
          "The body's centre of mass (x, y, z), m.")
      .def_property_readonly(
          "material",
          [](const PySimulator& s) {
            const MaterialReading r = measure_material(s.sim().model(), s.sim().positions());
            py::dict d;
            d["max_spring_strain"] = r.max_spring_strain;
            d["volume"] = r.volume;
            d["volume_ratio"] = r.volume_ratio;
            return d;
          },
          "max_spring_strain, volume (m^3) and volume_ratio of the current shape.")
      .def_property_readonly(
          "stats", [](const PySimulator& s) { return stats_dict(s.sim().last_stats()); },
          "The last step's figures: volume, pressure, contacts, solver iterations, stage "
          "seconds, ...")
      .def_property_readonly(
          "status", [](const PySimulator& s) { return status_dict(s.sim().status()); },
          "ok, and for an unstable step: step, node, quantity, value and message.")
      .def_property_readonly(
          "soft_obstacle_names",
          [](const PySimulator& s) {
            std::vector<std::string> names;
            for (std::size_t i = 0; i < s.sim().soft_obstacle_count(); ++i)
              names.push_back(soft_obstacle_name(s.context->scene(), i));
            return names;
          },
          "The soft obstacles' names, in the scene's order (the index of soft_obstacle_positions).")
      .def("soft_obstacle_positions", &soft_obstacle_positions, py::arg("i"),
           "Soft obstacle i's node positions, (N_i, 3) float64, m (a copy); i is an index into "
           "soft_obstacle_names or a name. IndexError / KeyError for an obstacle there is not.")
      .def("soft_obstacle_faces", &soft_obstacle_faces, py::arg("i"),
           "Soft obstacle i's surface triangles, (F_i, 3) int32 indices of its nodes.")
      .def("set_external_forces", &set_external_forces, py::arg("forces"),
           "Per-node forces (N), shape (node_count, 3), applied during the next step only.")
      .def(
          "_render",
          [](const PySimulator& s, int width, int height, const py::object& camera) {
            return render_simulator(s.context->scene(), s.sim(), width, height, camera);
          },
          py::arg("width"), py::arg("height"), py::arg("camera") = py::none())
      .def(
          "snapshot", [](const PySimulator& s) { return PySnapshot{s.sim().snapshot()}; },
          "The current state, for restore().")
      .def("restore", &restore, py::arg("snapshot"),
           "Restore a snapshot of this backend and body model; ValueError otherwise.");

  m.def("_time_steps_in_cpp", &time_steps_in_cpp, py::arg("scene"), py::arg("backend"),
        py::arg("n"));
}

}  // namespace softplan::python
