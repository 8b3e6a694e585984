#pragma once
// Optional MP4 output: ffmpeg, when it is on PATH, turns a folder of frame_%05d.png into a video.

#include <optional>
#include <string>
#include <vector>

#include "softplan/base/result.hpp"

namespace softplan::render {

// The full path of `program` found in the colon-separated `path_list` (normally $PATH), or
// nullopt. Only executable regular files count.
std::optional<std::string> find_on_path(const std::string& program, const std::string& path_list);

// `words` as one POSIX shell command line: a word of only safe characters as it is, any other in
// single quotes (a quote inside written '\''), so that the line can be pasted into a shell.
[[nodiscard]] std::string shell_command(const std::vector<std::string>& words);

// Encodes frames_dir/frame_%05d.png at `fps` into mp4_path (H.264, yuv420p, even size) with the
// ffmpeg found on `path_list` (default: $PATH). Without ffmpeg the error says so, where the PNG
// frames are, and how to make the video by hand. ffmpeg's own failure is an error with its exit
// status. Returns the MP4's path.
Result<std::string> encode_video(const std::string& frames_dir, double fps,
                                 const std::string& mp4_path,
                                 std::optional<std::string> path_list = std::nullopt);

}  // namespace softplan::render
