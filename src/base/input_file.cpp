#include "base/input_file.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace softplan {
namespace {

struct KindInfo {
  const char* name;
  const char* variable;
  std::uint64_t default_bytes;
};

KindInfo info(InputKind kind) {
  switch (kind) {
    case InputKind::kScene:
      return {"a scene", "SOFTPLAN_MAX_SCENE_BYTES", 16ULL << 20U};
    case InputKind::kMesh:
      return {"a mesh", "SOFTPLAN_MAX_MESH_BYTES", 2ULL << 30U};
    case InputKind::kFrameLog:
      return {"a frame log", "SOFTPLAN_MAX_FRAME_LOG_BYTES", 16ULL << 30U};
  }
  return {"a file", "", 0};
}

std::string bytes_text(std::uint64_t bytes) {
  char buffer[32];
  const double b = static_cast<double>(bytes);
  if (bytes >= (1ULL << 30U))
    std::snprintf(buffer, sizeof buffer, "%.1f GiB", b / static_cast<double>(1ULL << 30U));
  else if (bytes >= (1ULL << 20U))
    std::snprintf(buffer, sizeof buffer, "%.1f MiB", b / static_cast<double>(1ULL << 20U));
  else
    std::snprintf(buffer, sizeof buffer, "%llu bytes", static_cast<unsigned long long>(bytes));
  return buffer;
}

const char* file_type(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

}  // namespace

std::uint64_t input_byte_limit(InputKind kind) {
  const KindInfo k = info(kind);
  const char* text = std::getenv(k.variable);
  if (text == nullptr || *text == '\0') return k.default_bytes;
  char* end = nullptr;
  errno = 0;
  const unsigned long long value = std::strtoull(text, &end, 10);
  if (errno != 0 || end == text || *end != '\0' || value == 0 || text[0] == '-')
    return k.default_bytes;
  return value;
}

std::optional<std::string> check_input_file(const std::string& path, InputKind kind) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    if (errno == ENOENT) return std::string("does not exist");
    return std::string("cannot be read: ") + std::strerror(errno);
  }
  if (!S_ISREG(st.st_mode))
    return std::string("is ") + file_type(st.st_mode) + ", not a regular file";
  const KindInfo k = info(kind);
  const std::uint64_t limit = input_byte_limit(kind);
  const auto size = static_cast<std::uint64_t>(st.st_size);
  if (size > limit)
    return "is " + bytes_text(size) + ", more than the " + bytes_text(limit) + " limit for " +
           k.name + " (set " + k.variable + " to raise it)";
  return std::nullopt;
}

}  // namespace softplan
