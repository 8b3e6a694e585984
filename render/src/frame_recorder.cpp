#include "softplan/render/frame_recorder.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "base/output_file.hpp"

namespace softplan::render {
namespace {

Diagnostic recorder_error(const std::string& where, std::string message) {
  return make_error(SourceLocation{where, 0, 0}, "", std::move(message));
}

// Frame times are k / fps; simulated time is a sum of steps and lands a rounding error short of
// them, so "reached" allows one part in 10⁶ of a frame.
constexpr double kFrameTolerance = 1e-6;

}  // namespace

std::string frame_file_name(std::size_t index) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%05zu.png", index);
  return name;
}

Result<std::unique_ptr<FrameRecorder>> FrameRecorder::create(const Scene& scene,
                                                             std::span<const Face> faces,
                                                             std::size_t node_count,
                                                             Renderer* renderer,
                                                             RecorderOptions options) {
  const double fps = options.fps > 0.0 ? options.fps : scene.render.fps;
  if (!(fps > 0.0) || !std::isfinite(fps)) {
    return recorder_error(scene.source_path,
                          "render.fps must be positive, got " + std::to_string(fps));
  }
  std::unique_ptr<FrameRecorder> rec(new FrameRecorder());
  rec->renderer_ = options.write_png ? renderer : nullptr;
  rec->fps_ = fps;
  rec->node_count_ = node_count;
  rec->faces_.assign(faces.begin(), faces.end());
  rec->soft_obstacles_ = options.soft_obstacles;
  std::error_code ec;
  const std::filesystem::path dir(options.output_dir.empty() ? "." : options.output_dir);
  std::filesystem::create_directories(dir, ec);
  if (ec) return recorder_error(dir.string(), "cannot create the output folder: " + ec.message());
  if (rec->renderer_ != nullptr) {
    const std::filesystem::path png_dir = dir / options.png_subdir;
    std::filesystem::create_directories(png_dir, ec);
    if (ec) {
      return recorder_error(png_dir.string(), "cannot create the frames folder: " + ec.message());
    }
    rec->png_dir_ = png_dir.string();
    rec->summary_.png_dir = rec->png_dir_;
    if (options.annotate) {
      rec->annotator_ =
          std::make_unique<FrameAnnotator>(strain_limit_of(scene), rec->renderer_->height(),
                                           options.font_path, strain_measure_of(scene));
      rec->summary_.note = rec->annotator_->note();
    }
  }
  if (options.write_log) {
    FrameLogHeader header;
    header.scene_path = scene.source_path;
    header.fps = fps;
    header.strain_limit = strain_limit_of(scene);
    header.strain_measure = strain_measure_of(scene);
    header.node_count = static_cast<std::uint32_t>(node_count);
    header.faces.assign(faces.begin(), faces.end());
    header.soft_obstacles = options.soft_obstacles;
    const std::string log_path = (dir / kFrameLogFileName).string();
    Result<FrameLogWriter> writer = FrameLogWriter::create(log_path, std::move(header));
    if (!writer.ok()) return Result<std::unique_ptr<FrameRecorder>>::failure(writer.diagnostics());
    rec->log_.emplace(std::move(writer.value()));
    rec->summary_.log_path = log_path;
  }
  rec->options_ = std::move(options);
  if (rec->options_.queue_capacity == 0) rec->options_.queue_capacity = 1;
  rec->worker_ = std::thread([r = rec.get()] { r->worker_loop(); });
  return rec;
}

FrameRecorder::~FrameRecorder() { (void)finish(); }

bool FrameRecorder::wants(double time) const {
  return time * fps_ + kFrameTolerance >= static_cast<double>(next_index_);
}

bool FrameRecorder::record(double time, std::span<const Vec3> positions,
                           std::span<const double> node_strain, const RoadmapOverlay* overlay,
                           const FrameStatus* status, std::span<const BodyState> soft_obstacles) {
  if (!wants(time)) {
    std::lock_guard lock(mutex_);
    return error_.empty();
  }
  return record_now(time, positions, node_strain, overlay, status, soft_obstacles);
}

