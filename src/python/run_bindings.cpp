// softplan.run: a whole run (free or planning) through the run API, the GIL released while it
// simulates and plans; a step callback gets the GIL back for each record. An exception from the
// callback, or Ctrl-C (Python's pending SIGINT, checked every kSignalCheckSteps records), stops
// the run at its next step through the run's interrupt flag; the exception is raised when the
// run returns.

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <atomic>
#include <optional>

#include "python/bindings.hpp"
#include "run/node_record.hpp"
#include "run/report_names.hpp"
#include "scene/scene_enums.hpp"
#include "sim/soft_body_model.hpp"
#include "softplan/base/result.hpp"
#include "softplan/run/report_json.hpp"
#include "softplan/run/run.hpp"

namespace softplan::python {
namespace {

// The records as columns, and the user's callback.
constexpr std::size_t kSignalCheckSteps = 1000;

class Collector final : public run::RunObserver {
 public:
  explicit Collector(py::object on_step) : on_step_(std::move(on_step)) {}

  [[nodiscard]] const std::atomic<int>* interrupt() const { return &interrupt_; }

  void on_step(const run::StepRecord& r) override {
    time.push_back(r.time);
    centroid.push_back(r.centroid);
    volume_ratio.push_back(r.volume_ratio);
    max_strain.push_back(r.max_spring_strain);
    contacts.push_back(r.contacts);
    kinetic_energy.push_back(r.kinetic_energy);
    max_penetration.push_back(r.max_penetration);
    tunnelled_nodes.push_back(r.tunnelled_nodes);
    segment_from.push_back(r.segment_from);
    segment_to.push_back(r.segment_to);
    returning.push_back(r.returning ? 1 : 0);
    if (error_) return;
    const bool check_signals = time.size() % kSignalCheckSteps == 0;
    if (on_step_.is_none() && !check_signals) return;
    py::gil_scoped_acquire gil;
    try {
      if (check_signals && PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (!on_step_.is_none()) on_step_(record_dict(r));
    } catch (py::error_already_set& e) {
      // Not called again; the run stops at its next step and the error is raised when it returns.
      error_.emplace(std::move(e));
      interrupt_.store(1, std::memory_order_relaxed);
    }
  }

  void rethrow() {
    if (error_) {
      py::error_already_set e = std::move(*error_);
      error_.reset();
      throw e;
    }
  }

  std::vector<double> time, volume_ratio, max_strain, kinetic_energy, max_penetration;
  std::vector<Vec3> centroid;
  std::vector<std::int32_t> contacts, tunnelled_nodes, segment_from, segment_to, returning;

 private:
  static py::dict record_dict(const run::StepRecord& r) {
    py::dict d;
    d["index"] = r.index;
    d["time"] = r.time;
    d["centroid"] = py::make_tuple(r.centroid.x, r.centroid.y, r.centroid.z);
    d["volume_ratio"] = r.volume_ratio;
    d["max_spring_strain"] = r.max_spring_strain;
    d["contacts"] = r.contacts;
    d["kinetic_energy"] = r.kinetic_energy;
    d["max_penetration"] = r.max_penetration;
    d["tunnelled_nodes"] = r.tunnelled_nodes;
    d["segment_from"] = r.segment_from;
    d["segment_to"] = r.segment_to;
    d["returning"] = r.returning;
    d["replans"] = r.replans;
    return d;
  }

  py::object on_step_;
  std::optional<py::error_already_set> error_;
  std::atomic<int> interrupt_{0};
};

template <class T>
py::array_t<T> column(const std::vector<T>& values) {
  py::array_t<T> out(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

py::dict trajectory_dict(const Collector& c) {
  py::dict d;
  d["time"] = column(c.time);
  d["centroid"] = vec3_array(c.centroid);
  d["volume_ratio"] = column(c.volume_ratio);
  d["max_strain"] = column(c.max_strain);
  d["contacts"] = column(c.contacts);
  d["kinetic_energy"] = column(c.kinetic_energy);
  d["max_penetration"] = column(c.max_penetration);
  d["tunnelled_nodes"] = column(c.tunnelled_nodes);
  d["segment_from"] = column(c.segment_from);
  d["segment_to"] = column(c.segment_to);
  d["returning"] = column(c.returning);
  return d;
}

py::object roadmap_dict(const run::RunResult& result) {
  if (!result.planning) return py::none();
  const run::PlanningReport& p = *result.planning;
  py::array_t<std::int32_t> edges({static_cast<py::ssize_t>(p.final_edges.size()), py::ssize_t{2}});
  std::int32_t* e = edges.mutable_data();
  for (const RoadmapEdge& edge : p.final_edges) {
    *e++ = edge.a;
    *e++ = edge.b;
  }
  py::dict d;
  d["milestones"] = vec3_array(p.final_milestones);
  d["edges"] = edges;
  d["path"] = column(p.path);
  d["path_positions"] = vec3_array(p.path_positions);
  return d;
}

// record= "nodes" | "nodes_and_velocities": the body's state every `every` steps (node_record.hpp).
std::optional<run::NodeMemory> node_memory(const std::optional<std::string>& record,
                                           std::int64_t every) {
  if (every < 1) throw py::value_error("every must be a whole number >= 1");
  if (!record) return std::nullopt;
  if (*record != "nodes" && *record != "nodes_and_velocities")
    throw py::value_error("unknown record `" + *record +
                          "`; expected None, \"nodes\" or \"nodes_and_velocities\"");
  return std::optional<run::NodeMemory>(std::in_place, every, *record == "nodes_and_velocities");
}

// The most bytes the record can take: the steps simulation.max_time / dt allows (recovery halvings
// of dt can add steps beyond it), sampled every `every` steps, plus step 0 and the last.
double record_bytes_bound(const run::RunContext& context, const run::NodeMemory& memory) {
  const SimulationSettings& sim = context.scene().simulation;
  const double steps = std::ceil(sim.max_time / sim.dt);
  const double kept = std::floor(steps / static_cast<double>(memory.every())) + 2.0;
  return kept * static_cast<double>(context.model().node_count()) * 24.0 *
         (memory.velocities() ? 2.0 : 1.0);
}

py::object nodes_dict(const run::NodeMemory* memory, const run::RunContext& context) {
  if (memory == nullptr) return py::none();
  const std::size_t n = context.model().node_count();
  const auto t = static_cast<py::ssize_t>(memory->steps.size());
  const auto nodes = static_cast<py::ssize_t>(n);
  auto cube = [&](const std::vector<double>& values) {
    py::array_t<double> out({t, nodes, py::ssize_t{3}});
    std::copy(values.begin(), values.end(), out.mutable_data());
    return out;
  };
  const std::vector<Face>& faces = context.model().faces;
  py::array_t<std::int32_t> face_array({static_cast<py::ssize_t>(faces.size()), py::ssize_t{3}});
  std::int32_t* f = face_array.mutable_data();
  for (const Face& face : faces)
    for (const std::int32_t i : face) *f++ = i;
  py::dict d;
  d["steps"] = column(memory->steps);
  d["times"] = column(memory->times);
  d["world_times"] = column(memory->world_times);
  d["positions"] = cube(memory->position_values);
  d["velocities"] = memory->velocities() ? py::object(cube(memory->velocity_values)) : py::none();
  d["faces"] = face_array;
  d["masses"] = column(context.model().masses);
  d["every"] = memory->every();
  return d;
}

// Each soft obstacle's node positions as the run left them, by name (scene order).
py::dict final_world(const run::RunContext& context) {
  py::dict d;
  const Simulator& sim = context.simulator();
  const std::vector<SoftObstacle>& obstacles = context.scene().soft_obstacles;
  for (std::size_t i = 0; i < sim.soft_obstacle_count(); ++i) {
    const std::string name =
        i < obstacles.size() ? obstacles[i].name : "soft_obstacle_" + std::to_string(i);
    d[py::str(name)] = vec3_array(sim.soft_obstacle_positions(i));
  }
  return d;
}

template <class E>
std::optional<E> parse_option(const EnumTable<E>& table, const std::optional<std::string>& name,
                              const char* what) {
  if (!name) return std::nullopt;
  const std::optional<E> value = table.parse(*name);
  if (!value)
    throw py::value_error(std::string("unknown ") + what + " `" + *name +
                          "`; expected one of: " + table.joined(", "));
  return value;
}

py::dict run_scene(const PyScene& scene, const std::string& backend,
                   const std::optional<std::string>& planner,
                   const std::optional<std::string>& follower, std::optional<unsigned> seed,
                   const std::string& return_mode, const py::object& on_step,
                   std::optional<double> max_wall_seconds, const std::string& roadmap_cache,
                   const std::optional<std::string>& record, std::int64_t every,
                   double max_record_bytes) {
  std::optional<run::NodeMemory> memory = node_memory(record, every);
  run::RunOverrides overrides;
  overrides.backend = backend;
  overrides.planner = parse_option(kPlannerKinds, planner, "planner");
  overrides.follower = parse_option(kFollowerKinds, follower, "follower");
  overrides.seed = seed;
  if (max_wall_seconds && !(*max_wall_seconds >= 0.0))
    throw py::value_error("max_wall_seconds must be a number >= 0");
  overrides.max_wall_seconds = max_wall_seconds;
  run::PlanningOptions options;
  options.return_mode = *parse_option(run::kReturnModes, return_mode, "return mode");
  options.roadmap_cache_dir = roadmap_cache;
  // Building the body and the backend's world is part of the run: other threads go on meanwhile
  // (the Scene is read-only, so sharing it needs no lock).
  Result<run::RunContext> context = [&] {
    const py::gil_scoped_release release;
    return run::RunContext::create(scene.scene, overrides);
  }();
  if (!context.ok()) raise_scene_error(context.diagnostics());
  if (memory && record_bytes_bound(context.value(), *memory) > max_record_bytes) {
    const auto bytes = static_cast<long long>(record_bytes_bound(context.value(), *memory));
    throw py::value_error("record would take up to " + std::to_string(bytes) +
                          " bytes (simulation.max_time / dt steps, every " + std::to_string(every) +
                          "), more than max_record_bytes = " +
                          std::to_string(static_cast<long long>(max_record_bytes)) +
                          "; record every more steps, or raise max_record_bytes");
  }
  Collector collector(on_step);
  context->set_interrupt(collector.interrupt());
  std::vector<run::RunObserver*> observers{&collector};
  if (memory) observers.push_back(&*memory);
  run::RunResult result;
  {
    py::gil_scoped_release release;
    result = run::run_scene(context.value(), options, observers);
  }
  collector.rethrow();
  py::dict out;
  out["report_json"] = run::report_json(result);
  out["trajectory"] = trajectory_dict(collector);
  out["roadmap"] = roadmap_dict(result);
  out["nodes"] = nodes_dict(memory ? &*memory : nullptr, context.value());
  out["soft_obstacle_positions"] = final_world(context.value());
  return out;
}

}  // namespace

void bind_run(py::module_& m) {
  m.def("_run", &run_scene, py::arg("scene"), py::arg("backend") = "",
        py::arg("planner") = py::none(), py::arg("follower") = py::none(),
        py::arg("seed") = py::none(), py::arg("return_mode") = "drive",
        py::arg("on_step") = py::none(), py::arg("max_wall_seconds") = py::none(),
        py::arg("roadmap_cache") = "", py::arg("record") = py::none(), py::arg("every") = 1,
        py::arg("max_record_bytes") = 2.0 * 1024 * 1024 * 1024);
}

}  // namespace softplan::python
