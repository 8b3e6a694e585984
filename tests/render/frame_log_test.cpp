#include "softplan/render/frame_log.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "geometry/generators.hpp"

namespace softplan::render {
namespace {

std::filesystem::path temp_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("softplan_framelog_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

FrameLogHeader header_for(const TriMesh& mesh) {
  FrameLogHeader h;
  h.scene_path = "scenes/example.yaml";
  h.fps = 24.0;
  h.strain_limit = 0.4;
  h.node_count = static_cast<std::uint32_t>(mesh.vertices.size());
  h.faces = mesh.faces;
  return h;
}

// float32 storage: |x| ≤ 8 m keeps the rounding error below 8 · 2⁻²⁴ ≈ 5e-7 m.
constexpr double kFloatTolerance = 1e-6;

TEST(FrameLog, RoundTripKeepsHeaderFramesAndOverlayChanges) {
  const auto dir = temp_dir("roundtrip");
  const std::string path = (dir / kFrameLogFileName).string();
  TriMesh mesh = make_icosphere(1, 0.5);
  Result<FrameLogWriter> writer = FrameLogWriter::create(path, header_for(mesh));
  ASSERT_TRUE(writer.ok()) << writer.diagnostics().front().to_string();

  RoadmapOverlay overlay;
  overlay.milestones = {{0, 0, 0}, {1, 2, 3}, {-1, 0.5, 2}};
  overlay.links = {{0, 1}, {1, 2}};
  overlay.path = {{0, 0, 0}, {1, 2, 3}};
  overlay.active = Vec3{1, 2, 3};
  std::vector<double> strain(mesh.vertices.size());
  for (int k = 0; k < 5; ++k) {
    for (std::size_t i = 0; i < strain.size(); ++i)
      strain[i] = 0.01 * k + 0.001 * static_cast<double>(i);
    if (k == 1) writer->write_overlay(&overlay);
    if (k == 2) writer->write_overlay(&overlay);  // unchanged: nothing written
    if (k == 3) {
      overlay.removed_links = {{1, 2}};
      overlay.active.reset();
      writer->write_overlay(&overlay);
    }
    if (k == 4) writer->write_overlay(nullptr);
    ASSERT_TRUE(writer->write_frame(k / 24.0, mesh.vertices, strain));
    translate_mesh(mesh, {0.1, 0, 0});
  }
  Result<std::size_t> closed = writer->close();
  ASSERT_TRUE(closed.ok());
  EXPECT_EQ(closed.value(), std::filesystem::file_size(path));

  Result<FrameLogReader> reader = FrameLogReader::open(path);
  ASSERT_TRUE(reader.ok()) << reader.diagnostics().front().to_string();
  const FrameLogHeader& h = reader->header();
  EXPECT_EQ(h.scene_path, std::filesystem::absolute("scenes/example.yaml").lexically_normal());
  EXPECT_EQ(h.fps, 24.0);
  EXPECT_EQ(h.strain_limit, 0.4);
  EXPECT_EQ(h.node_count, 42U);
  EXPECT_EQ(h.faces, make_icosphere(1, 0.5).faces);

  TriMesh expected = make_icosphere(1, 0.5);
  LoggedFrame frame;
  for (int k = 0; k < 5; ++k) {
    Result<bool> got = reader->next(frame);
    ASSERT_TRUE(got.ok());
    ASSERT_TRUE(got.value()) << "frame " << k;
    EXPECT_EQ(frame.time, k / 24.0);  // f64: exact
    ASSERT_EQ(frame.positions.size(), 42U);
    for (std::size_t i = 0; i < 42; ++i) {
      EXPECT_NEAR(frame.positions[i].x, expected.vertices[i].x, kFloatTolerance);
      EXPECT_NEAR(frame.positions[i].z, expected.vertices[i].z, kFloatTolerance);
      EXPECT_NEAR(frame.node_strain[i], 0.01 * k + 0.001 * static_cast<double>(i), kFloatTolerance);
    }
    translate_mesh(expected, {0.1, 0, 0});
    if (k == 0 || k == 4) {
      EXPECT_EQ(frame.overlay, nullptr) << k;
    } else {
      ASSERT_NE(frame.overlay, nullptr) << k;
      EXPECT_EQ(frame.overlay->milestones.size(), 3U);
      EXPECT_EQ(frame.overlay->links, (std::vector<Edge>{{0, 1}, {1, 2}}));
      EXPECT_EQ(frame.overlay->active.has_value(), k < 3);
      EXPECT_EQ(frame.overlay->removed_links.size(), k < 3 ? 0U : 1U);
      EXPECT_NEAR(frame.overlay->milestones[2].y, 0.5, kFloatTolerance);
    }
  }
  Result<bool> end = reader->next(frame);
  ASSERT_TRUE(end.ok());
  EXPECT_FALSE(end.value());
  EXPECT_FALSE(reader->truncated());
  std::filesystem::remove_all(dir);
}

// A status record belongs to the frame after it only; frames without one have none.
TEST(FrameLog, StatusRecordsReachTheirFrameOnly) {
  const auto dir = temp_dir("status");
  const std::string path = (dir / kFrameLogFileName).string();
  const TriMesh mesh = make_icosphere(1, 0.5);
  {
    Result<FrameLogWriter> writer = FrameLogWriter::create(path, header_for(mesh));
    ASSERT_TRUE(writer.ok());
    FrameStatus status;
    status.volume_ratio = 0.93;
    status.max_strain = 0.21;
    status.replans = 2;
    status.segment_from = 7;
    status.segment_to = 12;
    status.returning = true;
    status.world_time = 4.25;
    writer->write_status(status);
    ASSERT_TRUE(writer->write_frame(0.0, mesh.vertices, {}));
    ASSERT_TRUE(writer->write_frame(0.1, mesh.vertices, {}));
    ASSERT_TRUE(writer->close().ok());
  }
  Result<FrameLogReader> reader = FrameLogReader::open(path);
  ASSERT_TRUE(reader.ok());
  LoggedFrame frame;
  ASSERT_TRUE(reader->next(frame).value());
  ASSERT_TRUE(frame.status.has_value());
  EXPECT_EQ(frame.status->volume_ratio, 0.93);
  EXPECT_EQ(frame.status->max_strain, 0.21);
  EXPECT_EQ(frame.status->replans, 2);
  EXPECT_EQ(frame.status->segment_from, 7);
  EXPECT_EQ(frame.status->segment_to, 12);
  EXPECT_TRUE(frame.status->returning);
  EXPECT_EQ(frame.status->world_time, 4.25);
  ASSERT_TRUE(reader->next(frame).value());
  EXPECT_FALSE(frame.status.has_value());
}

TEST(FrameLog, LogCutShortReadsUpToTheLastCompleteFrame) {
  const auto dir = temp_dir("cut");
  const std::string path = (dir / kFrameLogFileName).string();
  const TriMesh mesh = make_icosphere(0, 1.0);
  {
    Result<FrameLogWriter> writer = FrameLogWriter::create(path, header_for(mesh));
    ASSERT_TRUE(writer.ok());
    for (int k = 0; k < 3; ++k) ASSERT_TRUE(writer->write_frame(k * 0.1, mesh.vertices, {}));
    ASSERT_TRUE(writer->close().ok());
  }
  std::filesystem::resize_file(path, std::filesystem::file_size(path) - 10);
  Result<FrameLogReader> reader = FrameLogReader::open(path);
  ASSERT_TRUE(reader.ok());
  LoggedFrame frame;
  int frames = 0;
  while (true) {
    Result<bool> got = reader->next(frame);
    ASSERT_TRUE(got.ok());
    if (!got.value()) break;
    ++frames;
    EXPECT_EQ(frame.node_strain, std::vector<double>(12, 0.0));  // empty strain = all zero
  }
  EXPECT_EQ(frames, 2);
  EXPECT_TRUE(reader->truncated());
  std::filesystem::remove_all(dir);
}

TEST(FrameLog, BadFilesAndBadFramesAreLocatedErrors) {
  const auto dir = temp_dir("bad");
  const std::string missing = (dir / "none.bin").string();
  Result<FrameLogReader> none = FrameLogReader::open(missing);
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.diagnostics().front().where.file, missing);

  const std::string junk = (dir / "junk.bin").string();
  std::ofstream(junk) << "not a frame log at all";
  Result<FrameLogReader> bad = FrameLogReader::open(junk);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.diagnostics().front().message.find("magic"), std::string::npos);

