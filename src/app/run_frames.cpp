#include "app/run_frames.hpp"

#include <cstdio>
#include <filesystem>
#include <limits>

#include "plan/roadmap.hpp"
#include "run/surface_strain.hpp"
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

// The soft obstacles as the simulator holds them: the scene's names, each model's faces.
std::vector<render::LoggedBody> soft_obstacle_meshes(const Scene& scene, const Simulator& sim) {
  std::vector<render::LoggedBody> bodies;
  for (std::size_t i = 0; i < sim.soft_obstacle_count(); ++i) {
    const SoftBodyModel* model = sim.soft_obstacle_model(i);
    render::LoggedBody body;
    body.name = i < scene.soft_obstacles.size() ? scene.soft_obstacles[i].name
                                                : "soft obstacle " + std::to_string(i);
    if (model != nullptr) {
      body.node_count = static_cast<std::uint32_t>(model->node_count());
      body.faces = model->faces;
    }
    bodies.push_back(std::move(body));
  }
  return bodies;
}

}  // namespace

std::vector<double> node_strain_of(const SoftBodyModel& model, std::span<const Vec3> x) {
  std::vector<Edge> edges;
  std::vector<double> strain;
  edges.reserve(model.springs.size());
  strain.reserve(model.springs.size());
  for (const Spring& s : model.springs) {
    if (s.i < 0 || s.j < 0 || static_cast<std::size_t>(s.i) >= x.size() ||
        static_cast<std::size_t>(s.j) >= x.size()) {
      continue;
    }
    edges.push_back({s.i, s.j});
    strain.push_back((norm(x[s.i] - x[s.j]) - s.rest_length) / s.rest_length);
  }
  return render::node_strain_from_springs(edges, strain, x.size());
}

std::vector<double> volumetric_node_strain(const SoftBodyModel& model, std::span<const Vec3> x,
                                           double& max_strain) {
  const run::SurfaceStrain strain = run::surface_strain(model, x);
  max_strain = strain.element.empty() ? std::numeric_limits<double>::quiet_NaN()
                                      : strain.reading.max_principal_strain;
  return render::node_strain_from_faces(model.faces, strain.face, model.node_count());
}

Result<std::unique_ptr<RunFrames>> RunFrames::create(const run::RunContext& context,
                                                     const std::string& out_dir,
                                                     const FrameOptions& options) {
  return create(context.scene(), context.model(), context.simulator(), out_dir, options);
}

Result<std::unique_ptr<RunFrames>> RunFrames::create(const Scene& scene, const SoftBodyModel& model,
                                                     const Simulator& sim,
                                                     const std::string& out_dir,
                                                     const FrameOptions& options) {
  using Out = Result<std::unique_ptr<RunFrames>>;
  Scene framed = scene;
  if (options.width > 0) framed.render.width = options.width;
  if (options.height > 0) framed.render.height = options.height;
  if (options.fps > 0.0) framed.render.fps = options.fps;
  std::unique_ptr<RunFrames> frames(new RunFrames());
  render::RecordingOptions recording_options;
  recording_options.render.draw_overlay = options.roadmap;
  recording_options.render.translucent_obstacles = options.translucent;
  recording_options.gl = options.gl;
  recording_options.annotate = options.hud;
  recording_options.soft_obstacles = soft_obstacle_meshes(scene, sim);
  Result<std::unique_ptr<render::RunRecording>> recording = render::RunRecording::start(
      framed, model.faces, model.node_count(), out_dir, /*pngs=*/true, recording_options);
  if (!recording) return Out::failure(recording.diagnostics());
  frames->recording_ = std::move(recording).value();
  frames->out_dir_ = out_dir;
  frames->fps_ = framed.render.fps;
  frames->video_ = options.video;
  frames->wait_for_plan_ = scene.task.has_value();
  frames->sim_ = &sim;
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
  const Simulator& sim = *record.sim;
  const std::span<const Vec3> x = sim.positions();
  render::FrameStatus status;
  status.volume_ratio = record.volume_ratio;
  status.max_strain = record.max_spring_strain;
  std::vector<double> node_strain;
  if (sim.model().volumetric()) {
    node_strain = volumetric_node_strain(sim.model(), x, status.max_strain);
  } else {
    // Strain (L − L0)/L0 per spring, the measure the material monitor judges.
    const std::vector<Spring>& springs = sim.model().springs;
    for (std::size_t k = 0; k < springs.size(); ++k) {
      spring_strain_[k] = (norm(x[springs[k].i] - x[springs[k].j]) - springs[k].rest_length) /
                          springs[k].rest_length;
    }
    node_strain =
        render::node_strain_from_springs(springs_, spring_strain_, sim.model().node_count());
  }
  taken_ = true;
  if (record.sim != nullptr) status.world_time = record.sim->time();
  if (record.plan.roadmap != nullptr) {  // a planning run, once it has planned
    status.replans = record.replans;
    status.segment_from = record.segment_from;
    status.segment_to = record.segment_to;
    status.returning = record.returning;
  }
  // Each soft obstacle's strain from its own springs, on the same colour map.
  std::vector<std::vector<double>> obstacle_strain(sim.soft_obstacle_count());
  std::vector<render::BodyState> obstacles;
  for (std::size_t i = 0; i < sim.soft_obstacle_count(); ++i) {
    const std::span<const Vec3> xi = sim.soft_obstacle_positions(i);
    if (const SoftBodyModel* model = sim.soft_obstacle_model(i); model != nullptr)
      obstacle_strain[i] = node_strain_of(*model, xi);
    obstacles.push_back({xi, obstacle_strain[i]});
  }
  failed_ =
      !recording_->recorder().record(record.time, x, node_strain, overlay, &status, obstacles);
}

Result<std::string> RunFrames::finish() {
  if (!taken_ && !failed_ && sim_ != nullptr) {
    // A planning run that ended before its first plan (no route, bad start): one frame of the
    // body as it is, so that the run still has a picture.
    run::StepRecord record;
    record.sim = sim_;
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
