// The frame log reader against bad input: what is not a regular file (a FIFO, a
// device, a folder), a file over the frame-log limit, and headers or records whose counts claim
// more than the file holds are located errors or a cut-short log, never a read that blocks, never
// an allocation the file cannot back.

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "geometry/generators.hpp"
#include "softplan/render/frame_log.hpp"

namespace softplan::render {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() /
                       ("softplan_framelog_input_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

std::string error_of(const Result<FrameLogReader>& r) {
  return r.ok() || r.diagnostics().empty() ? std::string() : r.diagnostics().front().to_string();
}

// The bytes of a header: 4 nodes, the given face count (faces only when `with_faces`).
std::vector<std::uint8_t> header_bytes(std::uint32_t nodes, std::uint32_t faces, bool with_faces) {
  std::vector<std::uint8_t> out;
  auto put = [&out](const void* data, std::size_t n) {
    const auto* b = static_cast<const std::uint8_t*>(data);
    out.insert(out.end(), b, b + n);
  };
  const std::string path = "scene.yaml";
  const std::uint32_t version = 1;
  const auto path_bytes = static_cast<std::uint32_t>(path.size());
  const double fps = 10.0;
  const double strain = 0.5;
  put("SPFRAMES", 8);
  put(&version, 4);
  put(&path_bytes, 4);
  put(path.data(), path.size());
  put(&fps, 8);
  put(&strain, 8);
  put(&nodes, 4);
  put(&faces, 4);
  if (with_faces) {
    for (std::uint32_t f = 0; f < faces; ++f) {
      const std::uint32_t face[3] = {0, 1, 2};
      put(face, sizeof face);
    }
  }
  return out;
}

void write_bytes(const fs::path& file, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(file, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
}

// A record header: tag, payload size (the payload itself is up to the caller).
void append_record_header(std::vector<std::uint8_t>& out, char tag, std::uint32_t payload) {
  out.push_back(static_cast<std::uint8_t>(tag));
  const auto* b = reinterpret_cast<const std::uint8_t*>(&payload);
  out.insert(out.end(), b, b + 4);
}

TEST(FrameLogInput, AFifoIsRefusedWithoutBlocking) {
  const fs::path dir = temp_dir("fifo");
  const fs::path fifo = dir / kFrameLogFileName;
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0) << std::strerror(errno);
  const auto start = std::chrono::steady_clock::now();
  Result<FrameLogReader> r = FrameLogReader::open(fifo.string());
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.diagnostics().front().where.file, fifo.string());
  EXPECT_TRUE(contains(error_of(r), "is a FIFO, not a regular file")) << error_of(r);
  fs::remove_all(dir);
}

TEST(FrameLogInput, DevicesAndFoldersAreRefused) {
  for (const char* device : {"/dev/zero", "/dev/urandom"}) {
    if (!fs::exists(device)) continue;
    Result<FrameLogReader> r = FrameLogReader::open(device);
    ASSERT_FALSE(r.ok()) << device;
    EXPECT_TRUE(contains(error_of(r), "is a character device, not a regular file")) << error_of(r);
  }
  // A link to /dev/zero in a run folder is the device it names.
  const fs::path dir = temp_dir("devices");
  const fs::path link = dir / kFrameLogFileName;
  fs::create_symlink("/dev/zero", link);
  Result<FrameLogReader> linked = FrameLogReader::open(link.string());
  ASSERT_FALSE(linked.ok());
  EXPECT_TRUE(contains(error_of(linked), link.string())) << error_of(linked);
  EXPECT_TRUE(contains(error_of(linked), "character device")) << error_of(linked);
  fs::remove(link);
  fs::create_directory(link);
  Result<FrameLogReader> folder = FrameLogReader::open(link.string());
  ASSERT_FALSE(folder.ok());
  EXPECT_TRUE(contains(error_of(folder), "is a directory")) << error_of(folder);
  fs::remove_all(dir);
}

TEST(FrameLogInput, AFileOverTheLimitIsRefused) {
  const fs::path dir = temp_dir("limit");
  const fs::path file = dir / kFrameLogFileName;
  write_bytes(file, header_bytes(4, 1, true));
  ::setenv("SOFTPLAN_MAX_FRAME_LOG_BYTES", "16", 1);
  Result<FrameLogReader> r = FrameLogReader::open(file.string());
  ::unsetenv("SOFTPLAN_MAX_FRAME_LOG_BYTES");
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(contains(error_of(r), "SOFTPLAN_MAX_FRAME_LOG_BYTES")) << error_of(r);
  EXPECT_TRUE(FrameLogReader::open(file.string()).ok());  // within the default limit
  fs::remove_all(dir);
}

TEST(FrameLogInput, HeaderCountsAreCheckedAgainstTheFileSize) {
  const fs::path dir = temp_dir("counts");
  const fs::path file = dir / kFrameLogFileName;
  // 4e9 faces (48 GB) claimed by a 60-byte file: an error, not a 48 GB allocation.
  write_bytes(file, header_bytes(4, 4'000'000'000U, false));
  Result<FrameLogReader> faces = FrameLogReader::open(file.string());
  ASSERT_FALSE(faces.ok());
  EXPECT_TRUE(contains(error_of(faces), "4000000000 faces need 48000000000 bytes"))
      << error_of(faces);
  // More nodes than any body.
  write_bytes(file, header_bytes(4'000'000'000U, 0, false));
  Result<FrameLogReader> nodes = FrameLogReader::open(file.string());
  ASSERT_FALSE(nodes.ok());
  EXPECT_TRUE(contains(error_of(nodes), "4000000000 nodes")) << error_of(nodes);
  // Cut inside the faces, and inside the fixed part.
  std::vector<std::uint8_t> bytes = header_bytes(4, 2, true);
  bytes.resize(bytes.size() - 5);
  write_bytes(file, bytes);
  EXPECT_FALSE(FrameLogReader::open(file.string()).ok());
  bytes.resize(20);
  write_bytes(file, bytes);
  Result<FrameLogReader> cut = FrameLogReader::open(file.string());
  ASSERT_FALSE(cut.ok());
  EXPECT_TRUE(contains(error_of(cut), "cut short")) << error_of(cut);
  // An empty file, and a scene path longer than any.
  write_bytes(file, {});
  EXPECT_FALSE(FrameLogReader::open(file.string()).ok());
  bytes = header_bytes(4, 0, false);
  const std::uint32_t huge_path = 0xFFFFFFF0U;
  std::memcpy(bytes.data() + 12, &huge_path, 4);
  write_bytes(file, bytes);
  Result<FrameLogReader> path = FrameLogReader::open(file.string());
  ASSERT_FALSE(path.ok());
  EXPECT_TRUE(contains(error_of(path), "scene path")) << error_of(path);
  fs::remove_all(dir);
}

TEST(FrameLogInput, RecordSizesAreCheckedBeforeReading) {
  const fs::path dir = temp_dir("records");
  const fs::path file = dir / kFrameLogFileName;
  LoggedFrame frame;
  {
    // A frame record that claims 4 GB in a file of a hundred bytes: the log is cut short there.
    std::vector<std::uint8_t> bytes = header_bytes(4, 1, true);
    append_record_header(bytes, 'F', 0xFFFFFFF0U);
    bytes.resize(bytes.size() + 16, 0);
    write_bytes(file, bytes);
    Result<FrameLogReader> r = FrameLogReader::open(file.string());
    ASSERT_TRUE(r.ok()) << error_of(r);
    Result<bool> next = r->next(frame);
    ASSERT_TRUE(next.ok());
    EXPECT_FALSE(next.value());
    EXPECT_TRUE(r->truncated());
  }
  {
    // A frame record whose size does not match the header's 4 nodes: malformed, located.
    std::vector<std::uint8_t> bytes = header_bytes(4, 1, true);
    append_record_header(bytes, 'F', 16);
    bytes.resize(bytes.size() + 16, 0);
    write_bytes(file, bytes);
    Result<FrameLogReader> r = FrameLogReader::open(file.string());
    ASSERT_TRUE(r.ok()) << error_of(r);
    Result<bool> next = r->next(frame);
    ASSERT_FALSE(next.ok());
    EXPECT_TRUE(contains(next.diagnostics().front().message, "malformed frame record"));
  }
  {
    // An overlay whose milestone count claims more points than its payload holds: malformed.
    std::vector<std::uint8_t> bytes = header_bytes(4, 1, true);
    append_record_header(bytes, 'O', 8);
    const std::uint32_t milestones = 1'000'000'000U;
    const auto* b = reinterpret_cast<const std::uint8_t*>(&milestones);
    bytes.insert(bytes.end(), b, b + 4);
    bytes.resize(bytes.size() + 4, 0);
    write_bytes(file, bytes);
    Result<FrameLogReader> r = FrameLogReader::open(file.string());
    ASSERT_TRUE(r.ok()) << error_of(r);
    Result<bool> next = r->next(frame);
    ASSERT_FALSE(next.ok());
    EXPECT_TRUE(contains(next.diagnostics().front().message, "malformed overlay record"));
  }
  {
    // An unknown record is skipped, a good frame after it read, a trailing partial header ignored.
    std::vector<std::uint8_t> bytes = header_bytes(4, 1, true);
    append_record_header(bytes, 'X', 3);
    bytes.resize(bytes.size() + 3, 7);
    append_record_header(bytes, 'F', 8 + 16 * 4);
    const double time = 0.25;
    const auto* t = reinterpret_cast<const std::uint8_t*>(&time);
    bytes.insert(bytes.end(), t, t + 8);
    bytes.resize(bytes.size() + 16 * 4, 0);
    bytes.push_back('F');  // 1 byte of a record header
    write_bytes(file, bytes);
    Result<FrameLogReader> r = FrameLogReader::open(file.string());
    ASSERT_TRUE(r.ok()) << error_of(r);
    Result<bool> first = r->next(frame);
    ASSERT_TRUE(first.ok());
    ASSERT_TRUE(first.value());
    EXPECT_EQ(frame.time, 0.25);
    EXPECT_EQ(frame.positions.size(), 4u);
    Result<bool> end = r->next(frame);
    ASSERT_TRUE(end.ok());
    EXPECT_FALSE(end.value());
    EXPECT_TRUE(r->truncated());
  }
  fs::remove_all(dir);
}

TEST(FrameLogInput, NonFiniteHeaderValuesAreRefused) {
  const fs::path dir = temp_dir("values");
  const fs::path file = dir / kFrameLogFileName;
  const TriMesh mesh = make_icosphere(0, 1.0);
  FrameLogHeader header;
  header.scene_path = "scene.yaml";
  header.node_count = static_cast<std::uint32_t>(mesh.vertices.size());
  header.faces = mesh.faces;
  for (const double strain : {std::numeric_limits<double>::infinity(), 0.0, -1.0}) {
    header.strain_limit = strain;
    Result<FrameLogWriter> w = FrameLogWriter::create(file.string(), header);
    ASSERT_TRUE(w.ok());
    ASSERT_TRUE(w->close().ok());
    Result<FrameLogReader> r = FrameLogReader::open(file.string());
    ASSERT_FALSE(r.ok()) << strain;
    EXPECT_TRUE(contains(error_of(r), "strain limit")) << error_of(r);
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace softplan::render
