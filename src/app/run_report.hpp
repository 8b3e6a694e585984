#pragma once
// The files every `softplan run` writes into its output directory, shared by the free run (scenes
// without a task) and the planning loop:
//   report.json     — one JSON object: the RunSummary fields (report_json) plus whatever the
//                     caller adds (the planner adds its path, removed edges, replans, ...);
//   trajectory.csv  — one row per recorded step: the TrajectorySample columns, then the caller's
//                     extra columns.
// Non-finite numbers never reach either file: JSON gets null, and the simulators roll an unstable
// step back, so recorded states are finite.

#include <cstdint>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "softplan/scene/obstacle_field.hpp"
#include "softplan/sim/material_monitor.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan::app {

inline constexpr const char* kReportFileName = "report.json";
inline constexpr const char* kTrajectoryFileName = "trajectory.csv";

// What every run reports (SI units).
struct RunSummary {
  std::string scene_path;
  std::string scene_name;
  std::string backend;
  std::string integrator;     // "semi_implicit_euler" | "rk4" | "implicit_euler"
  std::string status = "ok";  // "ok" | "unstable" (the planner has its own outcomes)
  std::int64_t steps = 0;
  double dt = 0.0;            // s
  double sim_seconds = 0.0;   // simulated time, s
  double wall_seconds = 0.0;  // s
  std::size_t nodes = 0;
  double final_volume_ratio = 1.0;
  double min_volume_ratio = 1.0;         // over the recorded steps
  double max_spring_strain = 0.0;        // over the recorded steps
  double max_penetration = 0.0;          // m, over the recorded steps (material_monitor's measure)
  double final_kinetic_energy = 0.0;     // J
  Vec3 final_centroid;                   // m
  std::optional<SimStatus> instability;  // set when status is "unstable": step, node, quantity
};

const char* integrator_name(Integrator integrator);

// The summary's fields that describe the run before it starts: scene, backend, integrator, dt,
// nodes. Shared by free runs and planning runs.
RunSummary start_summary(const Scene& scene, const Simulator& sim);

// A finite number, or null.
nlohmann::json finite_or_null(double value);
nlohmann::json vec3_json(const Vec3& v);

// The summary as a JSON object; callers add their own fields before writing it.
nlohmann::json report_json(const RunSummary& summary);

// Writes `report` to DIR/report.json (pretty, 2-space indent). False with `error` set on failure.
bool write_report(const std::string& dir, const nlohmann::json& report, std::string& error);

// One trajectory row.
struct TrajectorySample {
  double time = 0.0;  // s
  Vec3 centroid;      // m, mass-weighted
  double volume_ratio = 1.0;
  double max_spring_strain = 0.0;
  std::int32_t contacts = 0;    // vertex + edge contacts of the last step
  double kinetic_energy = 0.0;  // J
};

// Reads a sample from the simulator: the material monitor's strain and volume (the same code for
// every backend), the backend's contact count and kinetic energy. `time` is passed in because a
// planning run's clock is cumulative across snapshot restores.
TrajectorySample sample_simulator(const Simulator& sim, double time,
                                  MaterialReading* reading = nullptr);

// Writes DIR/trajectory.csv row by row.
class TrajectoryWriter {
 public:
  TrajectoryWriter() = default;
  TrajectoryWriter(const TrajectoryWriter&) = delete;
  TrajectoryWriter& operator=(const TrajectoryWriter&) = delete;
  ~TrajectoryWriter();

  // Opens (truncates) DIR/trajectory.csv and writes the header: time, centroid_x/y/z,
  // volume_ratio, max_strain, contacts, kinetic_energy, then `extra_columns`.
  bool open(const std::string& dir, std::vector<std::string> extra_columns, std::string& error);
  // `extra` must have one value per extra column (missing ones are written empty).
  void write(const TrajectorySample& sample, std::span<const double> extra = {});
  // Flushes and closes; false if any write failed.
  bool close(std::string& error);
  [[nodiscard]] std::size_t rows() const { return rows_; }

 private:
  std::FILE* file_ = nullptr;
  std::string path_;
  std::size_t extra_count_ = 0;
  std::size_t rows_ = 0;
  bool failed_ = false;
};

}  // namespace softplan::app