bool FrameRecorder::record_now(double time, std::span<const Vec3> positions,
                               std::span<const double> node_strain, const RoadmapOverlay* overlay,
                               const FrameStatus* status,
                               std::span<const BodyState> soft_obstacles) {
  if (finished_) return false;
  Job job;
  job.index = next_index_;
  job.status_given = status != nullptr;
  if (status != nullptr) job.status = *status;
  if (!std::isfinite(job.status.max_strain) && !node_strain.empty())
    job.status.max_strain = *std::max_element(node_strain.begin(), node_strain.end());
  // The next frame is the first k / fps after this time (one frame per call, even after a long
  // step).
  const double frames_passed =
      std::isfinite(time) ? std::floor(time * fps_ + kFrameTolerance) : 0.0;
  next_index_ =
      std::max(next_index_ + 1, static_cast<std::size_t>(std::clamp(frames_passed, 0.0, 1e15)) + 1);
  job.time = time;
  if (log_) {
    job.positions.assign(positions.begin(), positions.end());
    job.node_strain.assign(node_strain.begin(), node_strain.end());
    job.soft_obstacles.resize(soft_obstacles.size());
    for (std::size_t k = 0; k < soft_obstacles.size(); ++k) {
      job.soft_obstacles[k].positions.assign(soft_obstacles[k].positions.begin(),
                                             soft_obstacles[k].positions.end());
      job.soft_obstacles[k].node_strain.assign(soft_obstacles[k].node_strain.begin(),
                                               soft_obstacles[k].node_strain.end());
    }
    // The overlay is copied only when it changed (the log writes it only then).
    const bool changed = overlay == nullptr
                             ? last_overlay_ != nullptr
                             : (last_overlay_ == nullptr || !(*last_overlay_ == *overlay));
    if (changed) {
      last_overlay_ =
          overlay != nullptr ? std::make_shared<const RoadmapOverlay>(*overlay) : nullptr;
    }
    job.overlay = last_overlay_;
  }
  {
    std::unique_lock lock(mutex_);
    if (!free_images_.empty()) {
      job.image = std::move(free_images_.back());
      free_images_.pop_back();
    }
  }
  if (renderer_ != nullptr) {
    renderer_->set_time(job.status.world_time >= 0.0 ? job.status.world_time : time);
    set_renderer_soft_obstacles(soft_obstacles);
    renderer_->render_into(BodyView{positions, faces_, node_strain}, overlay, job.image);
  }
  std::unique_lock lock(mutex_);
  queue_changed_.wait(lock, [this] { return queue_.size() < options_.queue_capacity; });
  queue_.push_back(std::move(job));
  queue_changed_.notify_all();
  return error_.empty();
}

void FrameRecorder::set_renderer_soft_obstacles(std::span<const BodyState> states) {
  if (soft_obstacles_.empty() && states.empty()) return;  // a world without them: no uploads
  soft_views_.clear();
  for (std::size_t k = 0; k < states.size() && k < soft_obstacles_.size(); ++k) {
    soft_views_.push_back(
        BodyView{states[k].positions, soft_obstacles_[k].faces, states[k].node_strain});
  }
  renderer_->set_soft_obstacles(soft_views_);
}

void FrameRecorder::worker_loop() {
  while (true) {
    Job job;
    {
      std::unique_lock lock(mutex_);
      queue_changed_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stopping, and everything is written
      job = std::move(queue_.front());
      queue_.pop_front();
      queue_changed_.notify_all();
    }
    run_job(job);
    if (!job.image.rgba.empty()) {
      std::lock_guard lock(mutex_);
      if (free_images_.size() < 2) free_images_.push_back(std::move(job.image));
    }
  }
}

