#include "app/run_directory.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "softplan/sim/simulator.hpp"

namespace softplan::app {
namespace {

namespace fs = std::filesystem;

std::string os_error() { return std::strerror(errno); }

// The pid the holder wrote into the lock file, or "" when unreadable.
std::string holder_pid(int fd) {
  char buffer[32] = {};
  const ssize_t n = ::pread(fd, buffer, sizeof buffer - 1, 0);
  if (n <= 0) return "";
  std::string text(buffer, static_cast<std::size_t>(n));
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text;
}

}  // namespace

std::vector<std::string> run_output_names() {
  std::vector<std::string> names{"report.json", "trajectory.csv", "compare.json", "frames.bin",
                                 "frames",      "run.mp4",        "view"};
  for (const std::string_view backend : simulator_backend_names()) names.emplace_back(backend);
  return names;
}

RunDirectory::~RunDirectory() {
  if (lock_fd_ >= 0) ::close(lock_fd_);  // releases the flock
}

RunDirectory::RunDirectory(RunDirectory&& other) noexcept
    : dir_(std::move(other.dir_)), lock_fd_(other.lock_fd_), moved_aside_(other.moved_aside_) {
  other.lock_fd_ = -1;
}

RunDirectory& RunDirectory::operator=(RunDirectory&& other) noexcept {
  if (this != &other) {
    if (lock_fd_ >= 0) ::close(lock_fd_);
    dir_ = std::move(other.dir_);
    lock_fd_ = other.lock_fd_;
    moved_aside_ = other.moved_aside_;
    other.lock_fd_ = -1;
  }
  return *this;
}

bool RunDirectory::claim(const std::string& dir, const std::vector<std::string>& outputs,
                         std::string& error) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    error = "cannot create output directory `" + dir + "`: " + ec.message();
    return false;
  }
  const std::string lock_path = (fs::path(dir) / kLockFileName).string();
  const int fd = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    error = "cannot open `" + lock_path + "`: " + os_error();
    return false;
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const bool busy = errno == EWOULDBLOCK;
    const std::string why = os_error();
    const std::string pid = holder_pid(fd);
    ::close(fd);
    error = busy ? "output directory `" + dir + "` is in use by another softplan run" +
                       (pid.empty() ? "" : " (the lock file was last taken by pid " + pid + ")") +
                       "; wait for it or choose another --out"
                 : "cannot lock `" + lock_path + "`: " + why;
    return false;
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, pid.data(), pid.size(), 0) < 0) {
    // The lock holds regardless; only the pid in a "busy" message would be missing.
  }
  lock_fd_ = fd;
  dir_ = dir;

  // Move an earlier run's outputs aside: previous/ holds exactly the last run before this one.
  // A previous/ that softplan did not make (no marker in it) is the user's: never touched.
  const fs::path previous = fs::path(dir) / kPreviousDirName;
  const fs::path marker = previous / kPreviousMarker;
  bool any = false;
  for (const std::string& name : outputs) any = any || fs::exists(fs::path(dir) / name, ec);
  if (!any) return true;
  if (fs::exists(previous, ec) && !fs::exists(marker, ec)) {
    error = "`" + previous.string() +
            "` exists and was not written by softplan: move it, or choose another --out";
    return false;
  }
  fs::remove_all(previous, ec);
  if (ec) {
    error = "cannot clear `" + previous.string() + "`: " + ec.message();
    return false;
  }
  fs::create_directory(previous, ec);
  std::FILE* mark = ec ? nullptr : std::fopen(marker.c_str(), "wb");
  if (mark == nullptr) {
    error = "cannot create `" + marker.string() + "`: " + (ec ? ec.message() : os_error());
    return false;
  }
  std::fclose(mark);
  for (const std::string& name : outputs) {
    const fs::path from = fs::path(dir) / name;
    if (!fs::exists(from, ec)) continue;
    fs::rename(from, previous / name, ec);
    if (ec) {
      error = "cannot move `" + from.string() + "` aside into `" + previous.string() +
              "`: " + ec.message();
      return false;
    }
  }
  moved_aside_ = true;
  return true;
}

bool write_file_atomically(const std::string& path, const std::string& text, std::string& error) {
  const std::string partial = path + ".partial";
  std::FILE* file = std::fopen(partial.c_str(), "wb");
  if (file == nullptr) {
    error = "cannot write `" + partial + "`: " + os_error();
    return false;
  }
  const bool written = std::fwrite(text.data(), 1, text.size(), file) == text.size();
  const std::string write_error = written ? "" : os_error();
  const bool flushed = std::fflush(file) == 0;
  const std::string flush_error = flushed ? "" : os_error();
  const bool closed = std::fclose(file) == 0;
  if (!written || !flushed || !closed) {
    error = "writing `" + partial + "` failed: " +
            (!written   ? write_error
             : !flushed ? flush_error
                        : os_error());
    std::remove(partial.c_str());
    return false;
  }
  if (std::rename(partial.c_str(), path.c_str()) != 0) {
    error = "cannot rename `" + partial + "` to `" + path + "`: " + os_error();
    std::remove(partial.c_str());
    return false;
  }
  return true;
}

}  // namespace softplan::app
