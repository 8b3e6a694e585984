#include "run/run_directory.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "run/output_folder.hpp"
#include "sim/simulator_factory.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan::run {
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
  names.emplace_back("nodes.bin");           // run --record-nodes
  names.emplace_back("soft_obstacles.csv");  // worlds with soft obstacles
  for (const std::string_view backend : simulator_backend_names()) names.emplace_back(backend);
  return names;
}

RunDirectory::~RunDirectory() {
  if (lock_fd_ >= 0) ::close(lock_fd_);  // releases the flock
}

RunDirectory::RunDirectory(RunDirectory&& other) noexcept
    : dir_(std::move(other.dir_)),
      lock_fd_(other.lock_fd_),
      moved_aside_(other.moved_aside_),
      refused_(other.refused_),
      created_lock_(other.created_lock_) {
  other.lock_fd_ = -1;
}

RunDirectory& RunDirectory::operator=(RunDirectory&& other) noexcept {
  if (this != &other) {
    if (lock_fd_ >= 0) ::close(lock_fd_);
    dir_ = std::move(other.dir_);
    lock_fd_ = other.lock_fd_;
    moved_aside_ = other.moved_aside_;
    refused_ = other.refused_;
    created_lock_ = other.created_lock_;
    other.lock_fd_ = -1;
  }
  return *this;
}

bool RunDirectory::take_lock(const std::string& dir, std::string& error) {
  const std::string lock_path = (fs::path(dir) / kLockFileName).string();
  struct stat info {};
  const bool existed = ::lstat(lock_path.c_str(), &info) == 0;
  // O_NOFOLLOW: a link planted at the lock's name is refused, never written through; O_NONBLOCK:
  // a FIFO there cannot stall the open.
  const int fd =
      ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC, 0644);
  if (fd < 0) {
    refused_ = errno == ELOOP;
    error = refused_ ? "`" + lock_path +
                           "` is a symbolic link; softplan never writes through one: remove it, "
                           "or choose another --out"
                     : "cannot open `" + lock_path + "`: " + os_error();
    return false;
  }
  // The pid is written into the lock: a hard link would carry it into someone else's file.
  if (::fstat(fd, &info) != 0 || !S_ISREG(info.st_mode) || info.st_nlink != 1) {
    ::close(fd);
    refused_ = true;
    error = "`" + lock_path +
            "` is not a lock file of softplan's (not a regular file of its own): remove it, or "
            "choose another --out";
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
  created_lock_ = !existed;
  return true;
}

void RunDirectory::release_created_lock() {
  // A refused folder is left as it was found: the lock this claim made goes too.
  if (created_lock_) ::unlink((fs::path(dir_) / kLockFileName).c_str());
  if (lock_fd_ >= 0) ::close(lock_fd_);
  lock_fd_ = -1;
  created_lock_ = false;
}

bool RunDirectory::lock(const std::string& dir, std::string& error) {
  refused_ = false;
  return take_lock(dir, error);
}

bool RunDirectory::move_aside(std::string& error) {
  const fs::path dir(dir_);
  const fs::path previous = dir / kPreviousDirName;
  std::set<std::string> moving;
  std::error_code ec;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name != kOutputManifestName && name != std::string(kOutputManifestName) + kPartialSuffix &&
        name != kLockFileName && name != kPreviousDirName)
      moving.insert(name);  // first_foreign_entry found each to be listed (or a listed .partial)
  }
  if (moving.empty()) return true;
  // previous/ holds exactly the last run before this one; it is replaced only when it is
  // softplan's to the bottom (marked, and every file in it listed).
  if (fs::symlink_status(previous, ec).type() != fs::file_type::not_found) {
    const std::string foreign = fs::exists(previous / kPreviousMarker, ec)
                                    ? first_foreign_path(previous.string(), {kPreviousMarker})
                                    : previous.string();
    if (!foreign.empty()) {
      refused_ = true;
      error = foreign_message(foreign);
      return false;
    }
    if (!remove_output_tree(previous.string(), {kPreviousMarker}, error)) return false;
  }
  fs::create_directory(previous, ec);
  if (ec) {
    error = "cannot create `" + previous.string() + "`: " + ec.message();
    return false;
  }
  // Listed before anything moves in: a kill half-way leaves a previous/ that is still softplan's.
  if (!write_output_manifest(previous.string(), moving, error) ||
      !write_file_atomically((previous / kPreviousMarker).string(), "", error))
    return false;
  for (const std::string& name : moving) {
    fs::rename(dir / name, previous / name, ec);
    if (ec) {
      error = "cannot move `" + (dir / name).string() + "` aside into `" + previous.string() +
              "`: " + ec.message();
      return false;
    }
  }
  moved_aside_ = true;
  return true;
}

bool RunDirectory::claim(const std::string& dir, const std::vector<std::string>& outputs,
                         std::string& error) {
  refused_ = false;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    error = "cannot create output directory `" + dir + "`: " + ec.message();
    return false;
  }
  if (!take_lock(dir, error)) return false;
  if (outputs.empty()) return true;  // a lock only (a sweep's folder)
  std::set<std::string> listed;
  const FolderStatus read = read_output_manifest(dir, listed, error);
  std::string foreign;
  if (read == FolderStatus::kOk)
    foreign = first_foreign_entry(dir, listed, {kLockFileName, kPreviousDirName});
  if (read != FolderStatus::kOk || !foreign.empty()) {
    refused_ = read != FolderStatus::kFailed;
    if (!foreign.empty()) error = foreign_message(foreign);
    release_created_lock();
    return false;
  }
  if (!move_aside(error)) {
    if (refused_) release_created_lock();
    return false;
  }
  return write_output_manifest(dir, std::set<std::string>(outputs.begin(), outputs.end()), error);
}

}  // namespace softplan::run
