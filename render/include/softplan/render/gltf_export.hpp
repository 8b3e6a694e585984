#pragma once
// A run as one binary glTF 2.0 file (GLB), for `softplan view` and for Blender:
//   - the body: its first frame's mesh (POSITION, NORMAL, COLOR_0 from strain), one morph target
//     per frame (the displacement from the first frame) and an animation of the morph weights
//     (STEP: frame k has weight 1 on target k), so that the shape keys play in Blender;
//   - each frame's strain colours as accessors listed in the body mesh's `extras`
//     (`softplan_frame_colors`, with `softplan_frame_times`): glTF has no animated vertex colours,
//     the viewer page swaps them itself;
//   - each soft obstacle the same way as the body: its own mesh and node, named
//     "soft obstacle NAME" (soft_obstacle_node_name), with its own morph targets, per-frame strain
//     colours in the mesh's extras and a weights channel in the same animation;
//   - the obstacles (one mesh, vertex-coloured, as the renderer draws them); each moving obstacle
//     its own node (named "obstacles" too) with a translation per frame, as a STEP translation
//     channel and in the node's extras (`softplan_frame_translations`); the world bounds, and
//     the last roadmap overlay as line primitives named "roadmap", "path" and "removed";
//   - the scene's camera as a perspective camera node named "camera".
// Positions in metres, y up as in glTF when the scene's gravity is along −y (the scenes' usual up).

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "softplan/base/result.hpp"
#include "softplan/render/camera.hpp"
#include "softplan/render/frame_log.hpp"
#include "softplan/scene/scene.hpp"

namespace softplan::render {

// Longer runs are sampled evenly down to this many frames: the morph weights grow with the square
// of the frame count (300 frames of a 642-node body: about 3 MB).
inline constexpr std::size_t kMaxGltfFrames = 300;

// `frames` (each with header.node_count positions and strains); `overlay` may be null.
Result<std::vector<std::uint8_t>> export_run_glb(const Scene& scene, const FrameLogHeader& header,
                                                 std::span<const LoggedFrame> frames,
                                                 const RoadmapOverlay* overlay,
                                                 const Camera& camera, double aspect);

// The name of soft obstacle `name`'s mesh and node in the GLB: "soft obstacle NAME".
[[nodiscard]] std::string soft_obstacle_node_name(const std::string& name);

// The indices of `count` frames sampled evenly from `total` (all of them when total <= count),
// first and last included.
[[nodiscard]] std::vector<std::size_t> sample_frames(std::size_t total, std::size_t count);

}  // namespace softplan::render
