// nodes.bin from a run: which steps, the layout's sizes, the last state bit for bit, and no torn
// file when a run does not finish.

#include "run/node_record.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "run_test_support.hpp"
#include "sim/soft_body_model.hpp"
#include "softplan/run/run.hpp"

namespace softplan::run {
namespace {

namespace fs = std::filesystem;

std::vector<char> bytes_of(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

template <class T>
T read_at(const std::vector<char>& bytes, std::size_t offset) {
  T value{};
  std::memcpy(&value, bytes.data() + offset, sizeof(T));
  return value;
}

fs::path fresh_dir(const char* name) {
  const fs::path dir = fs::temp_directory_path() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(NodeRecord, StepZeroEveryNthAndTheLastBitForBit) {
  const fs::path dir = fresh_dir("softplan_node_record_test");
  Result<RunContext> context = RunContext::create(test::drop_scene(0.002, 0.05), {});
  ASSERT_TRUE(context.ok());
  const SoftBodyModel& model = context->model();
  NodeFile file(/*every=*/4, /*velocities=*/true);
  NodeMemory memory(4, false);
  std::string error;
  ASSERT_TRUE(file.open(dir.string(), model.masses, model.faces, error)) << error;
  RunObserver* observers[] = {&file, &memory};
  const RunResult result = run_scene(context.value(), {}, observers);
  ASSERT_TRUE(file.close(error)) << error;
  const std::int64_t steps = result.stats.steps;
  ASSERT_EQ(steps, 25);  // 0.05 s at 2 ms
  const std::vector<std::int64_t> expected{0, 4, 8, 12, 16, 20, 24, 25};
  EXPECT_EQ(memory.steps, expected);
  EXPECT_TRUE(memory.velocity_values.empty());

  const std::vector<char> bytes = bytes_of(dir / kNodesFileName);
  const std::size_t n = model.node_count();
  const std::size_t header = node_header_bytes(n, model.faces.size());
  const std::size_t record = node_record_bytes(n, true);
  ASSERT_EQ(bytes.size(), header + expected.size() * record);
  EXPECT_EQ(std::string(bytes.data(), 8), std::string("SPNODES\0", 8));
  EXPECT_EQ(read_at<std::uint32_t>(bytes, 8), kNodesVersion);
  EXPECT_EQ(read_at<std::uint32_t>(bytes, 12), kNodesVelocitiesFlag);
  EXPECT_EQ(read_at<std::uint32_t>(bytes, 16), n);
  EXPECT_EQ(read_at<std::int64_t>(bytes, 24), 4);
  EXPECT_EQ(read_at<double>(bytes, 32), model.masses[0]);
  // The last record is the simulator's state after the run, exactly.
  const std::size_t last = header + (expected.size() - 1) * record;
  EXPECT_EQ(read_at<std::int64_t>(bytes, last), 25);
  EXPECT_EQ(read_at<double>(bytes, last + 8), result.stats.sim_seconds);
  const std::span<const Vec3> x = context->simulator().positions();
  const std::span<const Vec3> v = context->simulator().velocities();
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(read_at<double>(bytes, last + 16 + 24 * i + 8), x[i].y);
    EXPECT_EQ(read_at<double>(bytes, last + 16 + 24 * (n + i)), v[i].x);
  }
  // The memory record holds the same doubles.
  EXPECT_EQ(memory.position_values[(expected.size() - 1) * 3 * n + 1], x[0].y);
  EXPECT_FALSE(fs::exists(dir / (std::string(kNodesFileName) + ".partial")));
  fs::remove_all(dir);
}

TEST(NodeRecord, AnUnfinishedFileLeavesNothing) {
  const fs::path dir = fresh_dir("softplan_node_record_unfinished");
  {
    NodeFile file(1, false);
    std::string error;
    ASSERT_TRUE(file.open(dir.string(), std::vector<double>{1.0}, {}, error)) << error;
    EXPECT_TRUE(fs::exists(dir / "nodes.bin.partial"));
  }  // never closed: a run that failed before its end
  EXPECT_TRUE(fs::is_empty(dir));
  NodeFile file(1, false);
  std::string error;
  EXPECT_FALSE(file.open((dir / "missing" / "folder").string(), {}, {}, error));
  EXPECT_NE(error.find("nodes.bin.partial"), std::string::npos) << error;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace softplan::run
