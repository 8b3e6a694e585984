#include "run/run_outputs.hpp"

#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>
#include <vector>

#include "base/number_text.hpp"
#include "base/output_file.hpp"
#include "run/run_directory.hpp"
#include "softplan/run/report_json.hpp"
#include "softplan/run/run.hpp"

namespace softplan::run {
namespace {

// Empty cell for a non-finite value; simulators never hand out non-finite states.
void write_number(std::FILE* file, double value) {
  std::fputs(round_trip_text(value).c_str(), file);
}

// Opens DIR/NAME.partial as a new file (never a link's target); null with `error` set.
std::FILE* open_partial(const std::string& dir, const char* name, std::string& path,
                        std::string& partial, std::string& error) {
  if (!ensure_directory(dir, error)) return nullptr;
  path = (std::filesystem::path(dir) / name).string();
  partial = path + kPartialSuffix;
  const int fd = create_output_file(partial, error);
  if (fd < 0) return nullptr;
  std::FILE* file = ::fdopen(fd, "wb");
  if (file == nullptr) {
    error = "cannot write `" + partial + "`: " + std::strerror(errno);
    ::close(fd);
  }
  return file;
}

// Flushes, syncs and closes `file`, then renames `partial` to `path`; `failure`: an earlier
// write's reason (non-empty: the file failed already).
bool close_partial(std::FILE* file, const std::string& path, const std::string& partial,
                   std::string failure, std::string& error) {
  const bool failed = !failure.empty();
  const bool flushed = std::fflush(file) == 0;
  if (!flushed && !failed) failure = std::strerror(errno);
  // Synced before the rename: after a power cut the name holds a whole file or none.
  const bool synced = flushed && ::fsync(::fileno(file)) == 0;
  if (flushed && !synced && !failed) failure = std::strerror(errno);
  const bool closed = std::fclose(file) == 0;
  if (!closed && !failed && synced) failure = std::strerror(errno);
  if (failed || !synced || !closed) {
    error = "writing `" + partial + "` failed: " + failure;
    return false;
  }
  if (std::rename(partial.c_str(), path.c_str()) != 0) {
    error = "cannot rename `" + partial + "` to `" + path + "`: " + std::strerror(errno);
    return false;
  }
  return true;
}

// A name as one CSV cell: quoted (quotes doubled) when it holds a comma, quote or line break.
std::string csv_cell(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

}  // namespace

bool ensure_directory(const std::string& dir, std::string& error) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    error = "cannot create output directory `" + dir + "`: " + ec.message();
    return false;
  }
  return true;
}

bool write_text_file(const std::string& dir, const std::string& name, const std::string& text,
                     std::string& error) {
  if (!ensure_directory(dir, error)) return false;
  return write_file_atomically((std::filesystem::path(dir) / name).string(), text, error);
}

TrajectoryFile::~TrajectoryFile() {
  if (file_ != nullptr) std::fclose(file_);
}

bool TrajectoryFile::open(const std::string& dir, bool planning, std::string& error) {
  if (!ensure_directory(dir, error)) return false;
  path_ = (std::filesystem::path(dir) / kTrajectoryFileName).string();
  partial_ = path_ + kPartialSuffix;
  // A new file, never a link's target (softplan/base/output_file.hpp).
  const int fd = create_output_file(partial_, error);
  if (fd < 0) return false;
  file_ = ::fdopen(fd, "wb");
  if (file_ == nullptr) {
    error = "cannot write `" + partial_ + "`: " + std::strerror(errno);
    ::close(fd);
    return false;
  }
  planning_ = planning;
  std::fputs(
      "time,centroid_x,centroid_y,centroid_z,volume_ratio,max_strain,contacts,kinetic_energy,"
      "tunnelled_nodes",
      file_);
  if (planning_) std::fputs(",segment_from,segment_to,returning", file_);
  std::fputc('\n', file_);
  return true;
}

void TrajectoryFile::on_step(const run::StepRecord& r) {
  if (file_ == nullptr) return;
  const double values[] = {r.time,       r.centroid.x,   r.centroid.y,
                           r.centroid.z, r.volume_ratio, r.max_spring_strain};
  for (std::size_t k = 0; k < std::size(values); ++k) {
    if (k > 0) std::fputc(',', file_);
    write_number(file_, values[k]);
  }
  std::fprintf(file_, ",%d,", static_cast<int>(r.contacts));
  write_number(file_, r.kinetic_energy);
  std::fprintf(file_, ",%d", static_cast<int>(r.tunnelled_nodes));
  if (planning_)
    std::fprintf(file_, ",%d,%d,%d", r.segment_from, r.segment_to, r.returning ? 1 : 0);
  if (std::fputc('\n', file_) == EOF && !failed_) {
    failed_ = true;
    failure_ = std::strerror(errno);
  }
}

