// The roadmap cache (roadmap_cache.hpp). The second translation unit with OMPL in it: only for
// PlannerDataStorage.

#include "plan/roadmap_cache.hpp"

#include <ompl/base/PlannerData.h>
#include <ompl/base/PlannerDataStorage.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/config.h>
#include <ompl/util/Console.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <system_error>
#include <utility>
#include <vector>

#include "plan/deformation_cost.hpp"
#include "scene/scene_enums.hpp"

namespace softplan {
namespace {

namespace ob = ompl::base;

// 2: the key file holds the graph as text (the .ompl file must be its exact serialisation).
constexpr const char* kFormat = "softplan roadmap cache 2";
// A key or graph file larger than this is no entry this code wrote (a lazy PRM roadmap of
// 100 000 milestones, k = 10, is about 40 MB of key file).
// At most this many edges of a cached roadmap have their motion checked against the scene.
constexpr std::size_t kCheckedEdgeSample = 4096;
constexpr std::uintmax_t kMaxCacheFileBytes = std::uintmax_t{64} << 20;

// FNV-1a, 64 bit.
class Fnv {
 public:
  void bytes(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) {
      hash_ ^= p[i];
      hash_ *= 0x100000001b3ULL;
    }
  }
  void number(double v) { bytes(&v, sizeof v); }
  void vec(const Vec3& v) {
    number(v.x);
    number(v.y);
    number(v.z);
  }
  [[nodiscard]] std::uint64_t value() const { return hash_; }

 private:
  std::uint64_t hash_ = 0xcbf29ce484222325ULL;
};

std::string hex(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016" PRIx64, v);
  return buf;
}

std::string hexfloat(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%a", v);
  return buf;
}

std::string hexvec(const Vec3& v) {
  return hexfloat(v.x) + " " + hexfloat(v.y) + " " + hexfloat(v.z);
}

// The obstacle field as the planner's validity test sees it.
std::uint64_t field_hash(const ObstacleField& field) {
  Fnv h;
  for (const Obstacle& o : field.obstacles()) {
    const int kind = static_cast<int>(o.kind);
    h.bytes(&kind, sizeof kind);
    // A moving obstacle is not in the planner's field: the same shape still is another scene.
    const int moving = o.motion.moving() ? 1 : 0;
    h.bytes(&moving, sizeof moving);
    h.vec(o.normal);
    h.number(o.offset);
    h.vec(o.center);
    h.vec(o.half_extents);
    for (const Vec3& row : o.rotation.rows) h.vec(row);
    h.number(o.radius);
  }
  for (const Vec3& v : field.mesh_vertices()) h.vec(v);
  for (const Face& f : field.mesh_faces()) h.bytes(f.data(), sizeof(Face));
  for (std::size_t t = 0; t < field.mesh_faces().size(); ++t) {
    const char two = field.face_is_two_sided(static_cast<std::int32_t>(t)) ? 1 : 0;
    h.bytes(&two, 1);
  }
  for (const std::int32_t o : field.mesh_face_obstacle()) h.bytes(&o, sizeof o);
  return h.value();
}

ob::SpaceInformationPtr space_information(const Aabb& bounds) {
  auto space = std::make_shared<ob::RealVectorStateSpace>(3);
  ob::RealVectorBounds b(3);
  for (unsigned i = 0; i < 3; ++i) {
    b.setLow(i, bounds.min[static_cast<int>(i)]);
    b.setHigh(i, bounds.max[static_cast<int>(i)]);
  }
  space->setBounds(b);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([](const ob::State*) { return true; });
  si->setup();
  return si;
}

// Writes `text` to `path` through a temporary in the same folder and a rename.
Result<bool> write_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out)
      return make_error({path, 0, 0}, "", "cannot write: " + std::string(std::strerror(errno)));
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) return make_error({path, 0, 0}, "", "cannot rename into place: " + ec.message());
  return true;
}

