#pragma once
// The frame log: what a run writes so that `softplan render RUN_DIR` can draw its frames again —
// with another camera, size or overlay — without simulating again. One file, RUN_DIR/frames.bin:
//
//   header   "SPFRAMES" (8 bytes), u32 version (= 3), u32 n + n bytes: the scene file's path,
//            f64 fps, f64 strain limit, u32 #V, u32 #F, #F × 3 u32 faces (the robot's), then
//            u32 K soft obstacles (scene order), each: u32 n + n bytes name, u32 #V_k, u32 #F_k,
//            #F_k × 3 u32 faces (indices into that obstacle's nodes), then u8 strain measure
//            (StrainMeasure: 0 spring strain, 1 a volumetric body's max principal strain)
//   records  u8 tag, u32 payload bytes, payload — so a reader can skip tags it does not know:
//     'F' frame:   f64 time (s), #V × 3 f32 positions (m), #V f32 node strain, then for each soft
//                  obstacle k: #V_k × 3 f32 positions, #V_k f32 node strain (its own springs')
//     'O' overlay: u32 M, M × 3 f32 milestones; u32 L, L × 2 u32 links; u32 R, R × 2 u32 removed
//                  links; u32 P, P × 3 f32 path; u8 has_active, 3 f32 active. It applies to every
//                  later frame until the next 'O' (written only when the overlay changes).
//     'S' status:  f64 V/V0, f64 max strain, i32 replans, i32 segment from, i32 segment to,
//                  u8 returning, f64 world time (the simulator's clock, where moving obstacles
//                  are; absent in logs written before it: 8 bytes shorter) — what the heads-up
//                  line shows (annotation.hpp) for the next frame only. Logs written before it
//                  existed have none: their frames' status is unknown, and older readers skip it.
//
// Version 1 is version 2 without the K list and the obstacles' part of each frame: what a world
// without soft obstacles is still written as (byte for byte as before them), and read as K = 0.
// Version 2 is version 3 without the strain measure byte: what a pressure body (spring strain) is
// still written as, and read as kSpring. A volumetric body's node strain is its boundary faces'
// element strain mapped to their corners (node_strain_from_faces), so frames keep one value per
// node in every version.
// All little-endian. Positions are stored as float32:
// 0.1 µm resolution at 1 m, far below a pixel, for 16 bytes per node per frame (a 642-node body at
// 30 frames/s: 0.3 MB per simulated second). A log cut short by a crash reads up to its last
// complete record.

#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "softplan/base/result.hpp"
#include "softplan/geometry/tri_mesh.hpp"
#include "softplan/render/annotation.hpp"
#include "softplan/render/renderer.hpp"

namespace softplan::render {

inline constexpr const char* kFrameLogFileName = "frames.bin";

// The constant part of one soft obstacle: its name (the scene's) and its mesh.
struct LoggedBody {
  std::string name;
  std::uint32_t node_count = 0;
  std::vector<Face> faces;  // #F_k by 3, indices into the obstacle's own nodes

  friend bool operator==(const LoggedBody&, const LoggedBody&) = default;
};

struct FrameLogHeader {
  std::string scene_path;     // as given to the run (made absolute by the writer)
  double fps = 30.0;          // frames per simulated second
  double strain_limit = 0.5;  // max_spring_strain, or max_principal_strain (strain_limit_of)
  std::uint32_t node_count = 0;
  std::vector<Face> faces;                                // #F by 3, the body's (the robot)
  std::vector<LoggedBody> soft_obstacles;                 // scene order; empty in a version-1 log
  StrainMeasure strain_measure = StrainMeasure::kSpring;  // what node strain measures
  std::uint32_t version = 0;  // as read (the writer writes the oldest that holds the header)
};

// One soft obstacle at one frame.
struct LoggedBodyState {
  std::vector<Vec3> positions;      // #V_k
  std::vector<double> node_strain;  // #V_k
};

struct LoggedFrame {
  double time = 0.0;                              // simulated s
  std::vector<Vec3> positions;                    // #V
  std::vector<double> node_strain;                // #V
  std::vector<LoggedBodyState> soft_obstacles;    // one per header.soft_obstacles
  std::shared_ptr<const RoadmapOverlay> overlay;  // the latest overlay, or null
  std::optional<FrameStatus> status;              // the 'S' record just before it, if any
};

class FrameLogWriter {
 public:
  // Creates (truncates) `path` and writes the header. Error located at the path.
  static Result<FrameLogWriter> create(const std::string& path, FrameLogHeader header);