bool TrajectoryFile::close(std::string& error) {
  if (file_ == nullptr) return !failed_;
  const bool flushed = std::fflush(file_) == 0;
  if (!flushed && !failed_) failure_ = std::strerror(errno);
  // Synced before the rename: after a power cut the name holds a whole file or none.
  const bool synced = flushed && ::fsync(::fileno(file_)) == 0;
  if (flushed && !synced && !failed_) failure_ = std::strerror(errno);
  const bool closed = std::fclose(file_) == 0;
  if (!closed && !failed_ && synced) failure_ = std::strerror(errno);
  file_ = nullptr;
  if (failed_ || !synced || !closed) {
    error = "writing `" + partial_ + "` failed: " + failure_;
    return false;
  }
  // Complete: only now does the folder hold a trajectory.csv (a rename replaces a link there
  // itself, never its target).
  if (std::rename(partial_.c_str(), path_.c_str()) != 0) {
    error = "cannot rename `" + partial_ + "` to `" + path_ + "`: " + std::strerror(errno);
    return false;
  }
  return true;
}

SoftObstaclesFile::~SoftObstaclesFile() {
  if (file_ != nullptr) std::fclose(file_);
}

bool SoftObstaclesFile::open(const std::string& dir, const std::vector<std::string>& names,
                             std::string& error) {
  file_ = open_partial(dir, kSoftObstaclesFileName, path_, partial_, error);
  if (file_ == nullptr) return false;
  names_.clear();
  for (const std::string& name : names) names_.push_back(csv_cell(name));
  std::fputs(
      "time,obstacle,centroid_x,centroid_y,centroid_z,volume_ratio,max_strain,max_displacement,"
      "elastic_energy\n",
      file_);
  return true;
}

void SoftObstaclesFile::on_step(const run::StepRecord& r) {
  if (file_ == nullptr) return;
  for (std::size_t i = 0; i < r.soft_obstacles.size(); ++i) {
    const SoftObstacleState& o = r.soft_obstacles[i];
    write_number(file_, r.time);
    std::fputc(',', file_);
    std::fputs(i < names_.size() ? names_[i].c_str() : std::to_string(i).c_str(), file_);
    const double values[] = {o.centroid.x,    o.centroid.y,        o.centroid.z,
                             o.volume_ratio,  o.max_spring_strain, o.max_displacement,
                             o.elastic_energy};
    for (const double v : values) {
      std::fputc(',', file_);
      write_number(file_, v);
    }
    if (std::fputc('\n', file_) == EOF && !failed_) {
      failed_ = true;
      failure_ = std::strerror(errno);
    }
  }
}

bool SoftObstaclesFile::close(std::string& error) {
  if (file_ == nullptr) return !failed_;
  std::FILE* file = file_;
  file_ = nullptr;
  return close_partial(file, path_, partial_, failed_ ? failure_ : std::string(), error);
}

bool run_into_directory(run::RunContext& context, const run::PlanningOptions& options,
                        const std::string& dir, run::Observers extra_observers,
                        run::RunResult& result, std::string& error) {
  TrajectoryFile trajectory;
  if (!trajectory.open(dir, context.scene().task.has_value(), error)) return false;
  std::vector<run::RunObserver*> observers{&trajectory};
  SoftObstaclesFile world;
  const bool soft = context.simulator().soft_obstacle_count() > 0;
  if (soft) {
    std::vector<std::string> names;
    for (const SoftObstacle& o : context.scene().soft_obstacles) names.push_back(o.name);
    if (!world.open(dir, names, error)) return false;
    observers.push_back(&world);
  }
  observers.insert(observers.end(), extra_observers.begin(), extra_observers.end());
  result = run::run_scene(context, options, observers);
  if (!trajectory.close(error)) return false;
  if (soft && !world.close(error)) return false;
  return write_text_file(dir, kReportFileName, run::report_json(result), error);
}

}  // namespace softplan::run
