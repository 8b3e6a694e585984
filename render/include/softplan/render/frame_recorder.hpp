#pragma once
// FrameRecorder: takes frames of a running simulation at the scene's frame rate of SIMULATED
// time, renders them on the calling (simulation) thread and hands PNG encoding and all file
// writing to one worker thread through a bounded queue.
//
// Use from the run loop:
//
//   Result<std::unique_ptr<FrameRecorder>> rec =
//       FrameRecorder::create(scene, body_faces, node_count, &renderer, options);
//   for (each step) {
//     ...advance the simulation to time t...
//     if (rec.value()->wants(t)) rec.value()->record(t, positions, node_strain, &overlay);
//   }
//   Result<RecordingSummary> done = rec.value()->finish();   // joins the worker; errors surface
//   here
//
// Frame k is taken at the first call with t ≥ k / fps (k = 0, 1, …; call it at t = 0 for the
// initial state). A step longer than a frame gives one frame, not duplicates. When the queue is
// full, record() waits for the worker (the simulation is slowed, no frame is dropped), so the
// output is the same however fast the disk is. The renderer's GL context must be current on the
// thread that calls record().
//
// Output, under options.output_dir:  frames.bin (the frame log, when write_log) and
// frames/frame_00000.png, frame_00001.png, … (when a renderer is given and write_png).

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "softplan/base/result.hpp"
#include "softplan/render/annotation.hpp"
#include "softplan/render/frame_log.hpp"
#include "softplan/render/gl_context.hpp"
#include "softplan/render/image.hpp"
#include "softplan/render/renderer.hpp"

namespace softplan::render {

struct RecorderOptions {
  std::string output_dir;             // the run folder; created if missing
  std::string png_subdir = "frames";  // PNGs go to output_dir/png_subdir
  bool write_log = true;              // output_dir/frames.bin
  bool write_png = true;              // needs a renderer
  double fps = 0.0;                   // frames per simulated second; 0 = scene.render.fps
  std::size_t queue_capacity = 8;     // frames waiting for the worker (≈ 1.2 MB each at 640×480)
  bool annotate = true;               // the colour bar and heads-up line on each PNG
  std::string font_path;              // "" = default_font_path()
  // The soft obstacles' names and faces (scene order), constant over the run; each record() then
  // passes their states in this order.
  std::vector<LoggedBody> soft_obstacles;
};

struct RecordingSummary {
  std::size_t frames = 0;     // frames recorded
  std::size_t png_files = 0;  // PNG files written
  std::size_t png_bytes = 0;
  std::size_t log_bytes = 0;
  std::string png_dir;   // where the PNGs are ("" when none were written)
  std::string log_path;  // the frame log ("" when none)
  std::string note;      // why frames lack something asked for ("" when nothing: the font)
};

// The PNG name of frame `index`: "frame_00042.png".
std::string frame_file_name(std::size_t index);

class FrameRecorder {
 public:
  // faces: the body's #F by 3 (constant over the run); node_count: #V. renderer may be null (log
  // only). Errors: the output folder or the log cannot be created, fps not positive.
  static Result<std::unique_ptr<FrameRecorder>> create(const Scene& scene,
                                                       std::span<const Face> faces,
                                                       std::size_t node_count, Renderer* renderer,
                                                       RecorderOptions options);
  FrameRecorder(const FrameRecorder&) = delete;
  FrameRecorder& operator=(const FrameRecorder&) = delete;
  ~FrameRecorder();  // finishes (joins the worker) if finish() was not called

  // True when simulated time t has reached the next frame time.
  [[nodiscard]] bool wants(double time) const;
  // Takes a frame if wants(time), else does nothing. positions: #V; node_strain: #V or empty;
  // overlay: the roadmap picture now, or null. Returns false once the worker has failed (disk
  // full, …): the run can go on, finish() reports the error.
  // status: what the heads-up line says (and the log keeps); null: only the largest node strain,
  // taken from node_strain. soft_obstacles: one state per RecorderOptions::soft_obstacles (drawn
  // and logged with the body), or empty when there are none.
  bool record(double time, std::span<const Vec3> positions, std::span<const double> node_strain,
              const RoadmapOverlay* overlay = nullptr, const FrameStatus* status = nullptr,
              std::span<const BodyState> soft_obstacles = {});
  // Takes a frame unconditionally (replaying a log, whose frames are already at the frame rate).
  bool record_now(double time, std::span<const Vec3> positions, std::span<const double> node_strain,
                  const RoadmapOverlay* overlay = nullptr, const FrameStatus* status = nullptr,
                  std::span<const BodyState> soft_obstacles = {});