  FrameLogWriter(FrameLogWriter&& other) noexcept;
  FrameLogWriter& operator=(FrameLogWriter&& other) noexcept;
  FrameLogWriter(const FrameLogWriter&) = delete;
  FrameLogWriter& operator=(const FrameLogWriter&) = delete;
  ~FrameLogWriter();

  // Writes an 'O' record when `overlay` differs from the last one written (null = no overlay;
  // written as an empty overlay if one was active before).
  void write_overlay(const RoadmapOverlay* overlay);
  // An 'S' record for the frame written next.
  void write_status(const FrameStatus& status);
  // positions: #V (= header.node_count); node_strain: #V, or empty for all zero; soft_obstacles:
  // one per header.soft_obstacles, each with its #V_k positions and #V_k strains (or none). A
  // wrong size is an error (the log stays readable up to the previous frame).
  bool write_frame(double time, std::span<const Vec3> positions,
                   std::span<const double> node_strain,
                   std::span<const BodyState> soft_obstacles = {});
  // Flushes and closes; the first write error if any happened.
  Result<std::size_t> close();

  [[nodiscard]] const FrameLogHeader& header() const { return header_; }

 private:
  FrameLogWriter(std::FILE* file, std::string path, FrameLogHeader header);
  void put(const void* data, std::size_t bytes);
  void fail(std::string message);
  bool check_frame_sizes(double time, std::span<const Vec3> positions,
                         std::span<const double> node_strain,
                         std::span<const BodyState> soft_obstacles);

  std::FILE* file_ = nullptr;
  std::string path_;
  FrameLogHeader header_;
  std::vector<std::uint8_t> buffer_;
  RoadmapOverlay last_overlay_;
  bool overlay_written_ = false;
  std::size_t bytes_ = 0;
  std::string error_;
};

class FrameLogReader {
 public:
  // Checks the file first (check_input_file, InputKind::kFrameLog: a FIFO, a device, a folder or
  // a file over SOFTPLAN_MAX_FRAME_LOG_BYTES is an error naming it, never a read that blocks or
  // never ends), then reads the header: errors for a missing file, a wrong magic or version, a
  // header that is cut short, whose counts claim more bytes than the file holds, or whose faces
  // index past #V. The records are read one at a time by next(), so memory stays at one record.
  static Result<FrameLogReader> open(const std::string& path);

  [[nodiscard]] const FrameLogHeader& header() const { return header_; }
  // The next frame into `frame` (its vectors reused); false at the end of the log (or at a record
  // cut short, with truncated() set). Errors only for a malformed record. A record's size is
  // checked against the bytes left in the file before anything is allocated for it.
  Result<bool> next(LoggedFrame& frame);
  [[nodiscard]] bool truncated() const { return truncated_; }

  FrameLogReader(FrameLogReader&&) noexcept = default;
  FrameLogReader& operator=(FrameLogReader&&) noexcept = default;

 private:
  struct FileCloser {
    void operator()(std::FILE* file) const;
  };
  FrameLogReader() = default;
  // Reads exactly `bytes` at the current offset; false when the file ends first.
  bool read_exact(void* data, std::size_t bytes);
  bool skip(std::size_t bytes);
  // Version 2's list of soft obstacles, after the robot's faces; an error when corrupt.
  std::optional<Diagnostic> read_soft_obstacles();
  [[nodiscard]] std::uint64_t remaining() const { return file_size_ - offset_; }

  std::string path_;
  std::unique_ptr<std::FILE, FileCloser> file_;
  std::uint64_t file_size_ = 0;  // as the log was opened; a record past it is cut short
  std::uint64_t offset_ = 0;
  std::optional<FrameStatus> pending_status_;  // read, for the next frame
  std::vector<std::uint8_t> record_;           // the current record's payload, reused
  FrameLogHeader header_;
  std::shared_ptr<const RoadmapOverlay> overlay_;
  bool truncated_ = false;
};

}  // namespace softplan::render