void FrameRecorder::run_job(Job& job) {
  std::string failure;
  if (log_) {
    log_->write_overlay(job.overlay.get());
    if (job.status_given) log_->write_status(job.status);
    std::vector<BodyState> states;
    states.reserve(job.soft_obstacles.size());
    for (const LoggedBodyState& b : job.soft_obstacles)
      states.push_back({b.positions, b.node_strain});
    if (!log_->write_frame(job.time, job.positions, job.node_strain, states)) {
      failure = "the frame log could not be written";
    }
  }
  std::size_t png_bytes = 0;
  bool png_written = false;
  if (renderer_ != nullptr && failure.empty()) {
    const std::string name = frame_file_name(job.index);
    const std::string path = (std::filesystem::path(png_dir_) / name).string();
    if (annotator_) annotator_->annotate(job.image, job.time, job.status);
    // Listed in the folder's manifest before it is written: the PNG is softplan's to replace or
    // move aside later, even if the run is killed now (softplan/base/output_file.hpp).
    std::string listed_error;
    Result<std::size_t> written =
        record_output(png_dir_, name, listed_error)
            ? write_png(path, job.image)
            : Result<std::size_t>(make_error(SourceLocation{png_dir_, 0, 0}, "", listed_error));
    if (written.ok()) {
      png_bytes = written.value();
      png_written = true;
    } else {
      failure = written.diagnostics().front().to_string();
    }
  }
  std::lock_guard lock(mutex_);
  ++summary_.frames;
  if (png_written) {
    ++summary_.png_files;
    summary_.png_bytes += png_bytes;
  }
  if (!failure.empty() && error_.empty()) error_ = failure;
}

Result<RecordingSummary> FrameRecorder::finish() {
  if (!finished_) {
    finished_ = true;
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    queue_changed_.notify_all();
    if (worker_.joinable()) worker_.join();
    if (log_) {
      Result<std::size_t> closed = log_->close();
      if (closed.ok()) {
        summary_.log_bytes = closed.value();
      } else if (error_.empty()) {
        error_ = closed.diagnostics().front().to_string();
      }
    }
  }
  if (!error_.empty()) {
    return recorder_error(options_.output_dir, "recording frames failed: " + error_);
  }
  return summary_;
}

Result<std::unique_ptr<RunRecording>> RunRecording::start(const Scene& scene,
                                                          std::span<const Face> faces,
                                                          std::size_t node_count,
                                                          const std::string& run_dir, bool pngs,
                                                          const RecordingOptions& options) {
  using Out = Result<std::unique_ptr<RunRecording>>;
  std::unique_ptr<RunRecording> rec(new RunRecording());
  if (pngs) {
    Result<std::unique_ptr<GlContext>> gl =
        create_offscreen_context(scene.render.width, scene.render.height, options.gl);
    if (!gl.ok()) return Out::failure(gl.diagnostics());
    rec->context_ = std::move(gl.value());
    Result<Renderer> renderer = Renderer::create(*rec->context_, scene, options.render);
    if (!renderer.ok()) return Out::failure(renderer.diagnostics());
    rec->renderer_.emplace(std::move(renderer.value()));
  }
  RecorderOptions recorder_options;
  recorder_options.output_dir = run_dir;
  recorder_options.write_png = pngs;
  recorder_options.annotate = options.annotate;
  recorder_options.soft_obstacles = options.soft_obstacles;
  Result<std::unique_ptr<FrameRecorder>> recorder = FrameRecorder::create(
      scene, faces, node_count, rec->renderer_ ? &*rec->renderer_ : nullptr, recorder_options);
  if (!recorder.ok()) return Out::failure(recorder.diagnostics());
  rec->recorder_ = std::move(recorder.value());
  return rec;
}

std::string RunRecording::gl_description() const {
  return context_ != nullptr ? context_->description() : std::string();
}

}  // namespace softplan::render
