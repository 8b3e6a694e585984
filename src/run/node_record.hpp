#pragma once
// The body's state during a run, every N-th step: the run's observer that samples the simulator
// (NodeSampler), kept in memory for Python (NodeMemory) or streamed to RUN_DIR/nodes.bin for
// `softplan run --record-nodes N` (NodeFile). Both sample the same steps, so a Python record and
// the file hold the same doubles.
//
// Which steps: record 0 (the initial state, before the first step) and every record whose index
// is a multiple of N, plus the run's last record when it is not one of those, so that the final
// state is always there.
//
// nodes.bin, all little-endian (docs/outputs.md has the table):
//   header   "SPNODES\0" (8 bytes), u32 version (= 1), u32 flags (bit 0: velocities), u32 #V,
//            u32 #F, i64 every (N), #V f64 masses (kg), #F × 3 u32 faces
//   records  i64 step (the record index), f64 time (s, the run clock), #V × 3 f64 positions (m),
//            and with the velocities flag #V × 3 f64 velocities (m/s)
// The record count is what the file's size holds; the file is written to nodes.bin.partial and
// renamed when complete, so a nodes.bin that ends inside a record is damaged, never a run cut
// short.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "softplan/geometry/tri_mesh.hpp"
#include "softplan/run/run_observer.hpp"

namespace softplan::run {

inline constexpr const char* kNodesFileName = "nodes.bin";
inline constexpr std::uint32_t kNodesVersion = 1;
inline constexpr std::uint32_t kNodesVelocitiesFlag = 1;

// The bytes of one nodes.bin record, and of its header.
std::size_t node_record_bytes(std::size_t nodes, bool velocities);
std::size_t node_header_bytes(std::size_t nodes, std::size_t faces);

// Picks the states (see the file comment) and hands each to keep(). `every` must be >= 1.
class NodeSampler : public RunObserver {
 public:
  NodeSampler(std::int64_t every, bool velocities);
  void on_step(const StepRecord& record) override;
  void on_finish(const RunResult& result) override;

  [[nodiscard]] std::int64_t every() const { return every_; }
  [[nodiscard]] bool velocities() const { return velocities_; }

 protected:
  virtual void keep(std::int64_t step, double time, std::span<const Vec3> positions,
                    std::span<const Vec3> velocities) = 0;
  // The simulator's clock at the state being kept.
  [[nodiscard]] double world_time() const { return world_time_; }

 private:
  double world_time_ = 0.0;
  std::int64_t every_ = 1;
  bool velocities_ = false;
  std::int64_t last_kept_ = -1;
  // The latest record not kept: the run's last one is kept at on_finish.
  std::int64_t pending_step_ = -1;
  double pending_time_ = 0.0;
  double pending_world_time_ = 0.0;
  std::vector<Vec3> pending_positions_;
  std::vector<Vec3> pending_velocities_;
};

// The sampled states in memory, as flat arrays (T × #V × 3).
class NodeMemory final : public NodeSampler {
 public:
  using NodeSampler::NodeSampler;
  std::vector<std::int64_t> steps;
  std::vector<double> times;
  std::vector<double>
      world_times;  // the simulator's clock (moving obstacles): a restore rewinds it
  std::vector<double> position_values;  // T × #V × 3
  std::vector<double> velocity_values;  // T × #V × 3, or empty

 protected:
  void keep(std::int64_t step, double time, std::span<const Vec3> positions,
            std::span<const Vec3> velocities) override;
};

// The sampled states streamed to DIR/nodes.bin.partial, renamed to DIR/nodes.bin by close().
class NodeFile final : public NodeSampler {
 public:
  NodeFile(std::int64_t every, bool velocities);
  ~NodeFile() override;
  NodeFile(const NodeFile&) = delete;
  NodeFile& operator=(const NodeFile&) = delete;

  // Creates DIR/nodes.bin.partial and writes the header. False with `error` naming the file.
  bool open(const std::string& dir, std::span<const double> masses, std::span<const Face> faces,
            std::string& error);
  // Syncs and renames the file into place; false (the error naming the file and the OS's reason)
  // if any write failed.
  bool close(std::string& error);

 protected:
  void keep(std::int64_t step, double time, std::span<const Vec3> positions,
            std::span<const Vec3> velocities) override;

 private:
  int fd_ = -1;
  std::string path_;
  std::string partial_;
  std::string buffer_;
  std::string failure_;  // the first write error's reason
};

}  // namespace softplan::run
