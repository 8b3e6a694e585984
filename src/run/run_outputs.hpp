#pragma once
// The files of a run directory, written from the run layer's records and result:
//   trajectory.csv  one row per StepRecord: time, centroid_x/y/z, volume_ratio, max_strain,
//                   contacts, kinetic_energy, and for planning runs segment_from, segment_to,
//                   returning;
//   soft_obstacles.csv  worlds with soft obstacles only: one row per soft obstacle per
//                   StepRecord (time, obstacle, centroid_x/y/z, volume_ratio, max_strain,
//                   max_displacement, elastic_energy);
//   report.json     run::report_json(result) (docs/report.schema.json).
// Numbers are written in the shortest form that reads back to the same double.

#include <cstdio>
#include <string>
#include <vector>

#include "softplan/run/run.hpp"

namespace softplan::run {

inline constexpr const char* kReportFileName = "report.json";
inline constexpr const char* kTrajectoryFileName = "trajectory.csv";
inline constexpr const char* kSoftObstaclesFileName = "soft_obstacles.csv";

// Creates `dir` (and its parents). False with `error` set on failure.
bool ensure_directory(const std::string& dir, std::string& error);

// Writes `text` to DIR/NAME through DIR/NAME.partial and a rename. False with `error` set on
// failure (naming the file and the reason).
bool write_text_file(const std::string& dir, const std::string& name, const std::string& text,
                     std::string& error);

class TrajectoryFile final : public run::RunObserver {
 public:
  TrajectoryFile() = default;
  ~TrajectoryFile() override;

  // Opens (truncates) DIR/trajectory.csv.partial and writes the header; `planning` adds the
  // segment columns.
  bool open(const std::string& dir, bool planning, std::string& error);
  void on_step(const run::StepRecord& record) override;
  // Flushes, closes and renames the file to DIR/trajectory.csv; false (the error naming the file
  // and the OS's reason) if any write failed.
  bool close(std::string& error);

 private:
  std::FILE* file_ = nullptr;
  std::string path_;
  std::string partial_;
  std::string failure_;  // the first write error's reason
  bool planning_ = false;
  bool failed_ = false;
};

// soft_obstacles.csv (see the file comment), written like trajectory.csv.
class SoftObstaclesFile final : public run::RunObserver {
 public:
  SoftObstaclesFile() = default;
  ~SoftObstaclesFile() override;
  SoftObstaclesFile(const SoftObstaclesFile&) = delete;
  SoftObstaclesFile& operator=(const SoftObstaclesFile&) = delete;

  // Opens DIR/soft_obstacles.csv.partial and writes the header; `names`: the obstacles' names in
  // scene order (the `obstacle` column, quoted when a name needs it).
  bool open(const std::string& dir, const std::vector<std::string>& names, std::string& error);
  void on_step(const run::StepRecord& record) override;
  // Closes and renames it to DIR/soft_obstacles.csv; false (naming the file) if a write failed.
  bool close(std::string& error);

 private:
  std::FILE* file_ = nullptr;
  std::string path_;
  std::string partial_;
  std::string failure_;
  std::vector<std::string> names_;  // as CSV cells
  bool failed_ = false;
};

// trajectory.csv while the run goes, then report.json: the files `run` and `compare` leave in a
// run directory. Returns false with `error` set when a file cannot be written.
bool run_into_directory(run::RunContext& context, const run::PlanningOptions& options,
                        const std::string& dir, run::Observers extra_observers,
                        run::RunResult& result, std::string& error);

}  // namespace softplan::run
