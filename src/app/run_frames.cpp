#include "app/run_frames.hpp"

#include <cstdio>
#include <filesystem>

#include "softplan/render/colormap.hpp"
#include "softplan/render/video.hpp"

namespace softplan::app {

Result<std::unique_ptr<RunFrames>> RunFrames::create(const Scene& scene, const std::string& out_dir,
                                                     const FrameOptions& options) {
  std::unique_ptr<RunFrames> frames(new RunFrames());
  frames->scene_ = scene;
  frames->out_dir_ = out_dir;
  frames->options_ = options;
  const int width = options.width > 0 ? options.width : scene.render.width;
  const int height = options.height > 0 ? options.height : scene.render.height;
  Result<std::unique_ptr<render::GlContext>> gl = render::create_offscreen_context(width, height);
  if (!gl) return Result<std::unique_ptr<RunFrames>>::failure(gl.diagnostics());
  frames->gl_ = std::move(gl).value();
  Result<render::Renderer> renderer = render::Renderer::create(*frames->gl_, scene, {});
  if (!renderer) return Result<std::unique_ptr<RunFrames>>::failure(renderer.diagnostics());
  frames->renderer_.emplace(std::move(renderer).value());
  return frames;
}

void RunFrames::on_step(const Simulator& sim) {
  if (!error_.empty()) return;
  const SoftBodyModel& model = sim.model();
  if (!recorder_) {
    render::RecorderOptions options;
    options.output_dir = out_dir_;
    options.fps = options_.fps;
    Result<std::unique_ptr<render::FrameRecorder>> recorder = render::FrameRecorder::create(
        scene_, model.faces, model.node_count(), &*renderer_, options);
    if (!recorder) {
      error_ = recorder.diagnostics().front().to_string();
      return;
    }
    recorder_ = std::move(recorder).value();
    springs_.reserve(model.springs.size());
    for (const Spring& s : model.springs) springs_.push_back({s.i, s.j});
    spring_strain_.resize(model.springs.size());
  }
  if (!recorder_->wants(sim.time())) return;
  // Strain (L − L0)/L0 per spring, the same measure the material monitor judges.
  const std::span<const Vec3> x = sim.positions();
  for (std::size_t k = 0; k < model.springs.size(); ++k) {
    const Spring& s = model.springs[k];
    spring_strain_[k] = (norm(x[s.i] - x[s.j]) - s.rest_length) / s.rest_length;
  }
  const std::vector<double> node_strain =
      render::node_strain_from_springs(springs_, spring_strain_, model.node_count());
  if (!recorder_->record(sim.time(), x, node_strain)) error_ = "the frame writer failed";
}

Result<std::string> RunFrames::finish() {
  if (!recorder_) {
    return make_error({out_dir_, 0, 0}, "", error_.empty() ? "no frame was taken" : error_);
  }
  Result<render::RecordingSummary> summary = recorder_->finish();
  if (!summary) return Result<std::string>::failure(summary.diagnostics());
  if (!error_.empty()) return make_error({out_dir_, 0, 0}, "", error_);
  std::string line = std::to_string(summary->png_files) + " frames in " + summary->png_dir +
                     ", frame log " + summary->log_path;
  if (options_.video) {
    const double fps = options_.fps > 0 ? options_.fps : scene_.render.fps;
    Result<std::string> mp4 = render::encode_video(
        summary->png_dir, fps, (std::filesystem::path(out_dir_) / "run.mp4").string());
    if (!mp4) return Result<std::string>::failure(mp4.diagnostics());
    line += ", video " + mp4.value();
  }
  return line;
}

}  // namespace softplan::app
