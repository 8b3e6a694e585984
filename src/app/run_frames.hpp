#pragma once
// `softplan run --frames`: renders the running simulation on the fly at the scene's frame rate of
// simulated time into DIR/frames/frame_00000.png …, and writes the frame log DIR/frames.bin that
// `softplan render` replays. Rendering happens on the simulation thread (the GL context is bound
// there); PNG encoding and file writing run on the recorder's worker thread (RunRecording).

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "softplan/base/result.hpp"
#include "softplan/render/frame_recorder.hpp"
#include "softplan/run/run_context.hpp"
#include "softplan/run/run_observer.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan::app {

// The video `run --frames --video` writes beside frames/.
inline constexpr const char* kRunVideoName = "run.mp4";

struct FrameOptions {
  int width = 0;         // pixels; 0 = scene.render.width
  int height = 0;        // pixels; 0 = scene.render.height
  double fps = 0.0;      // frames per simulated second; 0 = scene.render.fps
  bool video = false;    // also DIR/run.mp4 when ffmpeg is on PATH
  bool roadmap = false;  // draw the roadmap overlay in the PNGs (the frame log always keeps it)
  render::GlBackend gl = render::GlBackend::kAuto;  // --gl
  bool hud = true;           // the strain colour bar and heads-up line (--no-hud)
  bool translucent = false;  // obstacles at 35 % opacity over the body (--translucent)
};

// A body's node strain (render::node_strain_from_springs) from its springs at positions x (#V of
// the model): what the frames colour a soft obstacle by.
std::vector<double> node_strain_of(const SoftBodyModel& model, std::span<const Vec3> x);

// A volumetric body's node strain at positions x: each element's max principal strain on the
// boundary faces it bounds (run::surface_strain), each node the largest of its faces'
// (render::node_strain_from_faces). `max_strain` becomes the largest element strain (what the
// heads-up line and the colour bar's marker show; NaN when x does not match the model).
std::vector<double> volumetric_node_strain(const SoftBodyModel& model, std::span<const Vec3> x,
                                           double& max_strain);

// An observer of the run: a frame is due when the run clock (StepRecord::time, which a snapshot
// restore does not rewind) reaches the next multiple of 1/fps, so a run of T simulated seconds
// has floor(T·fps) + 1 frames whatever the planner did. In a planning run the first frame waits for
// the first plan (a step later), so that every frame shows the roadmap; a run that never plans
// gets its one frame at finish().
class RunFrames final : public run::RunObserver {
 public:
  // Makes the GL context, renderer and recorder for the run's body (the context's model). Errors:
  // no GL context, a shader failure, the output folder cannot be made.
  static Result<std::unique_ptr<RunFrames>> create(const run::RunContext& context,
                                                   const std::string& out_dir,
                                                   const FrameOptions& options);
  // The same for a body `model` stepped by `sim` in `scene` (its soft obstacles from `sim`), both
  // outliving the frames: what the run's context hands the first.
  static Result<std::unique_ptr<RunFrames>> create(const Scene& scene, const SoftBodyModel& model,
                                                   const Simulator& sim, const std::string& out_dir,
                                                   const FrameOptions& options);

  // Takes a frame when its time has come; planning records carry the roadmap overlay.
  void on_step(const run::StepRecord& record) override;

  // Waits for the worker and, with --video, encodes the MP4. Returns a one-line summary, or the
  // error (the run itself has already been reported).
  Result<std::string> finish();

 private:
  RunFrames() = default;
  void record_frame(const run::StepRecord& record, const render::RoadmapOverlay* overlay);

  std::string out_dir_;
  double fps_ = 0.0;
  bool video_ = false;
  std::unique_ptr<render::RunRecording> recording_;
  std::vector<Edge> springs_;
  std::vector<double> spring_strain_;
  bool failed_ = false;
  bool wait_for_plan_ = false;      // a planning run: frames start with the first roadmap
  bool taken_ = false;              // a frame has been recorded
  const Simulator* sim_ = nullptr;  // the run's, for the one frame of a run that never planned
};

}  // namespace softplan::app
