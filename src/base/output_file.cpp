// Output files that never write through a symbolic link (softplan/base/output_file.hpp).

#include "base/output_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace softplan {
namespace {

std::string os_error(int code) { return std::strerror(code); }

// What stands at a name that a new file cannot take, for the error message.
const char* kind_of(const struct stat& info) {
  if (S_ISLNK(info.st_mode)) return "a symbolic link";
  if (S_ISDIR(info.st_mode)) return "a folder";
  if (S_ISFIFO(info.st_mode)) return "a FIFO";
  if (S_ISSOCK(info.st_mode)) return "a socket";
  return "a device";
}

constexpr int kCreateFlags = O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC;

}  // namespace

int create_output_file(const std::string& path, std::string& error) {
  int fd = ::open(path.c_str(), kCreateFlags, 0644);
  if (fd < 0 && errno == EEXIST) {
    struct stat info {};
    if (::lstat(path.c_str(), &info) != 0) {
      error = "cannot create `" + path + "`: " + os_error(errno);
      return -1;
    }
    if (!S_ISREG(info.st_mode)) {
      error = "cannot create `" + path + "`: it is " + std::string(kind_of(info)) +
              ", which softplan never writes through; remove it, or choose another folder";
      return -1;
    }
    // A stale temporary (or an output about to be rewritten in place): only the name goes. If
    // something is planted again between the unlink and the open, O_EXCL refuses it.
    if (::unlink(path.c_str()) != 0 && errno != ENOENT) {
      error = "cannot replace `" + path + "`: " + os_error(errno);
      return -1;
    }
    fd = ::open(path.c_str(), kCreateFlags, 0644);
  }
  if (fd < 0) {
    const int code = errno;
    error = "cannot create `" + path + "`: " +
            (code == ELOOP || code == EEXIST ? "something else took its name meanwhile"
                                             : os_error(code));
    return -1;
  }
  return fd;
}

bool write_all(int fd, std::string_view bytes, std::string& reason) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd, bytes.data(), bytes.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      reason = n < 0 ? os_error(errno) : "nothing was written";
      return false;
    }
    bytes.remove_prefix(static_cast<std::size_t>(n));
  }
  return true;
}

bool commit_output_file(int fd, const std::string& partial, const std::string& path,
                        std::string& error, Durability durability) {
  // Synced before the rename: after a power cut the name holds the old file or the new one.
  const bool synced = durability == Durability::kProcess || ::fsync(fd) == 0;
  const int sync_errno = errno;
  const bool closed = ::close(fd) == 0;
  const int close_errno = errno;
  if (!synced || !closed) {
    error = "writing `" + partial + "` failed: " + os_error(synced ? close_errno : sync_errno);
    ::unlink(partial.c_str());
    return false;
  }
  if (std::rename(partial.c_str(), path.c_str()) != 0) {
    error = "cannot rename `" + partial + "` to `" + path + "`: " + os_error(errno);
    ::unlink(partial.c_str());
    return false;
  }
  return true;
}

bool write_file_atomically(const std::string& path, std::string_view bytes, std::string& error,
                           Durability durability) {
  const std::string partial = path + kPartialSuffix;
  const int fd = create_output_file(partial, error);
  if (fd < 0) return false;
  std::string reason;
  if (!write_all(fd, bytes, reason)) {
    error = "writing `" + partial + "` failed: " + reason;
    ::close(fd);
    ::unlink(partial.c_str());
    return false;
  }
  return commit_output_file(fd, partial, path, error, durability);
}

bool record_output(const std::string& dir, const std::string& name, std::string& error) {
  const std::string path = (std::filesystem::path(dir) / kOutputManifestName).string();
  const int fd = ::open(path.c_str(),
                        O_WRONLY | O_APPEND | O_CREAT | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC, 0644);
  if (fd < 0) {
    error = "cannot write `" + path +
            "`: " + (errno == ELOOP ? std::string("it is a symbolic link") : os_error(errno));
    return false;
  }
  struct stat info {};
  // A hard link would make the append land in someone else's file as well.
  if (::fstat(fd, &info) != 0 || !S_ISREG(info.st_mode) || info.st_nlink != 1) {
    ::close(fd);
    error = "cannot write `" + path + "`: it is not a regular file of its own";
    return false;
  }
  std::string reason;
  const bool written = write_all(fd, name + "\n", reason);
  ::close(fd);
  if (!written) error = "writing `" + path + "` failed: " + reason;
  return written;
}

}  // namespace softplan
