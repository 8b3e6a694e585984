#pragma once
// `softplan run --frames`: renders the running simulation on the fly at the scene's frame rate of
// simulated time into DIR/frames/frame_00000.png …, and writes the frame log DIR/frames.bin that
// `softplan render` replays. Rendering happens on the simulation thread (the GL context is bound
// there); PNG encoding and file writing run on the recorder's worker thread.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "softplan/base/result.hpp"
#include "softplan/render/frame_recorder.hpp"
#include "softplan/render/gl_context.hpp"
#include "softplan/render/renderer.hpp"
#include "softplan/scene/scene.hpp"
#include "softplan/sim/simulator.hpp"

namespace softplan::app {

struct FrameOptions {
  int width = 0;       // pixels; 0 = scene.render.width
  int height = 0;      // pixels; 0 = scene.render.height
  double fps = 0.0;    // frames per simulated second; 0 = scene.render.fps
  bool video = false;  // also DIR/run.mp4 when ffmpeg is on PATH
};

class RunFrames {
 public:
  // Makes the GL context and renderer for the scene. Errors: no GL context, a shader failure.
  static Result<std::unique_ptr<RunFrames>> create(const Scene& scene, const std::string& out_dir,
                                                   const FrameOptions& options);

  // Call after the initial state and after every step; takes a frame when its time has come.
  void on_step(const Simulator& sim);

  // Waits for the worker and, with --video, encodes the MP4. Returns a one-line summary, or the
  // error (the run itself has already been reported).
  Result<std::string> finish();

 private:
  RunFrames() = default;

  Scene scene_;
  std::string out_dir_;
  FrameOptions options_;
  std::unique_ptr<render::GlContext> gl_;
  std::optional<render::Renderer> renderer_;
  std::unique_ptr<render::FrameRecorder> recorder_;  // made at the first step (needs the model)
  std::vector<Edge> springs_;
  std::vector<double> spring_strain_;
  std::string error_;
};

}  // namespace softplan::app