// The file's bytes, or nothing when it is larger than `limit` (checked before reading, and again
// while reading: it may grow meanwhile) or unreadable.
std::optional<std::string> read_bounded(const std::string& path, std::uintmax_t limit) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec || size > limit) return std::nullopt;
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::string text;
  std::array<char, 1 << 16> chunk{};
  while (in) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    text.append(chunk.data(), static_cast<std::size_t>(in.gcount()));
    if (text.size() > limit) return std::nullopt;
  }
  if (in.bad()) return std::nullopt;
  return text;
}

std::string read_all(const std::string& path) {
  return read_bounded(path, kMaxCacheFileBytes).value_or(std::string());
}

std::uint64_t bytes_hash(const std::string& bytes) {
  Fnv h;
  h.bytes(bytes.data(), bytes.size());
  return h.value();
}

// The part of the .key file after the key text: the counts, the .ompl file's size and hash (boost
// is only ever handed the exact bytes this code wrote: a damaged archive can ask it for
// exabyte-sized strings), and the unchecked edges.
std::string graph_trailer(const RoadmapGraph& graph, const std::string& graph_bytes) {
  std::string t = "---\nmilestones " + std::to_string(graph.milestones.size()) + "\nedges " +
                  std::to_string(graph.edges.size()) + "\ngraph " +
                  std::to_string(graph_bytes.size()) + " " + hex(bytes_hash(graph_bytes)) +
                  "\nunchecked " + std::to_string(graph.unchecked.size()) + "\n";
  for (const RoadmapEdge& e : graph.unchecked)
    t += std::to_string(e.a) + " " + std::to_string(e.b) + "\n";
  // The graph itself, as text that is parsed under this code's own bounds: the .ompl file is
  // only ever compared with its serialisation, never handed to boost unchecked.
  for (const Vec3& p : graph.milestones) t += "milestone " + hexvec(p) + "\n";
  for (const RoadmapEdge& e : graph.edges)
    t += "edge " + std::to_string(e.a) + " " + std::to_string(e.b) + "\n";
  return t;
}

struct Trailer {
  std::size_t milestones = 0;
  std::size_t edges = 0;
  std::size_t graph_bytes = 0;
  std::string graph_hash;
  std::vector<RoadmapEdge> unchecked;
  RoadmapGraph graph;  // as the key file spells it
};

// A hexadecimal float as hexfloat() writes it (any finite or non-finite double parses; the scene
// check refuses what is not a valid milestone).
bool parse_hexfloat(const std::string& word, double& out) {
  if (word.empty()) return false;
  char* end = nullptr;
  out = std::strtod(word.c_str(), &end);
  return end == word.c_str() + word.size();
}

// The milestone and edge lines. Each parsed element consumed bytes of a file of bounded size, so
// a huge count in the trailer cannot make a huge allocation: the loop stops where the text does.
bool parse_graph_lines(std::istringstream& in, Trailer& out) {
  std::string word;
  for (std::size_t i = 0; i < out.milestones; ++i) {
    std::string x, y, z;
    Vec3 p;
    if (!(in >> word >> x >> y >> z) || word != "milestone" || !parse_hexfloat(x, p.x) ||
        !parse_hexfloat(y, p.y) || !parse_hexfloat(z, p.z))
      return false;
    out.graph.milestones.push_back(p);
  }
  for (std::size_t i = 0; i < out.edges; ++i) {
    RoadmapEdge e;
    if (!(in >> word >> e.a >> e.b) || word != "edge") return false;
    out.graph.edges.push_back(e);
  }
  out.graph.unchecked = out.unchecked;
  return true;
}

bool parse_trailer(const std::string& text, Trailer& out) {
  std::istringstream in(text);
  std::string word;
  std::size_t unchecked = 0;
  if (!(in >> word) || word != "milestones" || !(in >> out.milestones)) return false;
  if (!(in >> word) || word != "edges" || !(in >> out.edges)) return false;
  if (!(in >> word) || word != "graph" || !(in >> out.graph_bytes >> out.graph_hash)) return false;
  if (!(in >> word) || word != "unchecked" || !(in >> unchecked)) return false;
  if (unchecked > out.edges) return false;
  for (std::size_t i = 0; i < unchecked; ++i) {
    RoadmapEdge e;
    if (!(in >> e.a >> e.b)) return false;
    out.unchecked.push_back(e);
  }
  if (!parse_graph_lines(in, out)) return false;
  return !(in >> word);
}

