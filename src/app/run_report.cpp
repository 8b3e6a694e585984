#include "app/run_report.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <system_error>

namespace softplan::app {
namespace {

// Shortest text that reads back to the same double (17 significant digits at most).
void write_number(std::FILE* file, double value) {
  if (!std::isfinite(value)) return;  // empty cell; simulators never hand out non-finite states
  char buffer[32];
  for (int precision = 9; precision <= 17; precision += 8) {
    std::snprintf(buffer, sizeof buffer, "%.*g", precision, value);
    if (precision == 17 || std::strtod(buffer, nullptr) == value) break;
  }
  std::fputs(buffer, file);
}

bool ensure_directory(const std::string& dir, std::string& error) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    error = "cannot create output directory `" + dir + "`: " + ec.message();
    return false;
  }
  return true;
}

}  // namespace

RunSummary start_summary(const Scene& scene, const Simulator& sim) {
  RunSummary summary;
  summary.scene_path = scene.source_path;
  summary.scene_name = scene.name;
  summary.backend = std::string(sim.backend_name());
  summary.integrator = integrator_name(scene.simulation.integrator);
  summary.dt = scene.simulation.dt;
  summary.nodes = sim.model().node_count();
  return summary;
}

const char* integrator_name(Integrator integrator) {
  switch (integrator) {
    case Integrator::kSemiImplicitEuler:
      return "semi_implicit_euler";
    case Integrator::kRk4:
      return "rk4";
    case Integrator::kImplicitEuler:
      return "implicit_euler";
  }
  return "unknown";
}

nlohmann::json finite_or_null(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

nlohmann::json vec3_json(const Vec3& v) {
  return nlohmann::json::array({finite_or_null(v.x), finite_or_null(v.y), finite_or_null(v.z)});
}

nlohmann::json report_json(const RunSummary& s) {
  nlohmann::json j;
  j["status"] = s.status;
  j["scene"] = s.scene_path;
  j["scene_name"] = s.scene_name;
  j["backend"] = s.backend;
  j["integrator"] = s.integrator;
  j["steps"] = s.steps;
  j["dt"] = finite_or_null(s.dt);
  j["nodes"] = s.nodes;
  j["simulated_seconds"] = finite_or_null(s.sim_seconds);
  j["wall_seconds"] = finite_or_null(s.wall_seconds);
  j["final_volume_ratio"] = finite_or_null(s.final_volume_ratio);
  j["min_volume_ratio"] = finite_or_null(s.min_volume_ratio);
  j["max_spring_strain"] = finite_or_null(s.max_spring_strain);
  j["max_penetration"] = finite_or_null(s.max_penetration);
  j["final_kinetic_energy"] = finite_or_null(s.final_kinetic_energy);
  j["final_centroid"] = vec3_json(s.final_centroid);
  if (s.instability) {
    const SimStatus& u = *s.instability;
    j["instability"] = {{"step", u.step},
                        {"node", u.node},
                        {"quantity", u.quantity},
                        {"value", finite_or_null(u.value)},
                        {"message", u.message}};
  } else {
    j["instability"] = nullptr;
  }
  return j;
}

bool write_report(const std::string& dir, const nlohmann::json& report, std::string& error) {
  if (!ensure_directory(dir, error)) return false;
  const std::string path = (std::filesystem::path(dir) / kReportFileName).string();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) {
    error = "cannot write `" + path + "`";
    return false;
  }
  out << report.dump(2) << '\n';
  out.close();
  if (!out) {
    error = "writing `" + path + "` failed";
    return false;
  }
  return true;
}

TrajectorySample sample_simulator(const Simulator& sim, double time, MaterialReading* reading) {
  const MaterialReading r = measure_material(sim.model(), sim.positions());
  if (reading != nullptr) *reading = r;
  const StepStats& stats = sim.last_stats();
  TrajectorySample s;
  s.time = time;
  s.centroid = mass_centroid(sim.model(), sim.positions());
  s.volume_ratio = r.volume_ratio;
  s.max_spring_strain = r.max_spring_strain;
  s.contacts = stats.contact_count + stats.edge_contact_count;
  s.kinetic_energy = stats.kinetic_energy;
  return s;
}

TrajectoryWriter::~TrajectoryWriter() {
  if (file_ != nullptr) std::fclose(file_);
}

bool TrajectoryWriter::open(const std::string& dir, std::vector<std::string> extra_columns,
                            std::string& error) {
  if (!ensure_directory(dir, error)) return false;
  path_ = (std::filesystem::path(dir) / kTrajectoryFileName).string();
  file_ = std::fopen(path_.c_str(), "wb");
  if (file_ == nullptr) {
    error = "cannot write `" + path_ + "`";
    return false;
  }
  std::fputs(
      "time,centroid_x,centroid_y,centroid_z,volume_ratio,max_strain,contacts,kinetic_energy",
      file_);
  for (const std::string& column : extra_columns) {
    std::fputc(',', file_);
    std::fputs(column.c_str(), file_);
  }
  std::fputc('\n', file_);
  extra_count_ = extra_columns.size();
  return true;
}

void TrajectoryWriter::write(const TrajectorySample& s, std::span<const double> extra) {
  if (file_ == nullptr) return;
  const double values[] = {s.time,       s.centroid.x,   s.centroid.y,
                           s.centroid.z, s.volume_ratio, s.max_spring_strain};
  for (std::size_t k = 0; k < std::size(values); ++k) {
    if (k > 0) std::fputc(',', file_);
    write_number(file_, values[k]);
  }
  std::fprintf(file_, ",%d,", static_cast<int>(s.contacts));
  write_number(file_, s.kinetic_energy);
  for (std::size_t k = 0; k < extra_count_; ++k) {
    std::fputc(',', file_);
    if (k < extra.size()) write_number(file_, extra[k]);
  }
  if (std::fputc('\n', file_) == EOF) failed_ = true;
  ++rows_;
}

bool TrajectoryWriter::close(std::string& error) {
  if (file_ == nullptr) return !failed_;
  const bool flushed = std::fflush(file_) == 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (failed_ || !flushed || !closed) {
    error = "writing `" + path_ + "` failed";
    return false;
  }
  return true;
}

}  // namespace softplan::app
