#pragma once
// A run as a ParaView time series (`softplan export --format vtk`, docs/export.md): plain XML VTK,
// ASCII, which ParaView, VisIt and VTK's own readers open without plugins:
//   - one PolyData (.vtp) per logged frame: the body surface (points in m, triangles as polys),
//     point data `strain` (the frame log's node strain) and `velocity` (m/s, a finite difference
//     of the logged positions), field data `TimeValue` (simulated s);
//   - the obstacles once, as triangle meshes, cell data `obstacle` (the index in the scene's
//     obstacle list);
//   - a Collection (.pvd) listing the frames with timestep = simulated time;
//   - each soft obstacle k (scene order) as a series of its own, written like the body's:
//     soft_obstacle_K_NNNNN.vtp per frame (its surface, its own `strain` and `velocity`) and the
//     collection soft_obstacle_K.pvd (which names the obstacle in a comment).
// Numbers are written as the shortest decimal that reads back to the same float (or double).

#include <span>
#include <string>
#include <vector>

#include "softplan/base/result.hpp"
#include "softplan/geometry/tri_mesh.hpp"
#include "softplan/render/frame_log.hpp"
#include "softplan/scene/scene.hpp"

namespace softplan::render {

// The velocity of every node at `at` (m/s) from the frames logged before and after it, either of
// which may be null: the central difference (after − before) / (t_after − t_before) inside the
// run, the one-sided difference at its first and last frames, zero for a run of one frame. An
// error when the times do not increase or a velocity is not finite (a run that went unstable).
Result<std::vector<Vec3>> frame_velocities(const LoggedFrame* before, const LoggedFrame& at,
                                           const LoggedFrame* after);

// The body at one frame as a VTK XML PolyData document. `frame` holds faces' #V positions and
// strains (checked by the caller: FrameLogReader), `velocity` #V values.
std::string body_polydata(std::span<const Face> faces, const LoggedFrame& frame,
                          std::span<const Vec3> velocity);

// Every obstacle of `scene` as triangles (as the renderer draws them: spheres of 24 × 48 facets,
// a plane as a square reaching one world-bounds diagonal from the bounds' centre), moving ones
// where they are at `world_time` (s); cell data `obstacle`: the obstacle's index in
// scene.obstacles. An empty PolyData for a scene without obstacles.
std::string obstacles_polydata(const Scene& scene, double world_time);

// One entry of the time series: a file beside the collection and its simulated time.
struct VtkDataSet {
  double time = 0.0;
  std::string file;
};
// The VTK Collection (.pvd) listing `datasets`.
std::string vtk_collection(std::span<const VtkDataSet> datasets);

// Soft obstacle k of `frame` as a frame of its own (its time, positions and strain; empty when the
// frame has no obstacle k), for frame_velocities and body_polydata.
LoggedFrame soft_obstacle_frame(const LoggedFrame& frame, std::size_t k);
// "soft_obstacle_2_00042.vtp": obstacle k's file of frame `index`; "soft_obstacle_2.pvd" its
// collection.
std::string soft_obstacle_file(std::size_t k, std::size_t index);
std::string soft_obstacle_collection_file(std::size_t k);
// The collection with `comment` (made safe for XML) after the declaration.
std::string vtk_collection(std::span<const VtkDataSet> datasets, const std::string& comment);

// The error for a frame whose positions, strain or time (any body's) are not finite (or beyond
// float range); empty when the frame can be written. Located at `log_path`.
std::vector<Diagnostic> check_exportable(const LoggedFrame& frame, const std::string& log_path);

}  // namespace softplan::render