  const TriMesh mesh = make_icosphere(0, 1.0);
  FrameLogHeader h = header_for(mesh);
  h.faces.push_back({0, 1, 99});
  EXPECT_FALSE(FrameLogWriter::create((dir / "f.bin").string(), h).ok());
  EXPECT_FALSE(FrameLogWriter::create((dir / "no/such/dir/f.bin").string(), header_for(mesh)).ok());

  Result<FrameLogWriter> writer =
      FrameLogWriter::create((dir / kFrameLogFileName).string(), header_for(mesh));
  ASSERT_TRUE(writer.ok());
  const std::vector<Vec3> too_few(5);
  EXPECT_FALSE(writer->write_frame(0.0, too_few, {}));
  EXPECT_FALSE(writer->close().ok());  // the error is kept and reported
  std::filesystem::remove_all(dir);
}

// A volumetric body's log (version 3) keeps what its node strain measures; a pressure body's is
// still version 1 (no soft obstacles), byte for byte the layout older readers know.
TEST(FrameLog, PrincipalStrainLogsAreVersion3AndRoundTrip) {
  const auto dir = temp_dir("principal");
  const TriMesh mesh = make_icosphere(1, 0.5);
  const std::string spring_path = (dir / "spring.bin").string();
  {
    Result<FrameLogWriter> writer = FrameLogWriter::create(spring_path, header_for(mesh));
    ASSERT_TRUE(writer.ok());
    EXPECT_EQ(writer->header().version, 1U);
    ASSERT_TRUE(writer->close().ok());
  }
  Result<FrameLogReader> spring = FrameLogReader::open(spring_path);
  ASSERT_TRUE(spring.ok());
  EXPECT_EQ(spring->header().version, 1U);
  EXPECT_EQ(spring->header().strain_measure, StrainMeasure::kSpring);

  const std::string path = (dir / kFrameLogFileName).string();
  FrameLogHeader header = header_for(mesh);
  header.strain_measure = StrainMeasure::kPrincipal;
  std::vector<double> strain(mesh.vertices.size());
  for (std::size_t i = 0; i < strain.size(); ++i) strain[i] = 0.002 * static_cast<double>(i);
  {
    Result<FrameLogWriter> writer = FrameLogWriter::create(path, header);
    ASSERT_TRUE(writer.ok());
    ASSERT_TRUE(writer->write_frame(0.5, mesh.vertices, strain));
    ASSERT_TRUE(writer->close().ok());
  }
  Result<FrameLogReader> log = FrameLogReader::open(path);
  ASSERT_TRUE(log.ok()) << log.diagnostics().front().to_string();
  EXPECT_EQ(log->header().version, 3U);
  EXPECT_EQ(log->header().strain_measure, StrainMeasure::kPrincipal);
  EXPECT_DOUBLE_EQ(log->header().strain_limit, 0.4);
  EXPECT_EQ(log->header().faces, mesh.faces);
  EXPECT_TRUE(log->header().soft_obstacles.empty());
  LoggedFrame frame;
  ASSERT_TRUE(log->next(frame).value());
  ASSERT_EQ(frame.node_strain.size(), strain.size());
  for (std::size_t i = 0; i < strain.size(); ++i)
    EXPECT_NEAR(frame.node_strain[i], strain[i], kFloatTolerance);
  EXPECT_FALSE(log->next(frame).value());

  // The measure byte ends the header: magic, version, path (as written: absolute), fps, limit,
  // #V, #F, faces, K.
  const std::size_t measure_at =
      8 + 4 + 4 + log->header().scene_path.size() + 8 + 8 + 4 + 4 + 12 * mesh.faces.size() + 4;
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream all;
    all << in.rdbuf();
    bytes = all.str();
  }
  ASSERT_GT(bytes.size(), measure_at);
  ASSERT_EQ(bytes[measure_at], 1);
  const std::string corrupt_path = (dir / "corrupt.bin").string();
  std::string corrupt = bytes;
  corrupt[measure_at] = 7;
  std::ofstream(corrupt_path, std::ios::binary) << corrupt;
  Result<FrameLogReader> bad = FrameLogReader::open(corrupt_path);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.diagnostics().front().where.file, corrupt_path);
  EXPECT_NE(bad.diagnostics().front().message.find("strain measure 7"), std::string::npos)
      << bad.diagnostics().front().message;
  const std::string short_path = (dir / "short.bin").string();
  std::ofstream(short_path, std::ios::binary) << bytes.substr(0, measure_at);
  Result<FrameLogReader> cut = FrameLogReader::open(short_path);
  ASSERT_FALSE(cut.ok());
  EXPECT_NE(cut.diagnostics().front().message.find("cut short"), std::string::npos)
      << cut.diagnostics().front().message;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace softplan::render
