#pragma once
// A run folder owned by one process at a time, never mixing two runs (issue 17, "output
// integrity"):
//   - an advisory lock (flock on DIR/.softplan.lock, released when the process ends however it
//     ends): a second run into a folder in use fails at once and names the holder's pid;
//   - what an earlier run left there (report.json, trajectory.csv, compare.json, frames.bin,
//     frames/, run.mp4, the per-backend folders of `compare`) is moved aside into
//     DIR/previous/ (replacing an older previous/ that softplan made, marked by a file in it; a
//     previous/ of the user's stops the run), never deleted by a failure of this run;
//   - files are written to DIR/NAME.partial and renamed into place when complete
//     (write_file_atomically; TrajectoryFile renames at close), so a killed run leaves
//     *.partial files, never a torn report.json or trajectory.csv.

#include <string>
#include <vector>

namespace softplan::app {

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

  // Creates DIR, takes its lock and moves an earlier run's outputs (`outputs`, names relative to
  // DIR) aside. False with `error` naming the folder and the reason.
  bool claim(const std::string& dir, const std::vector<std::string>& outputs, std::string& error);

  [[nodiscard]] const std::string& path() const { return dir_; }
  [[nodiscard]] bool moved_aside() const { return moved_aside_; }

 private:
  std::string dir_;
  int lock_fd_ = -1;
  bool moved_aside_ = false;
};

// What `softplan run` and `softplan compare` may leave in a run folder.
std::vector<std::string> run_output_names();

// Writes `text` to `path` through `path.partial` and a rename. False with `error` naming the file
// and the OS's reason.
bool write_file_atomically(const std::string& path, const std::string& text, std::string& error);

}  // namespace softplan::app
