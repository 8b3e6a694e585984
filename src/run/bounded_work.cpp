#include "run/bounded_work.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "plan/planner_registry.hpp"
#include "softplan/scene/scene.hpp"

namespace softplan::run {
namespace {

// Physical memory of this machine, bytes (0 when unknown).
double physical_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long page = ::sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 0.0;
}

std::string gigabytes(double bytes) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g GB", bytes / 1e9);
  return buffer;
}

}  // namespace

double roadmap_bytes_estimate(const PlannerSettings& planner, const PlannerRegistry& planners) {
  const double n = planner.max_milestones;
  // PRM* connects to k = e(1 + 1/3) ln n neighbours (OMPL's PRM*).
  const double k = planners.at(planner.kind).traits.connection == RoadmapConnection::kStar
                       ? std::ceil(std::exp(1.0) * (4.0 / 3.0) * std::log(std::max(n, 2.0)))
                       : static_cast<double>(planner.k_nearest);
  // Measured with OMPL 1.5 PRM on plate_hole, 20 000 milestones: 441 B at k = 2, 1 285 B at
  // k = 10, 3 512 B at k = 30 per milestone (resident memory): 300 B + 110 B per neighbour.
  return n * (300.0 + 110.0 * k);
}

double snapshot_store_bytes_estimate(const Scene& scene) {
  // Every propagation may leave a tree state (KPIECE keeps intermediate ones), each holding a
  // snapshot of #V positions and velocities plus the backend's payload (Bullet's previous
  // positions and normals: about as much again) and ~200 B of OMPL state and tree node.
  const double nodes = static_cast<double>(scene.body.mesh.vertices.size());
  return scene.planner.kinodynamic.max_propagations * (nodes * 2.0 * 48.0 + 200.0);
}

std::vector<Diagnostic> check_bounded_work(const Scene& scene, const PlannerRegistry& planners) {
  std::vector<Diagnostic> out;
  if (!scene.task) return out;
  const SourceLocation where{scene.source_path, 0, 0};
  const double have = physical_memory_bytes();
  if (planners.at(scene.planner.kind).traits.kinodynamic) {
    const double store = snapshot_store_bytes_estimate(scene);
    if (have > 0.0 && store > 0.8 * have)
      out.push_back(make_error(
          where, "planner.kinodynamic.max_propagations",
          std::to_string(scene.planner.kinodynamic.max_propagations) + " propagations of a " +
              std::to_string(scene.body.mesh.vertices.size()) + "-node body may keep about " +
              gigabytes(store) + " of snapshots; this machine has " + gigabytes(have)));
    return out;  // no roadmap is grown
  }
  const double need = roadmap_bytes_estimate(scene.planner, planners);
  if (have > 0.0 && need > 0.8 * have) {
    out.push_back(make_error(where, "planner.max_milestones",
                             std::to_string(scene.planner.max_milestones) +
                                 " milestones need about " + gigabytes(need) +
                                 " for the roadmap; this machine has " + gigabytes(have)));
  }
  const double diagonal = norm(scene.world.bounds.max - scene.world.bounds.min);
  const double states = diagonal / scene.planner.motion_resolution;
  if (states > kMaxStatesPerEdgeCheck) {
    char text[64];
    std::snprintf(text, sizeof text, "%.3g", states);
    out.push_back(make_error(where, "planner.motion_resolution",
                             "a straight-line check across the bounds would test " +
                                 std::string(text) +
                                 " states (more than 1e7): raise planner.motion_resolution"));
  }
  return out;
}

}  // namespace softplan::run
