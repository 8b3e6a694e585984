#include "app/run_frames.hpp"

#include <cstdio>
#include <filesystem>
#include <limits>

#include "plan/roadmap.hpp"
#include "sim/soft_body_model.hpp"
#include "softplan/render/colormap.hpp"
#include "softplan/render/video.hpp"

namespace softplan::app {
namespace {

// The original report's picture of the planner: milestones and links, the planned path, the
// segment's target milestone, and the edges removed after a broken constraint.
render::RoadmapOverlay roadmap_overlay(const run::StepRecord& record) {
  render::RoadmapOverlay overlay;
  const run::PlanView& plan = record.plan;
  if (plan.roadmap == nullptr) return overlay;
  overlay.milestones = plan.roadmap->milestones();
  for (const RoadmapEdge& e : plan.roadmap->edges()) overlay.links.push_back({e.a, e.b});
  if (plan.removed_edges != nullptr) {
    for (const run::RemovedEdge& e : *plan.removed_edges)
      overlay.removed_links.push_back({e.a, e.b});
  }
  if (plan.path != nullptr) {
    for (const MilestoneId id : *plan.path) overlay.path.push_back(plan.roadmap->milestone(id));
  }
  if (record.segment_to >= 0) overlay.active = plan.roadmap->milestone(record.segment_to);
  return overlay;
}

}  // namespace

Result<std::unique_ptr<RunFrames>> RunFrames::create(const run::RunContext& context,
                                                     const std::string& out_dir,
                                                     const FrameOptions& options) {
  using Out = Result<std::unique_ptr<RunFrames>>;
  Scene framed = context.scene();
  if (options.width > 0) framed.render.width = options.width;
  if (options.height > 0) framed.render.height = options.height;
  if (options.fps > 0.0) framed.render.fps = options.fps;
  const SoftBodyModel& model = context.model();
  std::unique_ptr<RunFrames> frames(new RunFrames());
  render::RecordingOptions recording_options;
  recording_options.render.draw_overlay = options.roadmap;
  recording_options.render.translucent_obstacles = options.translucent;
  recording_options.gl = options.gl;
  recording_options.annotate = options.hud;
  Result<std::unique_ptr<render::RunRecording>> recording = render::RunRecording::start(
      framed, model.faces, model.node_count(), out_dir, /*pngs=*/true, recording_options);
  if (!recording) return Out::failure(recording.diagnostics());
  frames->recording_ = std::move(recording).value();
  frames->out_dir_ = out_dir;
  frames->fps_ = framed.render.fps;
  frames->video_ = options.video;
  frames->wait_for_plan_ = context.scene().task.has_value();
  frames->context_ = &context;
  for (const Spring& s : model.springs) frames->springs_.push_back({s.i, s.j});
  frames->spring_strain_.resize(model.springs.size());
  return frames;
}

void RunFrames::on_step(const run::StepRecord& record) {
  if (failed_ || !recording_->recorder().wants(record.time)) return;
  if (record.plan.roadmap == nullptr) {
    if (wait_for_plan_) return;     // the first frame shows the first plan
    record_frame(record, nullptr);  // a free run
    return;
  }
  const render::RoadmapOverlay overlay = roadmap_overlay(record);
  record_frame(record, &overlay);
}

void RunFrames::record_frame(const run::StepRecord& record, const render::RoadmapOverlay* overlay) {
  // Strain (L − L0)/L0 per spring, the measure the material monitor judges.
  const Simulator& sim = *record.sim;
  const std::span<const Vec3> x = sim.positions();
  const std::vector<Spring>& springs = sim.model().springs;
  for (std::size_t k = 0; k < springs.size(); ++k) {
    spring_strain_[k] =
        (norm(x[springs[k].i] - x[springs[k].j]) - springs[k].rest_length) / springs[k].rest_length;
  }
  const std::vector<double> node_strain =
      render::node_strain_from_springs(springs_, spring_strain_, sim.model().node_count());
  taken_ = true;
  render::FrameStatus status;
  status.volume_ratio = record.volume_ratio;
  status.max_strain = record.max_spring_strain;
  if (record.sim != nullptr) status.world_time = record.sim->time();
  if (record.plan.roadmap != nullptr) {  // a planning run, once it has planned
    status.replans = record.replans;
    status.segment_from = record.segment_from;
    status.segment_to = record.segment_to;
    status.returning = record.returning;
  }
  failed_ = !recording_->recorder().record(record.time, x, node_strain, overlay, &status);
}

Result<std::string> RunFrames::finish() {
  if (!taken_ && !failed_ && context_ != nullptr) {
    // A planning run that ended before its first plan (no route, bad start): one frame of the
    // body as it is, so that the run still has a picture.
    run::StepRecord record;
    record.sim = &context_->simulator();
    record.volume_ratio = std::numeric_limits<double>::quiet_NaN();
    record.max_spring_strain = std::numeric_limits<double>::quiet_NaN();
    record_frame(record, nullptr);
  }
  Result<render::RecordingSummary> summary = recording_->finish();
  if (!summary) return Result<std::string>::failure(summary.diagnostics());
  std::string line = std::to_string(summary->png_files) + " frames in " + summary->png_dir +
                     ", frame log " + summary->log_path;
  if (!summary->note.empty()) std::fprintf(stderr, "softplan: notice: %s\n", summary->note.c_str());
  if (video_) {
    Result<std::string> mp4 = render::encode_video(
        summary->png_dir, fps_, (std::filesystem::path(out_dir_) / kRunVideoName).string());
    if (!mp4) return Result<std::string>::failure(mp4.diagnostics());
    line += ", video " + mp4.value();
  }
  return line;
}

}  // namespace softplan::app
