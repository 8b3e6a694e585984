#include "run/node_record.hpp"

#include <unistd.h>

#include <bit>
#include <cstring>
#include <filesystem>

#include "base/output_file.hpp"

namespace softplan::run {
namespace {

static_assert(std::endian::native == std::endian::little,
              "nodes.bin is written in the host's byte order, which must be little-endian");

constexpr char kMagic[8] = {'S', 'P', 'N', 'O', 'D', 'E', 'S', '\0'};

template <class T>
void put(std::string& out, const T& value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));
}

void put_points(std::string& out, std::span<const Vec3> points) {
  for (const Vec3& p : points) {
    put(out, p.x);
    put(out, p.y);
    put(out, p.z);
  }
}

}  // namespace

std::size_t node_record_bytes(std::size_t nodes, bool velocities) {
  return 8 + 8 + nodes * 24 * (velocities ? 2 : 1);
}

std::size_t node_header_bytes(std::size_t nodes, std::size_t faces) {
  return 8 + 4 * 4 + 8 + nodes * 8 + faces * 12;
}

NodeSampler::NodeSampler(std::int64_t every, bool velocities)
    : every_(every < 1 ? 1 : every), velocities_(velocities) {}

void NodeSampler::on_step(const StepRecord& record) {
  if (record.sim == nullptr) return;
  const Simulator& sim = *record.sim;
  if (record.index % every_ == 0) {
    world_time_ = sim.time();
    keep(record.index, record.time, sim.positions(),
         velocities_ ? sim.velocities() : std::span<const Vec3>());
    last_kept_ = record.index;
    pending_step_ = -1;
    return;
  }
  // Copied now: the record (and the simulator's state) is gone when the run finishes.
  pending_step_ = record.index;
  pending_time_ = record.time;
  pending_world_time_ = sim.time();
  const std::span<const Vec3> x = sim.positions();
  pending_positions_.assign(x.begin(), x.end());
  if (velocities_) {
    const std::span<const Vec3> v = sim.velocities();
    pending_velocities_.assign(v.begin(), v.end());
  }
}

void NodeSampler::on_finish(const RunResult& /*result*/) {
  if (pending_step_ > last_kept_) {
    world_time_ = pending_world_time_;
    keep(pending_step_, pending_time_, pending_positions_, pending_velocities_);
    last_kept_ = pending_step_;
  }
  pending_step_ = -1;
}

void NodeMemory::keep(std::int64_t step, double time, std::span<const Vec3> x,
                      std::span<const Vec3> v) {
  steps.push_back(step);
  times.push_back(time);
  world_times.push_back(world_time());
  for (const Vec3& p : x) position_values.insert(position_values.end(), {p.x, p.y, p.z});
  for (const Vec3& p : v) velocity_values.insert(velocity_values.end(), {p.x, p.y, p.z});
}

NodeFile::NodeFile(std::int64_t every, bool velocities) : NodeSampler(every, velocities) {}

NodeFile::~NodeFile() {
  if (fd_ >= 0) {
    ::close(fd_);
    ::unlink(partial_.c_str());  // never completed: no torn file stays behind
  }
}

bool NodeFile::open(const std::string& dir, std::span<const double> masses,
                    std::span<const Face> faces, std::string& error) {
  path_ = (std::filesystem::path(dir) / kNodesFileName).string();
  partial_ = path_ + kPartialSuffix;
  fd_ = create_output_file(partial_, error);
  if (fd_ < 0) return false;
  std::string header(kMagic, sizeof kMagic);
  put(header, kNodesVersion);
  put(header, velocities() ? kNodesVelocitiesFlag : std::uint32_t{0});
  put(header, static_cast<std::uint32_t>(masses.size()));
  put(header, static_cast<std::uint32_t>(faces.size()));
  put(header, every());
  for (const double m : masses) put(header, m);
  for (const Face& f : faces)
    for (const std::int32_t i : f) put(header, static_cast<std::uint32_t>(i));
  std::string reason;
  if (!write_all(fd_, header, reason)) {
    error = "cannot write `" + partial_ + "`: " + reason;
    return false;
  }
  return true;
}

void NodeFile::keep(std::int64_t step, double time, std::span<const Vec3> x,
                    std::span<const Vec3> v) {
  if (fd_ < 0 || !failure_.empty()) return;
  buffer_.clear();
  put(buffer_, step);
  put(buffer_, time);
  put_points(buffer_, x);
  put_points(buffer_, v);
  std::string reason;
  if (!write_all(fd_, buffer_, reason)) failure_ = reason;
}

bool NodeFile::close(std::string& error) {
  if (fd_ < 0) return false;
  const int fd = fd_;
  fd_ = -1;
  if (!failure_.empty()) {
    ::close(fd);
    ::unlink(partial_.c_str());
    error = "writing `" + partial_ + "` failed: " + failure_;
    return false;
  }
  return commit_output_file(fd, partial_, path_, error);
}

}  // namespace softplan::run
