#pragma once
// A cache of initial roadmaps on disk (`softplan run --roadmap-cache DIR`). Growing the first
// roadmap is the planner's largest cost on narrow-passage scenes; a later run with the same
// obstacles, bounds, clearance, planner settings and seed loads it instead.
//
// Each entry is two files in DIR, named by a 64-bit hash of its key:
//   roadmap-<hash>.ompl  the milestones and edges, stored by OMPL's PlannerDataStorage;
//   roadmap-<hash>.key   the key text in full, then what PlannerData cannot hold (lazy PRM's
//                        unchecked edges), the counts, and the graph again as text (hexadecimal
//                        floats): the .ompl file must be its exact serialisation.
// The key text lists exactly what the initial roadmap depends on (roadmap_cache_key); an entry
// whose key text differs from the run's, or whose files disagree, is stale and never used; so is
// one whose roadmap is not valid in the run's scene (load_cached_roadmap with the scene's
// roadmap). Both files are written to temporaries and renamed into place.
//
// A loaded roadmap is identical to a grown one, and the loop reseeds the sampler after the
// initial roadmap (Roadmap::reseed) either way, so a run gives the same result with or without
// the cache.

#include <optional>
#include <string>

#include "plan/roadmap.hpp"
#include "scene/obstacle_field.hpp"
#include "softplan/base/result.hpp"
#include "softplan/scene/scene.hpp"

namespace softplan {

struct RoadmapCacheEntry {
  std::string key;         // the key text
  std::string hash;        // 16 hex digits of FNV-1a 64 over `key`
  std::string graph_path;  // DIR/roadmap-<hash>.ompl
  std::string key_path;    // DIR/roadmap-<hash>.key
};

// What the initial roadmap of `scene` depends on, as text: the cache format, OMPL's version,
// planner type, sampler and its spread, k, motion resolution, initial milestones, seed,
// clearance, the bounds (every number as a hexadecimal float) and a hash of the obstacle field
// as the planner sees it (every obstacle's parameters, every mesh vertex, face and side); with
// soft obstacles also their policy, planner.soft_cost, the body radius and a hash of each placed
// rest mesh, stiffness and gas amount (what the edge weights depend on).
std::string roadmap_cache_key(const Scene& scene, const ObstacleField& field);

RoadmapCacheEntry roadmap_cache_entry(const std::string& dir, const Scene& scene,
                                      const ObstacleField& field);

enum class CacheLookup { kHit, kMiss, kStale, kUnusable };

struct CachedRoadmap {
  CacheLookup status = CacheLookup::kMiss;
  RoadmapGraph graph;  // when kHit
  std::string note;    // why not kHit (a stale key, an unreadable file)
};

// The entry's roadmap when its key text equals entry.key and its files agree: the files alone
// (a run uses the overload below). Neither file can make it allocate more than its own size: a
// key file over 64 MiB is unusable unread, the graph is parsed from the key file's text under
// these bounds, and the .ompl file must be that graph's exact serialisation before OMPL's reader
// (boost, which trusts the sizes in an archive) sees it.
CachedRoadmap load_cached_roadmap(const RoadmapCacheEntry& entry, const Aabb& bounds);

// Why `graph` cannot stand for the initial roadmap of the scene `scene_roadmap` plans in ("" when
// it can), as `scene_roadmap` judges it: a milestone outside the bounds, not finite or not clear
// of the obstacles by the clearance (every milestone is checked), an edge naming no milestone
// (every edge), or an edge whose straight motion is not valid. Motions are checked on a
// deterministic sample: of the edges but lazy PRM's unchecked ones (a path validates those when
// it uses them), all when there are at most 4096, else 4096 spread evenly over their order
// (checking every edge costs most of what growing the roadmap does). Each check counts in the
// roadmap's motion_checks.
std::string cached_roadmap_problem(const RoadmapGraph& graph, const Roadmap& scene_roadmap);

// The entry's roadmap checked against the scene it is to stand for (cached_roadmap_problem, with
// the scene's roadmap, still empty): a key text can be copied from any scene, so a matching key
// alone does not make a roadmap this scene's. An entry that fails is kUnusable, its note naming
// the first milestone or edge that fails; the run then grows its roadmap afresh (and stores it).
CachedRoadmap load_cached_roadmap(const RoadmapCacheEntry& entry, const Roadmap& scene_roadmap);

// Writes the entry (creating DIR). An error names the file and the reason.
Result<bool> store_cached_roadmap(const RoadmapCacheEntry& entry, const RoadmapGraph& graph,
                                  const Aabb& bounds);

}  // namespace softplan
