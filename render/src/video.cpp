#include "softplan/render/video.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <vector>

#include "base/output_file.hpp"

extern char** environ;  // POSIX: the environment handed to the child

namespace softplan::render {
namespace {

constexpr const char* kPattern = "frame_%05d.png";
constexpr int kOutputFd = 3;

std::string fps_text(double fps) {
  std::ostringstream s;
  s << fps;
  return s.str();
}

// The encoder's arguments after the program, run inside the frames folder: the pattern names
// only the files, so no character of a folder's name (a `%`, a leading `-`) reaches image2, and
// the MP4 goes to `output` (/dev/fd/3, the temporary softplan made, when spawned).
std::vector<std::string> ffmpeg_arguments(double fps, const std::string& output) {
  // pad: H.264 in yuv420p needs an even width and height.
  return {"-nostdin",   "-y",          "-loglevel", "error",
          "-framerate", fps_text(fps), "-f",        "image2",
          "-i",         kPattern,      "-vf",       "pad=ceil(iw/2)*2:ceil(ih/2)*2",
          "-c:v",       "libx264",     "-pix_fmt",  "yuv420p",
          "-f",         "mp4",         output};
}

// Spawns `args` (args[0] the program) in `dir` with `out_fd` as its descriptor 3, and waits.
// Returns the exit status, or an error text.
Result<int> spawn_in(const std::string& dir, std::vector<std::string>& args, int out_fd,
                     const SourceLocation& where) {
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, out_fd, kOutputFd);
  posix_spawn_file_actions_addchdir_np(&actions, dir.c_str());
  pid_t pid = 0;
  const int spawned = ::posix_spawn(&pid, args[0].c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) {
    return make_error(where, "--video", "cannot start " + args[0] + ": " + std::strerror(spawned));
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return make_error(where, "--video", "lost track of ffmpeg");
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

std::string shell_command(const std::vector<std::string>& words) {
  std::string out;
  for (const std::string& word : words) {
    if (!out.empty()) out += ' ';
    const bool plain = !word.empty() && word.find_first_not_of(
                                            "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                            "0123456789_-./=:,+%@") == std::string::npos;
    if (plain) {
      out += word;
      continue;
    }
    out += '\'';
    for (const char c : word) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    out += '\'';
  }
  return out;
}

std::optional<std::string> find_on_path(const std::string& program, const std::string& path_list) {
  std::size_t start = 0;
  while (start <= path_list.size()) {
    const std::size_t end = std::min(path_list.find(':', start), path_list.size());
    // An empty PATH entry means the current directory (POSIX), but an empty PATH means none.
    const std::string dir =
        end > start ? path_list.substr(start, end - start) : (path_list.empty() ? "" : ".");
    if (!dir.empty()) {
      const std::string candidate = dir + "/" + program;
      struct stat info {};
      if (::stat(candidate.c_str(), &info) == 0 && S_ISREG(info.st_mode) &&
          ::access(candidate.c_str(), X_OK) == 0) {
        return candidate;
      }
    }
    start = end + 1;
  }
  return std::nullopt;
}

Result<std::string> encode_video(const std::string& frames_dir, double fps,
                                 const std::string& mp4_path,
                                 std::optional<std::string> path_list) {
  const SourceLocation where{mp4_path, 0, 0};
  if (!path_list) {
    const char* env = std::getenv("PATH");
    path_list = env != nullptr ? env : "";
  }
  const std::optional<std::string> ffmpeg = find_on_path("ffmpeg", *path_list);
  if (!ffmpeg) {
    // The command by hand, quoted for a POSIX shell (the filter's parentheses and any blank in a
    // path would otherwise break it when pasted); `cd --` keeps a folder named `-x` a folder.
    std::error_code ec;
    const std::string absolute = std::filesystem::absolute(mp4_path, ec).string();
    std::vector<std::string> args = ffmpeg_arguments(fps, ec ? mp4_path : absolute);
    args.insert(args.begin(), "ffmpeg");
    return make_error(where, "--video",
                      "ffmpeg was not found on PATH, so no video was made; the PNG frames are in " +
                          frames_dir +
                          ". Install ffmpeg (Debian: apt-get install ffmpeg) or run: " +
                          shell_command({"cd", "--", frames_dir}) + " && " + shell_command(args));
  }
  // The MP4 goes to a temporary softplan creates (never through a link), handed to ffmpeg as a
  // descriptor, and is renamed into place only when ffmpeg succeeded.
  std::string error;
  const std::string partial = mp4_path + kPartialSuffix;
  const int created = create_output_file(partial, error);
  // Above the standard descriptors, so that the child's dup2 onto 3 is a real copy.
  const int fd = created < 0 ? -1 : ::fcntl(created, F_DUPFD_CLOEXEC, 10);
  if (created >= 0) ::close(created);
  if (fd < 0) return make_error(where, "--video", created < 0 ? error : std::strerror(errno));
  // Argument vector, no shell: paths with spaces or quotes pass unharmed.
  std::vector<std::string> args = ffmpeg_arguments(fps, "/dev/fd/" + std::to_string(kOutputFd));
  // Absolute: the child starts in the frames folder, where a relative PATH entry means another.
  std::error_code ec;
  const std::filesystem::path program = std::filesystem::absolute(*ffmpeg, ec);
  args.insert(args.begin(), ec ? *ffmpeg : program.string());
  Result<int> status = spawn_in(frames_dir, args, fd, where);
  if (!status.ok() || status.value() != 0) {
    ::close(fd);
    ::unlink(partial.c_str());
    if (!status.ok()) return Result<std::string>::failure(status.diagnostics());
    return make_error(where, "--video",
                      "ffmpeg failed (status " + std::to_string(status.value()) + ") encoding " +
                          (std::filesystem::path(frames_dir) / kPattern).string());
  }
  if (!commit_output_file(fd, partial, mp4_path, error)) return make_error(where, "--video", error);
  return mp4_path;
}

}  // namespace softplan::render