// The graph as PlannerDataStorage stores it: what store_cached_roadmap writes, byte for byte
// (PlannerData ignores an edge that names no vertex, or is there already).
std::optional<std::string> serialise(const RoadmapGraph& graph, const Aabb& bounds) {
  const ob::SpaceInformationPtr si = space_information(bounds);
  std::vector<ob::State*> states;
  ob::PlannerData data(si);
  for (const Vec3& p : graph.milestones) {
    ob::State* s = si->allocState();
    auto* rv = s->as<ob::RealVectorStateSpace::StateType>();
    rv->values[0] = p.x;
    rv->values[1] = p.y;
    rv->values[2] = p.z;
    states.push_back(s);
    data.addVertex(ob::PlannerDataVertex(s));
  }
  for (const RoadmapEdge& e : graph.edges)
    data.addEdge(static_cast<unsigned>(e.a), static_cast<unsigned>(e.b));
  std::ostringstream bytes;
  bool stored = true;
  try {
    ob::PlannerDataStorage().store(data, bytes);
  } catch (const std::exception&) {
    stored = false;
  }
  for (ob::State* s : states) si->freeState(s);
  if (!stored) return std::nullopt;
  return bytes.str();
}

// The .ompl file into `graph`; false when it cannot be read or disagrees with the trailer.
bool load_graph(const std::string& path, const Trailer& trailer, RoadmapGraph& graph,
                std::string& note) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec || size != trailer.graph_bytes) {
    note = path + ": its size differs from the key file's";
    return false;
  }
  const std::string bytes = read_all(path);
  if (bytes.size() != trailer.graph_bytes || hex(bytes_hash(bytes)) != trailer.graph_hash) {
    note = path + ": its bytes differ from what the key file records (damaged or replaced)";
    return false;
  }
  // The roadmap is the key file's text, parsed under this code's own bounds. The .ompl file is
  // for OMPL's tools and is never parsed here: boost takes sizes from an archive and allocates
  // them, and a forged one (its hash recomputed in the key file) can ask for any size or point
  // past a buffer.
  graph.milestones = trailer.graph.milestones;
  graph.edges = trailer.graph.edges;
  // Lazy PRM's unchecked edges must be edges of the graph.
  std::vector<RoadmapEdge> sorted = graph.edges;
  for (RoadmapEdge& e : sorted)
    if (e.a > e.b) std::swap(e.a, e.b);
  const auto less = [](const RoadmapEdge& l, const RoadmapEdge& r) {
    return l.a != r.a ? l.a < r.a : l.b < r.b;
  };
  std::sort(sorted.begin(), sorted.end(), less);
  for (RoadmapEdge e : trailer.unchecked) {
    if (e.a > e.b) std::swap(e.a, e.b);
    if (!std::binary_search(sorted.begin(), sorted.end(), e, less)) {
      note = path + ": an unchecked edge of the key file is not an edge of the roadmap";
      return false;
    }
  }
  graph.unchecked = trailer.unchecked;
  return true;
}

// The edges but lazy PRM's unchecked ones (those a path validates when it uses them), in order.
std::vector<RoadmapEdge> checked_edges(const RoadmapGraph& graph) {
  const auto key = [](const RoadmapEdge& e) {
    return std::make_pair(std::min(e.a, e.b), std::max(e.a, e.b));
  };
  std::vector<std::pair<MilestoneId, MilestoneId>> unchecked;
  for (const RoadmapEdge& e : graph.unchecked) unchecked.push_back(key(e));
  std::sort(unchecked.begin(), unchecked.end());
  std::vector<RoadmapEdge> out;
  for (const RoadmapEdge& e : graph.edges)
    if (!std::binary_search(unchecked.begin(), unchecked.end(), key(e))) out.push_back(e);
  return out;
}