  // Waits for every queued frame to be written, closes the files, stops the worker. Idempotent.
  Result<RecordingSummary> finish();

  [[nodiscard]] double fps() const { return fps_; }

 private:
  struct Job {
    std::size_t index = 0;
    double time = 0.0;
    std::vector<Vec3> positions;
    std::vector<double> node_strain;
    std::vector<LoggedBodyState> soft_obstacles;
    std::shared_ptr<const RoadmapOverlay> overlay;  // written to the log (may be null)
    FrameStatus status;
    bool status_given = false;  // logged only when the caller gave it
    Image image;                // empty: no PNG
  };

  FrameRecorder() = default;
  void worker_loop();
  void run_job(Job& job);
  // The frame's soft obstacles, with the faces given at create(), to the renderer.
  void set_renderer_soft_obstacles(std::span<const BodyState> states);

  Renderer* renderer_ = nullptr;
  RecorderOptions options_;
  double fps_ = 30.0;
  std::size_t node_count_ = 0;
  std::vector<Face> faces_;
  std::vector<LoggedBody> soft_obstacles_;  // their faces, for the renderer
  std::vector<BodyView> soft_views_;        // scratch: each frame's soft obstacles for the renderer
  std::size_t next_index_ = 0;              // the next frame's number
  std::optional<FrameLogWriter> log_;
  std::string png_dir_;
  std::shared_ptr<const RoadmapOverlay> last_overlay_;
  std::unique_ptr<FrameAnnotator> annotator_;  // used by the worker only
  std::vector<Image> free_images_;             // returned by the worker for reuse (under mutex_)

  std::mutex mutex_;
  std::condition_variable queue_changed_;
  std::deque<Job> queue_;
  bool stopping_ = false;
  bool finished_ = false;
  std::string error_;  // the worker's first error (under mutex_)
  RecordingSummary summary_;
  std::thread worker_;
};

// Everything a run needs to record its frames, owned together and torn down in the right order
// (recorder, then renderer, then GL context): the one call for `softplan run --frames`.
//
//   Result<std::unique_ptr<RunRecording>> rec =
//       RunRecording::start(scene, body_faces, node_count, run_dir, /*pngs=*/true);
//   ...  if (rec.value()->recorder().wants(t)) rec.value()->recorder().record(t, x, strain, &o);
//   Result<RecordingSummary> summary = rec.value()->finish();
//
// pngs = false writes only the frame log (no GL context is made). The context is made current on
// the calling thread, which must be the one that calls record().
struct RecordingOptions {
  RenderOptions render;                    // the picture
  GlBackend gl = GlBackend::kAuto;         // the context that draws it
  bool annotate = true;                    // RecorderOptions::annotate
  std::vector<LoggedBody> soft_obstacles;  // RecorderOptions::soft_obstacles
};

class RunRecording {
 public:
  static Result<std::unique_ptr<RunRecording>> start(const Scene& scene,
                                                     std::span<const Face> faces,
                                                     std::size_t node_count,
                                                     const std::string& run_dir, bool pngs,
                                                     const RecordingOptions& options = {});
  FrameRecorder& recorder() { return *recorder_; }
  Result<RecordingSummary> finish() { return recorder_->finish(); }
  // "OSMesa: llvmpipe …", or "" when recording without PNGs.
  [[nodiscard]] std::string gl_description() const;

 private:
  RunRecording() = default;
  std::unique_ptr<GlContext> context_;
  std::optional<Renderer> renderer_;
  std::unique_ptr<FrameRecorder> recorder_;
};

}  // namespace softplan::render
