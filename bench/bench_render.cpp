// Renderer speed (target: ≥ 60 frames/s at 640×480 for a ~10 k-triangle scene including
// PNG encoding on the worker thread). Run: build/bin/bench_render
//   BM_Draw            draw + glFinish only (the simulation thread's cost per frame)
//   BM_EncodePng       one 640×480 frame through libpng at the renderer's settings
//   BM_RecordToDisk    the whole FrameRecorder pipeline: draw here, encode + write PNGs on the
//                      worker, 30 frames a batch, timed until the last file is written
// items_per_second is frames per second.

#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "geometry/generators.hpp"
#include "softplan/render/frame_recorder.hpp"
#include "softplan/render/gl_context.hpp"
#include "softplan/render/image.hpp"
#include "softplan/render/renderer.hpp"

namespace {

using namespace softplan;
using namespace softplan::render;

constexpr int kWidth = 640;
constexpr int kHeight = 480;

// One context for the process (see gl_context.hpp).
GlContext* context() {
  static std::unique_ptr<GlContext> gl = [] {
    Result<std::unique_ptr<GlContext>> made = create_offscreen_context(kWidth, kHeight);
    return made.ok() ? std::move(made.value()) : nullptr;
  }();
  return gl.get();
}

// ~10 k triangles: a level-4 icosphere body (5 120) and a level-4 icosphere mesh obstacle
// (5 120), a floor plane, a box and a sphere (drawn as 2 256), a roadmap overlay of 200
// milestones (BM_Draw: 0, 200 and 2 000).
struct BenchScene {
  Scene scene;
  TriMesh body;
  std::vector<Vec3> positions;
  std::vector<double> strain;
  RoadmapOverlay overlay;
  std::size_t triangles = 0;

  BenchScene() {
    scene.world.bounds = {{-2, 0, -2}, {2, 2, 2}};
    Obstacle floor;
    floor.kind = ObstacleKind::kPlane;
    floor.normal = {0, 1, 0};
    Obstacle box;
    box.kind = ObstacleKind::kBox;
    box.center = {1.2, 0.4, -0.8};
    box.half_extents = {0.4, 0.4, 0.4};
    Obstacle sphere;
    sphere.kind = ObstacleKind::kSphere;
    sphere.center = {-1.2, 0.5, -0.8};
    sphere.radius = 0.5;
    Obstacle mesh;
    mesh.kind = ObstacleKind::kMesh;
    mesh.mesh = make_icosphere(4, 0.5);
    translate_mesh(mesh.mesh, {0, 0.6, -1.2});
    scene.obstacles = {floor, box, sphere, mesh};
    body = make_icosphere(4, 0.5);
    translate_mesh(body, {0, 1.0, 0.6});
    positions = body.vertices;
    strain.assign(positions.size(), 0.0);
    triangles = body.faces.size() + mesh.mesh.faces.size() + 2 + 12 + 2256;
    set_milestones(200);
    overlay.path = {{-1.5, 0.5, 1.5}, {0, 1.5, 0}, {1.5, 0.5, 1.5}};
    overlay.active = overlay.path[1];
  }

  // A roadmap of n milestones on a jittered lattice filling the bounds, each linked to its lattice
  // neighbours in x and z (short links, as a k-nearest roadmap has).
  void set_milestones(int n) {
    overlay.milestones.clear();
    overlay.links.clear();
    const int side = static_cast<int>(std::ceil(std::cbrt(static_cast<double>(n))));
    for (int i = 0; i < n; ++i) {
      const int ix = i % side;
      const int iz = (i / side) % side;
      const int iy = i / (side * side);
      const double jitter = 0.3 * std::sin(12.9898 * i);
      overlay.milestones.push_back({-1.8 + 3.6 * (ix + 0.5 + jitter) / side,
                                    0.1 + 1.8 * (iy + 0.5 - jitter) / side,
                                    -1.8 + 3.6 * (iz + 0.5 + jitter) / side});
      if (ix > 0) overlay.links.push_back({i - 1, i});
      if (iz > 0) overlay.links.push_back({i - side, i});
    }
  }

  // A different body shape and strain every frame, as in a run.
  void animate(int frame) {
    const double phase = 0.2 * frame;
    for (std::size_t i = 0; i < positions.size(); ++i) {
      const Vec3& v = body.vertices[i];
      const double squash = 1.0 + 0.1 * std::sin(phase + 4.0 * v.x);
      positions[i] = {v.x * squash, v.y / squash, v.z};
      strain[i] = 0.25 * (1.0 + std::sin(phase + 6.0 * v.y));
    }
  }
};

// state.range(0): milestones in the overlay (0 = no overlay).
void BM_Draw(benchmark::State& state) {
  GlContext* gl = context();
  if (gl == nullptr) {
    state.SkipWithError("no GL context");
    return;
  }
  BenchScene s;
  Result<Renderer> renderer = Renderer::create(*gl, s.scene, RenderOptions{});
  if (!renderer.ok()) {
    state.SkipWithError("renderer");
    return;
  }
  const bool with_overlay = state.range(0) > 0;
  s.set_milestones(static_cast<int>(state.range(0)));
  Image image;
  int frame = 0;
  for (auto _ : state) {
    s.animate(frame++);
    renderer->render_into(BodyView{s.positions, s.body.faces, s.strain},
                          with_overlay ? &s.overlay : nullptr, image);
    benchmark::DoNotOptimize(image.rgba.data());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["triangles"] = static_cast<double>(s.triangles);
}
BENCHMARK(BM_Draw)->Arg(0)->Arg(200)->Arg(2000)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_EncodePng(benchmark::State& state) {
  GlContext* gl = context();
  if (gl == nullptr) {
    state.SkipWithError("no GL context");
    return;
  }
  BenchScene s;
  Result<Renderer> renderer = Renderer::create(*gl, s.scene, RenderOptions{});
  const Image image = renderer->render(BodyView{s.positions, s.body.faces, s.strain}, &s.overlay);
  std::size_t bytes = 0;
  for (auto _ : state) {
    Result<std::vector<std::uint8_t>> png = encode_png(image);
    bytes = png->size();
    benchmark::DoNotOptimize(png->data());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["png_bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_EncodePng)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RecordToDisk(benchmark::State& state) {
  GlContext* gl = context();
  if (gl == nullptr) {
    state.SkipWithError("no GL context");
    return;
  }
  BenchScene s;
  Result<Renderer> renderer = Renderer::create(*gl, s.scene, RenderOptions{});
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "softplan_bench_render";
  constexpr int kBatch = 30;
  int frame = 0;
  for (auto _ : state) {
    RecorderOptions options;
    options.output_dir = dir.string();
    options.write_log = true;  // the run's frames.bin as well
    Result<std::unique_ptr<FrameRecorder>> recorder = FrameRecorder::create(
        s.scene, s.body.faces, s.positions.size(), &renderer.value(), options);
    if (!recorder.ok()) {
      state.SkipWithError("recorder");
      return;
    }
    for (int k = 0; k < kBatch; ++k) {
      s.animate(frame++);
      recorder.value()->record_now(k / 30.0, s.positions, s.strain, &s.overlay);
    }
    if (!recorder.value()->finish().ok()) {
      state.SkipWithError("writing frames failed");
      return;
    }
  }
  state.SetItemsProcessed(state.iterations() * kBatch);
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_RecordToDisk)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
