// The view section of `softplan bench` (bench_view.hpp).

#include "harness/bench_view.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "harness/data_directory.hpp"
#include "sweep/shell_command.hpp"

namespace softplan::bench {

using sweep::run_shell;
using sweep::shell_quoted;
using sweep::this_executable;

namespace {

using Clock = std::chrono::steady_clock;

// file:///abs/path, with the characters a URL path cannot hold as they are percent-encoded.
std::string file_url(const std::filesystem::path& path) {
  std::string url = "file://";
  for (const char c : std::filesystem::absolute(path).lexically_normal().string()) {
    if (c == ' ' || c == '#' || c == '%' || c == '?') {
      char escaped[4];
      std::snprintf(escaped, sizeof escaped, "%%%02X", static_cast<unsigned char>(c));
      url += escaped;
    } else {
      url += c;
    }
  }
  return url;
}

// The number in `name="123"` of the page's <body>, or -1.
double body_number(const std::string& dom, const std::string& name) {
  const std::string key = name + "=\"";
  const std::size_t at = dom.find(key);
  return at == std::string::npos ? -1.0 : std::atof(dom.c_str() + at + key.size());
}

}  // namespace

void bench_view(const std::string& out_dir, const std::function<void(BenchRow)>& add) {
  std::printf("view: softplan run narrow_gap --frames, softplan view, headless Chromium\n");
  const std::filesystem::path run = std::filesystem::path(out_dir) / "view_narrow_gap";
  const std::string self = shell_quoted(this_executable());
  const std::string scene = data_directory() + "/scenes/narrow_gap.yaml";
  std::filesystem::remove_all(run);
  if (std::system((self + " run " + shell_quoted(scene) + " --out " + shell_quoted(run.string()) +
                   " --frames > /dev/null 2>&1")
                      .c_str()) != 0 ||
      std::system((self + " view " + shell_quoted(run.string()) + " > /dev/null 2>&1").c_str()) !=
          0) {
    add({"view", "native", "narrow_gap", 0, 0, "", "run or view failed"});
    return;
  }
  std::error_code ec;
  const auto glb = static_cast<double>(std::filesystem::file_size(run / "view" / "run.glb", ec));
  add({"view", "native", "narrow_gap GLB", 0, glb / 1e6, "MB", "target <= 10 MB"});
  // Best of three: the page's own clock at its first frame, and the whole browser process.
  double page_best = 1e300;
  double process_best = 1e300;
  for (int i = 0; i < 3; ++i) {
    const Clock::time_point start = Clock::now();
    const std::string dom =
        run_shell(
            "timeout 120 chromium --headless --no-sandbox --use-angle=swiftshader "
            "--enable-unsafe-swiftshader --window-size=640,480 --virtual-time-budget=10000 "
            "--user-data-dir=" +
            shell_quoted((run / "chromium").string()) + " --dump-dom " +
            shell_quoted(file_url(run / "view" / "index.html")) + " 2>/dev/null")
            .output;
    const double process = std::chrono::duration<double>(Clock::now() - start).count();
    const double page = body_number(dom, "data-ready-ms") / 1e3;
    if (page < 0) {
      add({"view", "native", "first paint", 0, 0, "", "the page did not become ready (chromium?)"});
      return;
    }
    page_best = std::min(page_best, page);
    process_best = std::min(process_best, process);
  }
  add({"view", "native", "first paint, page clock", 0, page_best, "s", "target <= 2 s"});
  add({"view", "native", "first paint, whole headless Chromium", 0, process_best, "s wall",
       "browser start included"});
}

}  // namespace softplan::bench
