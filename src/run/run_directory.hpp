#pragma once
// A run folder owned by one process at a time, never mixing two runs, and never touching what
// softplan did not write (output_folder.hpp):
//   - an advisory lock (flock on DIR/.softplan.lock, opened with O_NOFOLLOW, released when the
//     process ends however it ends): a second run into a folder in use fails at once and names
//     the holder's pid;
//   - DIR/.softplan-outputs lists what softplan wrote there; a folder holding anything else (a
//     user's file, a symbolic link) is refused before anything moves;
//   - what an earlier run left there (exactly the listed entries) is moved aside into
//     DIR/previous/, itself listed and marked, replacing an older previous/ only when it is
//     softplan's to the bottom; a previous/ holding anything else stops the run;
//   - files are written to DIR/NAME.partial and renamed into place when complete
//     (write_file_atomically; TrajectoryFile renames at close), so a killed run leaves
//     *.partial files, never a torn report.json or trajectory.csv.

#include <string>
#include <vector>

#include "base/output_file.hpp"

namespace softplan::run {

inline constexpr const char* kLockFileName = ".softplan.lock";
inline constexpr const char* kPreviousDirName = "previous";
// Marks a previous/ folder as softplan's own (only such a folder is ever replaced).
inline constexpr const char* kPreviousMarker = ".softplan-previous";

class RunDirectory {
 public:
  RunDirectory() = default;
  ~RunDirectory();
  RunDirectory(RunDirectory&& other) noexcept;
  RunDirectory& operator=(RunDirectory&& other) noexcept;
  RunDirectory(const RunDirectory&) = delete;
  RunDirectory& operator=(const RunDirectory&) = delete;

  // Creates DIR, takes its lock, moves an earlier run's listed outputs aside and lists
  // `outputs` (names relative to DIR: what this command may write) as DIR's. With no `outputs`,
  // only the lock is taken. False with `error` naming the folder and the reason; refused() then
  // tells a folder that holds what softplan did not write (bad input) from a system failure.
  bool claim(const std::string& dir, const std::vector<std::string>& outputs, std::string& error);

  // Only DIR's lock (DIR must exist); for a command that writes a folder inside a run's.
  bool lock(const std::string& dir, std::string& error);

  [[nodiscard]] const std::string& path() const { return dir_; }
  [[nodiscard]] bool moved_aside() const { return moved_aside_; }
  // The last claim failed because of what the folder holds (exit 2), not the system (exit 1).
  [[nodiscard]] bool refused() const { return refused_; }

 private:
  bool take_lock(const std::string& dir, std::string& error);
  bool move_aside(std::string& error);
  void release_created_lock();

  std::string dir_;
  int lock_fd_ = -1;
  bool moved_aside_ = false;
  bool refused_ = false;
  bool created_lock_ = false;  // this claim made the lock file (a refusal then removes it)
};

// What `softplan run` and `softplan compare` may leave in a run folder.
std::vector<std::string> run_output_names();

// Writes `text` to `path` through `path.partial` and a rename, never through a link
// (softplan/base/output_file.hpp). False with `error` naming the file and the OS's reason.
using softplan::write_file_atomically;

}  // namespace softplan::run