// The first milestone that is not finite or not inside `bounds`.
std::optional<std::size_t> first_outside(const RoadmapGraph& graph, const Aabb& bounds) {
  for (std::size_t i = 0; i < graph.milestones.size(); ++i) {
    const Vec3& p = graph.milestones[i];
    // Written so that a NaN fails every comparison and so the test.
    const bool inside = p.x >= bounds.min.x && p.x <= bounds.max.x && p.y >= bounds.min.y &&
                        p.y <= bounds.max.y && p.z >= bounds.min.z && p.z <= bounds.max.z;
    if (!inside) return i;
  }
  return std::nullopt;
}

// What the soft obstacles change: the validity (avoid) or every edge's weight (cost: the
// estimate's inputs, deformation_cost.hpp). Weights are recomputed when a cached graph is
// imported, but a key that names them keeps a cache entry from ever standing for another cost.
std::string soft_obstacles_key(const Scene& scene) {
  const bool avoid = scene.planner.soft_obstacles == SoftObstaclePolicy::kAvoid;
  Fnv h;
  for (const SoftObstacle& o : scene.soft_obstacles) {
    const TriMesh mesh = placed_soft_obstacle_mesh(o);
    for (const Vec3& v : mesh.vertices) h.vec(v);
    for (const Face& f : mesh.faces) h.bytes(f.data(), sizeof(Face));
    h.number(o.body.stiffness);
    h.number(o.body.gas_amount);
  }
  return std::string("soft_obstacles ") + (avoid ? "avoid" : "cost") + " " +
         std::to_string(scene.soft_obstacles.size()) + " soft_cost " +
         hexfloat(scene.planner.soft_cost) + " body_radius " +
         hexfloat(planning_body_radius(scene)) + " fnv1a64 " + hex(h.value()) + "\n";
}

}  // namespace

std::string roadmap_cache_key(const Scene& scene, const ObstacleField& field) {
  const RoadmapConfig config = roadmap_config(scene);
  std::string k = std::string(kFormat) + "\n";
  k += "ompl " + std::to_string(OMPL_VERSION_VALUE) + "\n";
  k += "planner " + std::string(config.planners.at(config.kind).name) + "\n";
  k += "sampler " + std::string(kSamplerKinds.name(config.sampler)) + " " +
       hexfloat(config.sampler_std_dev) + "\n";
  k += "k_nearest " + std::to_string(config.k_nearest) + "\n";
  k += "motion_resolution " + hexfloat(config.motion_resolution) + "\n";
  k += "initial_milestones " + std::to_string(scene.planner.initial_milestones) + "\n";
  k += "seed " + std::to_string(config.seed) + "\n";
  k += "clearance " + hexfloat(scene.planner.clearance) + "\n";
  k += "bounds " + hexvec(config.bounds.min) + " " + hexvec(config.bounds.max) + "\n";
  k += "obstacles " + std::to_string(field.obstacles().size()) + " triangles " +
       std::to_string(field.mesh_faces().size()) + " fnv1a64 " + hex(field_hash(field)) + "\n";
  // Only scenes with soft obstacles have this line, so every other key is what it always was.
  if (!scene.soft_obstacles.empty()) k += soft_obstacles_key(scene);
  return k;
}

RoadmapCacheEntry roadmap_cache_entry(const std::string& dir, const Scene& scene,
                                      const ObstacleField& field) {
  RoadmapCacheEntry e;
  e.key = roadmap_cache_key(scene, field);
  Fnv h;
  h.bytes(e.key.data(), e.key.size());
  e.hash = hex(h.value());
  const std::filesystem::path base(dir);
  e.graph_path = (base / ("roadmap-" + e.hash + ".ompl")).string();
  e.key_path = (base / ("roadmap-" + e.hash + ".key")).string();
  return e;
}

