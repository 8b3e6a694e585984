#include "softplan/render/video.hpp"

#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <vector>

extern char** environ;  // POSIX: the environment handed to the child

namespace softplan::render {
namespace {

std::string fps_text(double fps) {
  std::ostringstream s;
  s << fps;
  return s.str();
}

// The encoder's arguments after the program: one list for the spawn and the printed command.
std::vector<std::string> ffmpeg_arguments(const std::string& pattern, double fps,
                                          const std::string& mp4_path) {
  // pad: H.264 in yuv420p needs an even width and height.
  return {"-y",         "-loglevel",   "error",
          "-framerate", fps_text(fps), "-i",
          pattern,      "-vf",         "pad=ceil(iw/2)*2:ceil(ih/2)*2",
          "-c:v",       "libx264",     "-pix_fmt",
          "yuv420p",    mp4_path};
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
  const std::string pattern = frames_dir + "/frame_%05d.png";
  const std::optional<std::string> ffmpeg = find_on_path("ffmpeg", *path_list);
  std::vector<std::string> args = ffmpeg_arguments(pattern, fps, mp4_path);
  if (!ffmpeg) {
    // The command by hand, quoted for a POSIX shell (the filter's parentheses and any blank in a
    // path would otherwise break it when pasted).
    args.insert(args.begin(), "ffmpeg");
    return make_error(
        where, "--video",
        "ffmpeg was not found on PATH, so no video was made; the PNG frames are in " + frames_dir +
            ". Install ffmpeg (Debian: apt-get install ffmpeg) or run: " + shell_command(args));
  }
  // Argument vector, no shell: paths with spaces or quotes pass unharmed.
  args.insert(args.begin(), *ffmpeg);
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = ::posix_spawn(&pid, ffmpeg->c_str(), nullptr, nullptr, argv.data(), environ);
  if (spawned != 0) {
    return make_error(where, "--video", "cannot start " + *ffmpeg + ": " + std::strerror(spawned));
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return make_error(where, "--video", "lost track of ffmpeg");
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    return make_error(where, "--video",
                      "ffmpeg failed (status " +
                          std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
                          ") encoding " + pattern);
  }
  return mp4_path;
}

}  // namespace softplan::render
