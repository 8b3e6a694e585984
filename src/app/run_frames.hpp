#pragma once
// `softplan run --frames`: renders the running simulation on the fly at the scene's frame rate of
// simulated time into DIR/frames/frame_00000.png …, and writes the frame log DIR/frames.bin that
// `softplan render` replays. Rendering happens on the simulation thread (the GL context is bound
// there); PNG encoding and file writing run on the recorder's worker thread (RunRecording).

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "softplan/base/result.hpp"
#include "softplan/render/frame_recorder.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan::app {

struct FrameOptions {
  int width = 0;         // pixels; 0 = scene.render.width
  int height = 0;        // pixels; 0 = scene.render.height
  double fps = 0.0;      // frames per simulated second; 0 = scene.render.fps
  bool video = false;    // also DIR/run.mp4 when ffmpeg is on PATH
  bool roadmap = false;  // draw the roadmap overlay in the PNGs (the frame log always keeps it)
};

class RunFrames {
 public:
  // Makes the GL context, renderer and recorder for the scene's body. Errors: the body cannot be
  // built, no GL context, a shader failure, the output folder cannot be made.
  static Result<std::unique_ptr<RunFrames>> create(const Scene& scene, const std::string& out_dir,
                                                   const FrameOptions& options);

  // Call after the initial state and after every step; takes a frame when its time has come.
  // `overlay` (may be null) is the roadmap picture at this step.
  void on_step(const Simulator& sim, const render::RoadmapOverlay* overlay = nullptr);
  // Same, building the overlay only when a frame is due.
  void on_step(const Simulator& sim, const std::function<render::RoadmapOverlay()>& overlay);

  // Waits for the worker and, with --video, encodes the MP4. Returns a one-line summary, or the
  // error (the run itself has already been reported).
  Result<std::string> finish();

 private:
  RunFrames() = default;

  std::string out_dir_;
  double fps_ = 0.0;
  bool video_ = false;
  std::unique_ptr<render::RunRecording> recording_;
  std::vector<Edge> springs_;
  std::vector<double> spring_strain_;
  bool failed_ = false;
};

}  // namespace softplan::app