CachedRoadmap load_cached_roadmap(const RoadmapCacheEntry& entry, const Aabb& bounds) {
  CachedRoadmap out;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(entry.key_path, ec) ||
      !std::filesystem::is_regular_file(entry.graph_path, ec))
    return out;  // kMiss
  const std::optional<std::string> key_text = read_bounded(entry.key_path, kMaxCacheFileBytes);
  if (!key_text) {
    out.status = CacheLookup::kUnusable;
    out.note = entry.key_path + ": unreadable, or larger than any key file (" +
               std::to_string(kMaxCacheFileBytes >> 20) + " MiB)";
    return out;
  }
  const std::string& text = *key_text;
  if (text.compare(0, entry.key.size(), entry.key) != 0) {
    out.status = CacheLookup::kStale;
    out.note = entry.key_path + ": the key differs from this run's";
    return out;
  }
  Trailer trailer;
  const std::string rest = text.substr(entry.key.size());
  if (rest.rfind("---\n", 0) != 0 || !parse_trailer(rest.substr(4), trailer)) {
    out.status = CacheLookup::kUnusable;
    out.note = entry.key_path + ": not a roadmap cache key file";
    return out;
  }
  if (!load_graph(entry.graph_path, trailer, out.graph, out.note)) {
    out.status = CacheLookup::kUnusable;
    out.graph = {};
    return out;
  }
  if (const std::optional<std::size_t> outside = first_outside(out.graph, bounds)) {
    out.status = CacheLookup::kUnusable;
    out.note = entry.key_path + ": milestone " + std::to_string(*outside) +
               " is not a finite point inside the bounds";
    out.graph = {};
    return out;
  }
  out.status = CacheLookup::kHit;
  return out;
}

std::string cached_roadmap_problem(const RoadmapGraph& graph, const Roadmap& scene_roadmap) {
  const auto n = static_cast<MilestoneId>(graph.milestones.size());
  for (MilestoneId i = 0; i < n; ++i) {
    const Vec3& p = graph.milestones[static_cast<std::size_t>(i)];
    // A zero-length motion is the validity test of its one point (bounds, clearance, finite).
    if (!scene_roadmap.motion_valid(p, p))
      return "milestone " + std::to_string(i) +
             " is outside the bounds or not clear of this scene's obstacles by the clearance";
  }
  for (const RoadmapEdge& e : graph.edges)
    if (e.a < 0 || e.b < 0 || e.a >= n || e.b >= n || e.a == e.b)
      return "an edge names a milestone that does not exist";
  const std::vector<RoadmapEdge> checked = checked_edges(graph);
  // Checking every edge's motion would cost most of what growing the roadmap costs (measured on
  // bug_trap: 100 ms against 180): an even, deterministic sample, all of them when there are few.
  const std::size_t sample = std::min(checked.size(), kCheckedEdgeSample);
  for (std::size_t k = 0; k < sample; ++k) {
    const RoadmapEdge& e = checked[k * checked.size() / sample];
    if (!scene_roadmap.motion_valid(graph.milestones[static_cast<std::size_t>(e.a)],
                                    graph.milestones[static_cast<std::size_t>(e.b)]))
      return "the edge " + std::to_string(e.a) + "-" + std::to_string(e.b) +
             " crosses this scene's obstacles";
  }
  return "";
}

CachedRoadmap load_cached_roadmap(const RoadmapCacheEntry& entry, const Roadmap& scene_roadmap) {
  CachedRoadmap out = load_cached_roadmap(entry, scene_roadmap.config().bounds);
  if (out.status != CacheLookup::kHit) return out;
  if (const std::string problem = cached_roadmap_problem(out.graph, scene_roadmap);
      !problem.empty()) {
    out.status = CacheLookup::kUnusable;
    out.note = entry.key_path + ": " + problem + " (a key file copied from another scene?)";
    out.graph = {};
  }
  return out;
}

Result<bool> store_cached_roadmap(const RoadmapCacheEntry& entry, const RoadmapGraph& graph,
                                  const Aabb& bounds) {
  std::error_code ec;
  const std::filesystem::path dir = std::filesystem::path(entry.key_path).parent_path();
  if (!dir.empty()) std::filesystem::create_directories(dir, ec);
  if (ec) return make_error({dir.string(), 0, 0}, "", "cannot create the folder: " + ec.message());

  const std::optional<std::string> bytes = serialise(graph, bounds);
  if (!bytes) return make_error({entry.graph_path, 0, 0}, "", "cannot serialise the roadmap");
  // The graph first: a key file never names a graph that is not complete.
  Result<bool> written = write_atomically(entry.graph_path, *bytes);
  if (!written) return written;
  return write_atomically(entry.key_path, entry.key + graph_trailer(graph, *bytes));
}

}  // namespace softplan
