#pragma once
// Shared by the import_mesh tests: fixtures, a scratch folder per test process, files written
// into it, and expectations on the first error of a failed import.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <future>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "geometry/mesh_import.hpp"

namespace softplan::mesh_test {

namespace fs = std::filesystem;

inline std::string fixture(const std::string& name) {
  return std::string(SOFTPLAN_SOURCE_DIR) + "/tests/geometry/data/" + name;
}

// One scratch folder per process, so parallel test runs (ctest -j) never share files; removed
// when the process exits.
class ScratchDir {
 public:
  ScratchDir()
      : path_(fs::temp_directory_path() / ("softplan_mesh_import_" + std::to_string(::getpid()))) {
    fs::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  [[nodiscard]] const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

inline const fs::path& scratch_dir() {
  static const ScratchDir dir;
  return dir.path();
}

inline std::string write_file(const std::string& name, const std::string& bytes) {
  const fs::path path = scratch_dir() / name;
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path.string();
}

inline std::string all_messages(const std::vector<Diagnostic>& diagnostics) {
  std::string text;
  for (const Diagnostic& d : diagnostics) text += d.to_string() + "\n";
  return text;
}

// The first error of a failed import, with its location; fails the test if the import worked.
inline Diagnostic expect_error(const Result<TriMesh>& r) {
  EXPECT_FALSE(r.ok()) << "expected an error";
  for (const Diagnostic& d : r.diagnostics()) {
    if (d.severity == Severity::kError) return d;
  }
  ADD_FAILURE() << "no error among: " << all_messages(r.diagnostics());
  return {};
}

inline void expect_error_at(const Result<TriMesh>& r, const std::string& path, int line, int column,
                            const std::string& fragment) {
  const Diagnostic d = expect_error(r);
  EXPECT_EQ(d.where.file, path) << d.to_string();
  EXPECT_EQ(d.where.line, line) << d.to_string();
  EXPECT_EQ(d.where.column, column) << d.to_string();
  EXPECT_NE(d.message.find(fragment), std::string::npos)
      << "message: " << d.message << "\nwanted: " << fragment;
}

// import_mesh on another thread, at most 20 s; a call blocked in opening the FIFO `fifo` is
// released (its write end opened) and fails the test, one still stuck ends the program.
inline Result<TriMesh> import_promptly(const std::string& path, const std::string& fifo = {}) {
  std::packaged_task<Result<TriMesh>()> task([path] { return import_mesh(path); });
  std::future<Result<TriMesh>> future = task.get_future();
  std::thread(std::move(task)).detach();
  if (future.wait_for(std::chrono::seconds(20)) != std::future_status::ready) {
    ADD_FAILURE() << "import_mesh(" << path << ") did not return within 20 s";
    if (!fifo.empty()) {
      const int fd = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
      if (fd >= 0) ::close(fd);
    }
    if (future.wait_for(std::chrono::seconds(5)) != std::future_status::ready) {
      std::fprintf(stderr, "import_mesh is stuck; ending the test program\n");
      std::_Exit(1);
    }
  }
  return future.get();
}

}  // namespace softplan::mesh_test
