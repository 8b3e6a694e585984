#include "softplan/render/frame_log.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <bit>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <iterator>
#include <limits>
#include <utility>

#include "base/input_file.hpp"
#include "base/output_file.hpp"

namespace softplan::render {
namespace {

static_assert(std::endian::native == std::endian::little,
              "the frame log is written in the host's byte order, which must be little-endian");

constexpr char kMagic[8] = {'S', 'P', 'F', 'R', 'A', 'M', 'E', 'S'};
constexpr std::uint32_t kVersion = 3;
constexpr std::uint32_t kFirstVersion = 1;      // no soft obstacles
constexpr std::uint32_t kObstaclesVersion = 2;  // soft obstacles, spring strain
constexpr std::uint8_t kFrameTag = 'F';
constexpr std::uint8_t kOverlayTag = 'O';
constexpr std::uint8_t kStatusTag = 'S';
constexpr std::uint32_t kStatusPayloadV1 = 8 + 8 + 4 + 4 + 4 + 1;
constexpr std::uint32_t kStatusPayload = kStatusPayloadV1 + 8;  // + f64 world time
// Sanity limits a corrupt header could otherwise turn into huge allocations.
constexpr std::uint32_t kMaxNodes = 50'000'000;
constexpr std::uint32_t kMaxPathBytes = 1 << 16;
constexpr std::uint32_t kMaxSoftObstacles = 1 << 16;

Diagnostic log_error(const std::string& path, std::string message) {
  return make_error(SourceLocation{path, 0, 0}, "", std::move(message));
}

// resize + memcpy rather than insert: GCC 12 reports false overflows for small inserts at -O3.
void append_bytes(std::vector<std::uint8_t>& out, const void* data, std::size_t n) {
  const std::size_t at = out.size();
  out.resize(at + n);
  std::memcpy(out.data() + at, data, n);
}
template <class T>
void append(std::vector<std::uint8_t>& out, const T& value) {
  append_bytes(out, &value, sizeof(T));
}
void append_u32(std::vector<std::uint8_t>& out, std::size_t v) {
  append(out, static_cast<std::uint32_t>(v));
}
void append_vec3f(std::vector<std::uint8_t>& out, const Vec3& v) {
  append(out, static_cast<float>(v.x));
  append(out, static_cast<float>(v.y));
  append(out, static_cast<float>(v.z));
}
void append_edges(std::vector<std::uint8_t>& out, const std::vector<Edge>& edges) {
  append_u32(out, edges.size());
  for (const Edge& e : edges) {
    append(out, static_cast<std::uint32_t>(e[0]));
    append(out, static_cast<std::uint32_t>(e[1]));
  }
}

void append_faces(std::vector<std::uint8_t>& out, const std::vector<Face>& faces) {
  append_u32(out, faces.size());
  for (const Face& f : faces) {
    for (const std::int32_t i : f) append(out, static_cast<std::uint32_t>(i));
  }
}

// Why a soft obstacle's faces cannot be logged (an index outside its nodes, a name too long).
std::optional<std::string> body_face_problem(const LoggedBody& body) {
  if (body.name.size() > kMaxPathBytes) return "soft obstacle name too long";
  for (const Face& f : body.faces) {
    for (const std::int32_t i : f) {
      if (i < 0 || static_cast<std::uint32_t>(i) >= body.node_count) {
        return "soft obstacle " + body.name + ": face index " + std::to_string(i) +
               " is outside its " + std::to_string(body.node_count) + " nodes";
      }
    }
  }
  return std::nullopt;
}

// Bytes of a frame record's payload: time, then 16 bytes a node of every body.
std::uint64_t frame_payload_bytes(const FrameLogHeader& h) {
  std::uint64_t nodes = h.node_count;
  for (const LoggedBody& body : h.soft_obstacles) nodes += body.node_count;
  return 8 + 16 * nodes;
}

void append_state(std::vector<std::uint8_t>& out, std::span<const Vec3> positions,
                  std::span<const double> node_strain) {
  for (const Vec3& p : positions) append_vec3f(out, p);
  for (std::size_t i = 0; i < positions.size(); ++i) {
    append(out, static_cast<float>(node_strain.empty() ? 0.0 : node_strain[i]));
  }
}

// Bounds-checked reading of a byte range.
class Cursor {
 public:
  Cursor(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  template <class T>
  bool read(T& value) {
    if (size_ - offset_ < sizeof(T)) return false;
    std::memcpy(&value, data_ + offset_, sizeof(T));
    offset_ += sizeof(T);
    return true;
  }
  bool read_vec3f(Vec3& v) {
    float xyz[3];
    if (!read(xyz)) return false;
    v = {xyz[0], xyz[1], xyz[2]};
    return true;
  }
  [[nodiscard]] std::size_t remaining() const { return size_ - offset_; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t offset_ = 0;
};

bool read_edges(Cursor& c, std::vector<Edge>& edges) {
  std::uint32_t n = 0;
  if (!c.read(n) || c.remaining() / 8 < n) return false;
  edges.resize(n);
  for (Edge& e : edges) {
    std::uint32_t a = 0;
    std::uint32_t b = 0;
    c.read(a);
    c.read(b);
    e = {static_cast<std::int32_t>(a), static_cast<std::int32_t>(b)};
  }
  return true;
}

bool read_points(Cursor& c, std::vector<Vec3>& points) {
  std::uint32_t n = 0;
  if (!c.read(n) || c.remaining() / 12 < n) return false;
  points.resize(n);
  for (Vec3& p : points) c.read_vec3f(p);
  return true;
}

// The log at `path` opened without blocking and judged by the descriptor itself: a FIFO put in
// the log's place after check_input_file still cannot hang the reader. Sets `size`.
Result<std::FILE*> open_regular_file(const std::string& path, std::uint64_t& size) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    return log_error(path, std::string("cannot read the frame log: ") + std::strerror(errno));
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    return log_error(path, "the frame log is not a regular file");
  }
  std::FILE* file = ::fdopen(fd, "rb");
  if (file == nullptr) {
    const int error = errno;
    ::close(fd);
    return log_error(path, std::string("cannot read the frame log: ") + std::strerror(error));
  }
  size = static_cast<std::uint64_t>(st.st_size);
  return file;
}

// The header's faces from their corner indices, each checked against the node count.
std::optional<Diagnostic> faces_from_indices(const std::string& path,
                                             const std::vector<std::uint32_t>& indices,
                                             FrameLogHeader& h) {
  h.faces.resize(indices.size() / 3);
  for (std::size_t k = 0; k < indices.size(); ++k) {
    const std::uint32_t v = indices[k];
    if (v >= h.node_count) {
      return log_error(path, "frame log face index " + std::to_string(v) + " is outside the " +
                                 std::to_string(h.node_count) + " nodes");
    }
    h.faces[k / 3][k % 3] = static_cast<std::int32_t>(v);
  }
  return std::nullopt;
}

std::optional<Diagnostic> check_rates(const std::string& path, const FrameLogHeader& h) {
  if (!(h.fps > 0.0) || !std::isfinite(h.fps)) {
    return log_error(path, "frame log fps " + std::to_string(h.fps) + " is not positive");
  }
  if (!(h.strain_limit > 0.0) || !std::isfinite(h.strain_limit)) {
    return log_error(path, "frame log strain limit " + std::to_string(h.strain_limit) +
                               " is not a positive number");
  }
  return std::nullopt;
}

// A status record's payload (kStatusPayloadV1 has no world time).
FrameStatus read_status(Cursor& body, std::uint32_t payload) {
  FrameStatus status;
  std::int32_t replans = 0;
  std::int32_t from = 0;
  std::int32_t to = 0;
  std::uint8_t returning = 0;
  body.read(status.volume_ratio);
  body.read(status.max_strain);
  body.read(replans);
  body.read(from);
  body.read(to);
  body.read(returning);
  if (payload == kStatusPayload) body.read(status.world_time);
  status.replans = replans;
  status.segment_from = from;
  status.segment_to = to;
  status.returning = returning != 0;
  return status;
}

// n positions and n strains of one body.
void read_state(Cursor& body, std::size_t n, std::vector<Vec3>& positions,
                std::vector<double>& node_strain) {
  positions.resize(n);
  for (Vec3& p : positions) body.read_vec3f(p);
  node_strain.resize(n);
  for (double& s : node_strain) {
    float v = 0.0F;
    body.read(v);
    s = v;
  }
}

// A frame record's payload: its time, then every body's positions and strains.
void read_frame(Cursor& body, const FrameLogHeader& h, LoggedFrame& frame) {
  body.read(frame.time);
  read_state(body, h.node_count, frame.positions, frame.node_strain);
  frame.soft_obstacles.resize(h.soft_obstacles.size());
  for (std::size_t k = 0; k < h.soft_obstacles.size(); ++k) {
    read_state(body, h.soft_obstacles[k].node_count, frame.soft_obstacles[k].positions,
               frame.soft_obstacles[k].node_strain);
  }
}

// An overlay record's payload into `out` (nothing when it shows nothing); false when malformed.
bool read_overlay(Cursor& body, std::shared_ptr<const RoadmapOverlay>& out) {
  auto overlay = std::make_shared<RoadmapOverlay>();
  std::uint8_t has_active = 0;
  Vec3 active;
  if (!read_points(body, overlay->milestones) || !read_edges(body, overlay->links) ||
      !read_edges(body, overlay->removed_links) || !read_points(body, overlay->path) ||
      !body.read(has_active) || !body.read_vec3f(active)) {
    return false;
  }
  if (has_active != 0) overlay->active = active;
  const bool empty = overlay->milestones.empty() && overlay->path.empty() && !overlay->active;
  out = empty ? nullptr : std::shared_ptr<const RoadmapOverlay>(std::move(overlay));
  return true;
}

}  // namespace

// ---- writer ----

Result<FrameLogWriter> FrameLogWriter::create(const std::string& path, FrameLogHeader header) {
  std::error_code ec;
  if (!header.scene_path.empty()) {
    const std::filesystem::path absolute = std::filesystem::absolute(header.scene_path, ec);
    if (!ec) header.scene_path = absolute.lexically_normal().string();
  }
  for (const Face& f : header.faces) {
    for (const std::int32_t i : f) {
      if (i < 0 || static_cast<std::uint32_t>(i) >= header.node_count) {
        return log_error(path, "face index " + std::to_string(i) + " is outside the " +
                                   std::to_string(header.node_count) + " nodes");
      }
    }
  }
  for (const LoggedBody& body : header.soft_obstacles) {
    if (std::optional<std::string> bad = body_face_problem(body)) return log_error(path, *bad);
  }
  if (header.soft_obstacles.size() > kMaxSoftObstacles)
    return log_error(path, "too many soft obstacles");
  if (frame_payload_bytes(header) > std::numeric_limits<std::uint32_t>::max())
    return log_error(path, "the bodies have too many nodes for one frame record");
  if (header.scene_path.size() > kMaxPathBytes) return log_error(path, "scene path too long");
  // Written in place (a cut-short log still replays), but always as a new file: a link planted
  // at its name is refused, never followed (softplan/base/output_file.hpp).
  std::string create_error;
  const int fd = create_output_file(path, create_error);
  std::FILE* file = fd < 0 ? nullptr : ::fdopen(fd, "wb");
  if (file == nullptr) {
    if (fd >= 0) ::close(fd);
    return log_error(path, "cannot create the frame log: " +
                               (fd < 0 ? create_error : std::string(std::strerror(errno))));
  }
  FrameLogWriter writer(file, path, std::move(header));
  std::vector<std::uint8_t>& out = writer.buffer_;
  append_bytes(out, kMagic, sizeof kMagic);
  // A world without soft obstacles is logged as version 1, byte for byte as before them, so that
  // every reader of that layout keeps reading it.
  // Likewise a pressure body is logged as version 2 at most: only a volumetric body's principal
  // strain needs version 3.
  const bool principal = writer.header_.strain_measure == StrainMeasure::kPrincipal;
  const std::uint32_t version = principal                               ? kVersion
                                : writer.header_.soft_obstacles.empty() ? kFirstVersion
                                                                        : kObstaclesVersion;
  append(out, version);
  append_u32(out, writer.header_.scene_path.size());
  append_bytes(out, writer.header_.scene_path.data(), writer.header_.scene_path.size());
  append(out, writer.header_.fps);
  append(out, writer.header_.strain_limit);
  append(out, writer.header_.node_count);
  append_faces(out, writer.header_.faces);
  if (version >= 2) {
    append_u32(out, writer.header_.soft_obstacles.size());
    for (const LoggedBody& body : writer.header_.soft_obstacles) {
      append_u32(out, body.name.size());
      append_bytes(out, body.name.data(), body.name.size());
      append(out, body.node_count);
      append_faces(out, body.faces);
    }
  }
  if (version >= 3) append(out, static_cast<std::uint8_t>(writer.header_.strain_measure));
  writer.header_.version = version;
  writer.put(out.data(), out.size());
  if (!writer.error_.empty()) return log_error(path, writer.error_);
  return writer;
}

FrameLogWriter::FrameLogWriter(std::FILE* file, std::string path, FrameLogHeader header)
    : file_(file), path_(std::move(path)), header_(std::move(header)) {}

FrameLogWriter::FrameLogWriter(FrameLogWriter&& other) noexcept
    : file_(std::exchange(other.file_, nullptr)),
      path_(std::move(other.path_)),
      header_(std::move(other.header_)),
      buffer_(std::move(other.buffer_)),
      last_overlay_(std::move(other.last_overlay_)),
      overlay_written_(other.overlay_written_),
      bytes_(other.bytes_),
      error_(std::move(other.error_)) {}

FrameLogWriter& FrameLogWriter::operator=(FrameLogWriter&& other) noexcept {
  if (this != &other) {
    if (file_ != nullptr) std::fclose(file_);
    file_ = std::exchange(other.file_, nullptr);
    path_ = std::move(other.path_);
    header_ = std::move(other.header_);
    buffer_ = std::move(other.buffer_);
    last_overlay_ = std::move(other.last_overlay_);
    overlay_written_ = other.overlay_written_;
    bytes_ = other.bytes_;
    error_ = std::move(other.error_);
  }
  return *this;
}

FrameLogWriter::~FrameLogWriter() {
  if (file_ != nullptr) std::fclose(file_);
}

void FrameLogWriter::put(const void* data, std::size_t bytes) {
  if (file_ == nullptr || !error_.empty()) return;
  if (std::fwrite(data, 1, bytes, file_) != bytes) {
    fail(std::string("write failed: ") + std::strerror(errno));
    return;
  }
  bytes_ += bytes;
}

void FrameLogWriter::fail(std::string message) {
  if (error_.empty()) error_ = std::move(message);
}

void FrameLogWriter::write_overlay(const RoadmapOverlay* overlay) {
  static const RoadmapOverlay kNone;
  const RoadmapOverlay& o = overlay != nullptr ? *overlay : kNone;
  if (overlay_written_ ? o == last_overlay_ : o == kNone) return;
  buffer_.clear();
  append(buffer_, kOverlayTag);
  append(buffer_, std::uint32_t{0});  // payload size, patched below
  append_u32(buffer_, o.milestones.size());
  for (const Vec3& p : o.milestones) append_vec3f(buffer_, p);
  append_edges(buffer_, o.links);
  append_edges(buffer_, o.removed_links);
  append_u32(buffer_, o.path.size());
  for (const Vec3& p : o.path) append_vec3f(buffer_, p);
  append(buffer_, static_cast<std::uint8_t>(o.active ? 1 : 0));
  append_vec3f(buffer_, o.active.value_or(Vec3{}));
  const auto payload = static_cast<std::uint32_t>(buffer_.size() - 5);
  std::memcpy(buffer_.data() + 1, &payload, sizeof payload);
  put(buffer_.data(), buffer_.size());
  last_overlay_ = o;
  overlay_written_ = true;
}

void FrameLogWriter::write_status(const FrameStatus& status) {
  buffer_.clear();
  append(buffer_, kStatusTag);
  append_u32(buffer_, kStatusPayload);
  append(buffer_, status.volume_ratio);
  append(buffer_, status.max_strain);
  append(buffer_, static_cast<std::int32_t>(status.replans));
  append(buffer_, static_cast<std::int32_t>(status.segment_from));
  append(buffer_, static_cast<std::int32_t>(status.segment_to));
  append(buffer_, static_cast<std::uint8_t>(status.returning ? 1 : 0));
  append(buffer_, status.world_time);
  put(buffer_.data(), buffer_.size());
}

bool FrameLogWriter::write_frame(double time, std::span<const Vec3> positions,
                                 std::span<const double> node_strain,
                                 std::span<const BodyState> soft_obstacles) {
  if (!check_frame_sizes(time, positions, node_strain, soft_obstacles)) return false;
  const std::uint64_t payload = frame_payload_bytes(header_);
  buffer_.clear();
  buffer_.reserve(5 + payload);
  append(buffer_, kFrameTag);
  append_u32(buffer_, payload);
  append(buffer_, time);
  append_state(buffer_, positions, node_strain);
  for (const BodyState& body : soft_obstacles) {
    append_state(buffer_, body.positions, body.node_strain);
  }
  put(buffer_.data(), buffer_.size());
  return error_.empty();
}

bool FrameLogWriter::check_frame_sizes(double time, std::span<const Vec3> positions,
                                       std::span<const double> node_strain,
                                       std::span<const BodyState> soft_obstacles) {
  const auto wrong = [](std::size_t nodes, std::span<const Vec3> x, std::span<const double> s) {
    return x.size() != nodes || (!s.empty() && s.size() != nodes);
  };
  const std::string at = "frame at t = " + std::to_string(time) + " s has ";
  if (wrong(header_.node_count, positions, node_strain)) {
    fail(at + std::to_string(positions.size()) + " positions and " +
         std::to_string(node_strain.size()) + " strains for " + std::to_string(header_.node_count) +
         " nodes");
    return false;
  }
  if (soft_obstacles.size() != header_.soft_obstacles.size()) {
    fail(at + std::to_string(soft_obstacles.size()) + " soft obstacles for " +
         std::to_string(header_.soft_obstacles.size()));
    return false;
  }
  for (std::size_t k = 0; k < soft_obstacles.size(); ++k) {
    const LoggedBody& body = header_.soft_obstacles[k];
    if (wrong(body.node_count, soft_obstacles[k].positions, soft_obstacles[k].node_strain)) {
      fail(at + std::to_string(soft_obstacles[k].positions.size()) +
           " positions for soft obstacle " + body.name + "'s " + std::to_string(body.node_count) +
           " nodes");
      return false;
    }
  }
  return true;
}

Result<std::size_t> FrameLogWriter::close() {
  if (file_ != nullptr) {
    if (std::fclose(file_) != 0) fail(std::string("close failed: ") + std::strerror(errno));
    file_ = nullptr;
  }
  if (!error_.empty()) return log_error(path_, error_);
  return bytes_;
}

// ---- reader ----

void FrameLogReader::FileCloser::operator()(std::FILE* file) const {
  if (file != nullptr) std::fclose(file);
}

bool FrameLogReader::read_exact(void* data, std::size_t bytes) {
  if (remaining() < bytes) return false;
  if (bytes > 0 && std::fread(data, 1, bytes, file_.get()) != bytes) {
    // The file shrank since it was opened: what is left is cut short.
    file_size_ = offset_;
    return false;
  }
  offset_ += bytes;
  return true;
}

bool FrameLogReader::skip(std::size_t bytes) {
  if (remaining() < bytes) return false;
  if (bytes > 0 && std::fseek(file_.get(), static_cast<long>(bytes), SEEK_CUR) != 0) return false;
  offset_ += bytes;
  return true;
}

Result<FrameLogReader> FrameLogReader::open(const std::string& path) {
  // A FIFO would block, /dev/zero never ends, a folder is no log, a huge file is refused: say so
  // before opening anything.
  if (std::optional<std::string> problem = check_input_file(path, InputKind::kFrameLog)) {
    const bool missing = *problem == "does not exist";
    return log_error(
        path, "the frame log " + *problem + (missing ? " (was the run made with --frames?)" : ""));
  }
  FrameLogReader reader;
  reader.path_ = path;
  Result<std::FILE*> file = open_regular_file(path, reader.file_size_);
  if (!file.ok()) return Result<FrameLogReader>::failure(file.diagnostics());
  reader.file_.reset(file.value());

  char magic[8] = {0};
  std::uint32_t version = 0;
  if (!reader.read_exact(magic, sizeof magic) || std::memcmp(magic, kMagic, sizeof magic) != 0) {
    return log_error(path, "not a softplan frame log (bad magic)");
  }
  if (!reader.read_exact(&version, sizeof version) || version < kFirstVersion ||
      version > kVersion) {
    return log_error(path, "frame log version " + std::to_string(version) +
                               " is not supported (this build reads versions 1 to 3)");
  }
  reader.header_.version = version;
  FrameLogHeader& h = reader.header_;
  const auto cut_short = [&path] { return log_error(path, "frame log header is cut short"); };
  std::uint32_t path_bytes = 0;
  if (!reader.read_exact(&path_bytes, sizeof path_bytes)) return cut_short();
  if (path_bytes > kMaxPathBytes) {
    return log_error(path, "frame log header is corrupt: a scene path of " +
                               std::to_string(path_bytes) + " bytes (at most " +
                               std::to_string(kMaxPathBytes) + ")");
  }
  h.scene_path.resize(path_bytes);
  std::uint32_t face_count = 0;
  if (!reader.read_exact(h.scene_path.data(), path_bytes) ||
      !reader.read_exact(&h.fps, sizeof h.fps) ||
      !reader.read_exact(&h.strain_limit, sizeof h.strain_limit) ||
      !reader.read_exact(&h.node_count, sizeof h.node_count) ||
      !reader.read_exact(&face_count, sizeof face_count)) {
    return cut_short();
  }
  if (h.node_count > kMaxNodes) {
    return log_error(path, "frame log header is corrupt: " + std::to_string(h.node_count) +
                               " nodes (at most " + std::to_string(kMaxNodes) + ")");
  }
  // The counts are judged against the file before anything is allocated for them.
  if (std::uint64_t{face_count} * 12 > reader.remaining()) {
    return log_error(path,
                     "frame log header is corrupt or cut short: " + std::to_string(face_count) +
                         " faces need " + std::to_string(std::uint64_t{face_count} * 12) +
                         " bytes, but only " + std::to_string(reader.remaining()) + " follow");
  }
  std::vector<std::uint32_t> indices(std::size_t{face_count} * 3);
  if (!reader.read_exact(indices.data(), indices.size() * sizeof(std::uint32_t))) {
    return cut_short();
  }
  if (std::optional<Diagnostic> bad = faces_from_indices(path, indices, h)) return *bad;
  if (std::optional<Diagnostic> bad = check_rates(path, h)) return *bad;
  if (version >= 2) {
    if (std::optional<Diagnostic> bad = reader.read_soft_obstacles()) return *bad;
  }
  if (version >= 3) {
    std::uint8_t measure = 0;
    if (!reader.read_exact(&measure, sizeof measure)) return cut_short();
    if (measure > static_cast<std::uint8_t>(StrainMeasure::kPrincipal)) {
      return log_error(path, "frame log header is corrupt: strain measure " +
                                 std::to_string(measure) + " (0 spring, 1 principal)");
    }
    h.strain_measure = static_cast<StrainMeasure>(measure);
  }
  return reader;
}

std::optional<Diagnostic> FrameLogReader::read_soft_obstacles() {
  const auto cut_short = [this] { return log_error(path_, "frame log header is cut short"); };
  std::uint32_t count = 0;
  if (!read_exact(&count, sizeof count)) return cut_short();
  // Each obstacle takes at least 12 bytes (name length, #V, #F): judged before allocating.
  if (count > kMaxSoftObstacles || std::uint64_t{count} * 12 > remaining()) {
    return log_error(path_,
                     "frame log header is corrupt: " + std::to_string(count) + " soft obstacles");
  }
  header_.soft_obstacles.resize(count);
  for (LoggedBody& body : header_.soft_obstacles) {
    std::uint32_t name_bytes = 0;
    if (!read_exact(&name_bytes, sizeof name_bytes)) return cut_short();
    if (name_bytes > kMaxPathBytes || name_bytes > remaining()) {
      return log_error(path_, "frame log header is corrupt: a soft obstacle name of " +
                                  std::to_string(name_bytes) + " bytes");
    }
    body.name.resize(name_bytes);
    std::uint32_t face_count = 0;
    if (!read_exact(body.name.data(), name_bytes) ||
        !read_exact(&body.node_count, sizeof body.node_count) ||
        !read_exact(&face_count, sizeof face_count)) {
      return cut_short();
    }
    if (body.node_count > kMaxNodes || std::uint64_t{face_count} * 12 > remaining()) {
      return log_error(path_, "frame log header is corrupt or cut short: soft obstacle " +
                                  body.name + " claims " + std::to_string(body.node_count) +
                                  " nodes and " + std::to_string(face_count) + " faces");
    }
    std::vector<std::uint32_t> indices(std::size_t{face_count} * 3);
    if (!read_exact(indices.data(), indices.size() * sizeof(std::uint32_t))) return cut_short();
    FrameLogHeader faces_only;
    faces_only.node_count = body.node_count;
    if (std::optional<Diagnostic> bad = faces_from_indices(path_, indices, faces_only)) return bad;
    body.faces = std::move(faces_only.faces);
  }
  return std::nullopt;
}

Result<bool> FrameLogReader::next(LoggedFrame& frame) {
  while (true) {
    if (remaining() == 0) return false;
    const std::uint64_t record_offset = offset_;
    std::uint8_t tag = 0;
    std::uint32_t payload = 0;
    // A record cut short (a run that crashed mid-write) ends the log; its size is checked against
    // what the file still holds before a byte is allocated for it.
    if (!read_exact(&tag, sizeof tag) || !read_exact(&payload, sizeof payload) ||
        remaining() < payload) {
      truncated_ = true;
      return false;
    }
    auto malformed = [&](const char* what) {
      return Result<bool>(log_error(path_, std::string("malformed ") + what + " record at byte " +
                                               std::to_string(record_offset)));
    };
    if (tag == kStatusTag && (payload == kStatusPayload || payload == kStatusPayloadV1)) {
      record_.resize(payload);
      if (!read_exact(record_.data(), payload)) {
        truncated_ = true;
        return false;
      }
      Cursor body(record_.data(), record_.size());
      pending_status_ = read_status(body, payload);
      continue;
    }
    if (tag != kFrameTag && tag != kOverlayTag) {
      // Unknown tags are skipped: a newer writer may add record kinds.
      if (!skip(payload)) {
        truncated_ = true;
        return false;
      }
      continue;
    }
    if (tag == kFrameTag && payload != frame_payload_bytes(header_)) {
      return malformed("frame");
    }
    record_.resize(payload);
    if (!read_exact(record_.data(), payload)) {
      truncated_ = true;
      return false;
    }
    Cursor body(record_.data(), record_.size());
    if (tag == kFrameTag) {
      read_frame(body, header_, frame);
      frame.overlay = overlay_;
      frame.status = pending_status_;
      pending_status_.reset();
      return true;
    }
    if (!read_overlay(body, overlay_)) return malformed("overlay");
  }
}

}  // namespace softplan::render
