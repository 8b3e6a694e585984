// The roadmap cache (roadmap_cache.hpp) on a scene built in code: a round trip gives the stored
// graph back bit for bit, the key follows exactly what the initial roadmap depends on, and a
// stale, damaged or unwritable entry is reported, never used and never a crash.

#include "plan/roadmap_cache.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "plan/roadmap.hpp"
#include "plan/roadmap_test_support.hpp"
#include "scene/obstacle_field.hpp"
#include "scene/scene_enums.hpp"

namespace softplan {
namespace {

namespace fs = std::filesystem;

// A slab-like box across the middle of [-1, 1]³ (the way round it: above, below or beside it),
// start and goal on either side. Small enough that growing its initial roadmap takes
// milliseconds.
Scene box_scene(PlannerKind kind = PlannerKind::kPrm) {
  Scene scene;
  scene.name = "cache_box";
  scene.world.bounds = {{-1.0, -1.0, -1.0}, {1.0, 1.0, 1.0}};
  Obstacle box;
  box.kind = ObstacleKind::kBox;
  box.name = "wall";
  box.center = {0.0, 0.0, 0.0};
  box.half_extents = {0.1, 0.6, 0.6};
  scene.obstacles.push_back(box);
  TaskSettings task;
  task.start = {-0.8, 0.0, 0.0};
  task.goal = {0.8, 0.0, 0.0};
  scene.task = task;
  scene.planner.kind = kind;
  scene.planner.clearance = 0.05;
  scene.planner.initial_milestones = 120;
  scene.planner.k_nearest = 8;
  scene.planner.motion_resolution = 0.02;
  scene.planner.seed = 3;
  return scene;
}

// A folder of its own for each test (name and process id), removed at the end.
class TempDir {
 public:
  TempDir() {
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "_" + info->name();
    std::replace(name.begin(), name.end(), '/', '_');
    path_ = fs::temp_directory_path() /
            ("softplan_roadmap_cache_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  [[nodiscard]] const fs::path& path() const { return path_; }
  [[nodiscard]] std::string str() const { return path_.string(); }

 private:
  fs::path path_;
};

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  ASSERT_TRUE(out.good()) << path;
}

using test::expect_same_graph;
using test::same_bits;
using test::same_edges;

// The scene's initial roadmap as the run grows it; lazy_prm also answers the start–goal query
// so that some edges are validated and some stay unchecked.
RoadmapGraph initial_graph(const Scene& scene, const ObstacleField& field) {
  Roadmap roadmap = make_scene_roadmap(scene, field);
  EXPECT_EQ(roadmap.grow(scene.planner.initial_milestones), scene.planner.initial_milestones);
  if (scene.planner.kind == PlannerKind::kLazyPrm) {
    const MilestoneId s = roadmap.attach(scene.task->start).value();
    const MilestoneId g = roadmap.attach(scene.task->goal).value();
    roadmap.shortest_path(s, g);
  }
  return roadmap.graph();
}

class CacheRoundTripTest : public ::testing::TestWithParam<PlannerKind> {};

TEST_P(CacheRoundTripTest, StoreThenLoadGivesTheStoredGraph) {
  const TempDir dir;
  const Scene scene = box_scene(GetParam());
  const ObstacleField field(scene.obstacles);
  const RoadmapGraph graph = initial_graph(scene, field);
  ASSERT_FALSE(graph.edges.empty());
  if (GetParam() == PlannerKind::kLazyPrm) {
    ASSERT_FALSE(graph.unchecked.empty());
    ASSERT_LT(graph.unchecked.size(), graph.edges.size());
  }
  const RoadmapCacheEntry entry = roadmap_cache_entry(dir.str(), scene, field);
  const Result<bool> stored = store_cached_roadmap(entry, graph, scene.world.bounds);
  ASSERT_TRUE(stored.ok()) << stored.diagnostics()[0].to_string();
  // Exactly the two files: the temporaries were renamed into place.
  std::vector<std::string> files;
  for (const fs::directory_entry& e : fs::directory_iterator(dir.path()))
    files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  EXPECT_EQ(files, (std::vector<std::string>{entry.key_path, entry.graph_path}));

  const CachedRoadmap loaded = load_cached_roadmap(entry, scene.world.bounds);
  ASSERT_EQ(loaded.status, CacheLookup::kHit) << loaded.note;
  expect_same_graph(loaded.graph, graph);

  // Storing again over the entry replaces it.
  RoadmapGraph smaller = graph;
  smaller.milestones.resize(2);
  smaller.edges.clear();
  smaller.unchecked.clear();
  ASSERT_TRUE(store_cached_roadmap(entry, smaller, scene.world.bounds).ok());
  const CachedRoadmap again = load_cached_roadmap(entry, scene.world.bounds);
  ASSERT_EQ(again.status, CacheLookup::kHit) << again.note;
  expect_same_graph(again.graph, smaller);
}

// What the run does with a hit: import the loaded graph, reseed, grow on. The result equals the
// roadmap grown without the cache and reseeded the same way.
TEST_P(CacheRoundTripTest, ALoadedRoadmapGrowsLikeTheGrownOne) {
  const TempDir dir;
  const Scene scene = box_scene(GetParam());
  const ObstacleField field(scene.obstacles);
  Roadmap grown = make_scene_roadmap(scene, field);
  ASSERT_EQ(grown.grow(scene.planner.initial_milestones), scene.planner.initial_milestones);
  const RoadmapCacheEntry entry = roadmap_cache_entry(dir.str(), scene, field);
  ASSERT_TRUE(store_cached_roadmap(entry, grown.graph(), scene.world.bounds).ok());
  const CachedRoadmap loaded = load_cached_roadmap(entry, scene.world.bounds);
  ASSERT_EQ(loaded.status, CacheLookup::kHit) << loaded.note;
  Roadmap from_cache = make_scene_roadmap(scene, field);
  ASSERT_TRUE(from_cache.import_graph(loaded.graph).ok());
  grown.reseed(scene.planner.seed);
  from_cache.reseed(scene.planner.seed);
  grown.grow(80);
  from_cache.grow(80);
  const std::vector<MilestoneId> pa = grown.shortest_path(grown.attach(scene.task->start).value(),
                                                          grown.attach(scene.task->goal).value());
  const std::vector<MilestoneId> pb = from_cache.shortest_path(
      from_cache.attach(scene.task->start).value(), from_cache.attach(scene.task->goal).value());
  EXPECT_EQ(pa, pb);
  expect_same_graph(from_cache.graph(), grown.graph());
}

INSTANTIATE_TEST_SUITE_P(RoadmapKinds, CacheRoundTripTest,
                         ::testing::Values(PlannerKind::kPrm, PlannerKind::kLazyPrm,
                                           PlannerKind::kPrmStar),
                         [](const auto& param_info) {
                           return std::string(kPlannerKinds.name(param_info.param));
                         });

TEST(RoadmapCacheTest, AnEmptyOrMissingFolderIsAMiss) {
  const TempDir dir;
  const Scene scene = box_scene();
  const ObstacleField field(scene.obstacles);
  const CachedRoadmap empty =
      load_cached_roadmap(roadmap_cache_entry(dir.str(), scene, field), scene.world.bounds);
  EXPECT_EQ(empty.status, CacheLookup::kMiss);
  EXPECT_TRUE(empty.graph.milestones.empty());
  const CachedRoadmap missing = load_cached_roadmap(
      roadmap_cache_entry((dir.path() / "not" / "there").string(), scene, field),
      scene.world.bounds);
  EXPECT_EQ(missing.status, CacheLookup::kMiss);
  // Half an entry (the key file without its graph) is a miss too.
  const RoadmapCacheEntry entry = roadmap_cache_entry(dir.str(), scene, field);
  ASSERT_TRUE(store_cached_roadmap(entry, initial_graph(scene, field), scene.world.bounds).ok());
  fs::remove(entry.graph_path);
  EXPECT_EQ(load_cached_roadmap(entry, scene.world.bounds).status, CacheLookup::kMiss);
}

std::string hash_of(const Scene& scene) {
  const ObstacleField field(scene.obstacles);
  return roadmap_cache_entry("/cache", scene, field).hash;
}

// The key names what the initial roadmap depends on, and nothing else: every change below
// would grow a different initial roadmap, so it must change the key (and so the file names).
TEST(RoadmapCacheTest, TheKeyFollowsWhatTheInitialRoadmapDependsOn) {
  const Scene base = box_scene();
  const ObstacleField field(base.obstacles);
  const RoadmapCacheEntry entry = roadmap_cache_entry("/cache", base, field);
  EXPECT_EQ(entry.hash.size(), 16U);
  EXPECT_EQ(entry.hash.find_first_not_of("0123456789abcdef"), std::string::npos);
  EXPECT_EQ(entry.graph_path, "/cache/roadmap-" + entry.hash + ".ompl");
  EXPECT_EQ(entry.key_path, "/cache/roadmap-" + entry.hash + ".key");
  EXPECT_EQ(entry.key, roadmap_cache_key(base, field));
  EXPECT_EQ(hash_of(base), entry.hash);  // deterministic, and a fresh field hashes alike

  const std::vector<std::pair<const char*, std::function<void(Scene&)>>> changes{
      {"clearance", [](Scene& s) { s.planner.clearance = 0.06; }},
      {"seed", [](Scene& s) { s.planner.seed = 4; }},
      {"planner kind", [](Scene& s) { s.planner.kind = PlannerKind::kLazyPrm; }},
      {"planner kind prm_star", [](Scene& s) { s.planner.kind = PlannerKind::kPrmStar; }},
      {"sampler", [](Scene& s) { s.planner.sampler = SamplerKind::kGaussian; }},
      {"sampler_std_dev", [](Scene& s) { s.planner.sampler_std_dev = 0.3; }},
      {"k_nearest", [](Scene& s) { s.planner.k_nearest = 9; }},
      {"motion_resolution", [](Scene& s) { s.planner.motion_resolution = 0.021; }},
      {"initial_milestones", [](Scene& s) { s.planner.initial_milestones = 121; }},
      {"bounds max", [](Scene& s) { s.world.bounds.max.x = 1.1; }},
      {"bounds min", [](Scene& s) { s.world.bounds.min.z = -1.0000001; }},
      {"obstacle size", [](Scene& s) { s.obstacles[0].half_extents.y = 0.61; }},
      {"obstacle position", [](Scene& s) { s.obstacles[0].center.z = 0.01; }},
      {"obstacle kind", [](Scene& s) { s.obstacles[0].kind = ObstacleKind::kSphere; }},
      // A moving obstacle is out of the planner's field: the same box moving is another scene.
      {"obstacle moves",
       [](Scene& s) {
         s.obstacles[0].motion.kind = MotionKind::kLinear;
         s.obstacles[0].motion.velocity = {0, 0, 1};
       }},
      {"another obstacle",
       [](Scene& s) {
         Obstacle ball;
         ball.kind = ObstacleKind::kSphere;
         ball.center = {0.5, 0.5, 0.5};
         ball.radius = 0.1;
         s.obstacles.push_back(ball);
       }},
  };
  for (const auto& [what, change] : changes) {
    Scene changed = base;
    change(changed);
    const ObstacleField changed_field(changed.obstacles);
    const RoadmapCacheEntry e = roadmap_cache_entry("/cache", changed, changed_field);
    EXPECT_NE(e.key, entry.key) << what;
    EXPECT_NE(e.hash, entry.hash) << what;
    EXPECT_NE(e.graph_path, entry.graph_path) << what;
    EXPECT_NE(e.key_path, entry.key_path) << what;
  }

  // Settings of later growth and of the loop, not of the initial roadmap: the same entry.
  const std::vector<std::pair<const char*, std::function<void(Scene&)>>> same{
      {"max_milestones", [](Scene& s) { s.planner.max_milestones = 1234; }},
      {"shortcut", [](Scene& s) { s.planner.shortcut = !s.planner.shortcut; }},
      {"max_replans", [](Scene& s) { s.planner.max_replans = 3; }},
      {"growth_step", [](Scene& s) { s.planner.growth_step = 17; }},
      {"max_seconds", [](Scene& s) { s.planner.max_seconds = 2.5; }},
      {"scene name", [](Scene& s) { s.name = "renamed"; }},
  };
  for (const auto& [what, change] : same) {
    Scene changed = base;
    change(changed);
    EXPECT_EQ(hash_of(changed), entry.hash) << what;
  }
}

// The files of the scene's entry, stored; returns the entry.
RoadmapCacheEntry stored_entry(const TempDir& dir, const Scene& scene, const ObstacleField& field,
                               RoadmapGraph* graph_out = nullptr) {
  RoadmapCacheEntry entry = roadmap_cache_entry(dir.str(), scene, field);
  const RoadmapGraph graph = initial_graph(scene, field);
  const Result<bool> stored = store_cached_roadmap(entry, graph, scene.world.bounds);
  EXPECT_TRUE(stored.ok());
  EXPECT_EQ(load_cached_roadmap(entry, scene.world.bounds).status, CacheLookup::kHit);
  if (graph_out != nullptr) *graph_out = graph;
  return entry;
}

// A key file that names another key (one line of it different) beside a valid graph: stale,
// for every line of the key, never a hit.
TEST(RoadmapCacheTest, AKeyThatDiffersInOneLineIsStale) {
  const TempDir dir;
  const Scene scene = box_scene(PlannerKind::kLazyPrm);
  const ObstacleField field(scene.obstacles);
  const RoadmapCacheEntry entry = stored_entry(dir, scene, field);
  const std::string text = read_file(entry.key_path);
  ASSERT_EQ(text.compare(0, entry.key.size(), entry.key), 0);
  const std::string trailer = text.substr(entry.key.size());

  std::vector<std::string> lines;
  std::istringstream in(entry.key);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  ASSERT_GE(lines.size(), 10U);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    std::string other;
    for (std::size_t j = 0; j < lines.size(); ++j) other += lines[j] + (j == i ? "0" : "") + "\n";
    write_file(entry.key_path, other + trailer);
    const CachedRoadmap c = load_cached_roadmap(entry, scene.world.bounds);
    EXPECT_EQ(c.status, CacheLookup::kStale) << "line " << i << ": " << lines[i];
    EXPECT_TRUE(c.graph.milestones.empty()) << "line " << i;
    EXPECT_NE(c.note.find(entry.key_path), std::string::npos) << c.note;
  }
  // One line fewer (an older key) is stale; one line more is not a hit either.
  write_file(entry.key_path,
             entry.key.substr(0, entry.key.rfind('\n', entry.key.size() - 2) + 1) + trailer);
  EXPECT_EQ(load_cached_roadmap(entry, scene.world.bounds).status, CacheLookup::kStale);
  write_file(entry.key_path, entry.key + "extra 1\n" + trailer);
  EXPECT_NE(load_cached_roadmap(entry, scene.world.bounds).status, CacheLookup::kHit);
}

// Another scene's entry copied onto this scene's file names (what a hash collision would look
// like): the key text decides, not the file name.
TEST(RoadmapCacheTest, AnotherScenesEntryUnderThisName) {
  const TempDir dir;
  Scene mine = box_scene();
  const ObstacleField field(mine.obstacles);
  Scene theirs = mine;
  theirs.planner.seed = 4;
  const RoadmapCacheEntry their_entry = stored_entry(dir, theirs, field);
  const RoadmapCacheEntry my_entry = roadmap_cache_entry(dir.str(), mine, field);
  ASSERT_NE(my_entry.graph_path, their_entry.graph_path);
  fs::copy_file(their_entry.graph_path, my_entry.graph_path);
  fs::copy_file(their_entry.key_path, my_entry.key_path);
  const CachedRoadmap c = load_cached_roadmap(my_entry, mine.world.bounds);
  EXPECT_EQ(c.status, CacheLookup::kStale);
  EXPECT_TRUE(c.graph.milestones.empty());
}

// Damaged files: reported as unusable, with a note, an empty graph and no crash.
TEST(RoadmapCacheTest, DamagedFilesAreUnusable) {
  const TempDir dir;
  const Scene scene = box_scene(PlannerKind::kLazyPrm);
  const ObstacleField field(scene.obstacles);
  RoadmapGraph graph;
  const RoadmapCacheEntry entry = stored_entry(dir, scene, field, &graph);
  const std::string ompl = read_file(entry.graph_path);
  const std::string key_file = read_file(entry.key_path);
  ASSERT_GT(ompl.size(), 100U);
  const std::string counts = "---\nmilestones " + std::to_string(graph.milestones.size()) +
                             "\nedges " + std::to_string(graph.edges.size()) + "\ngraph " +
                             std::to_string(ompl.size()) + " ";
  ASSERT_EQ(key_file.compare(entry.key.size(), counts.size(), counts), 0);
  // The "graph SIZE HASH" line, reused by the hand-made trailers below.
  const std::size_t graph_at = key_file.find("\ngraph ", entry.key.size());
  const std::string graph_line =
      key_file.substr(graph_at + 1, key_file.find('\n', graph_at + 1) - graph_at);
  const auto restore = [&] {
    write_file(entry.graph_path, ompl);
    write_file(entry.key_path, key_file);
  };
  const auto expect_unusable = [&](const std::string& what) {
    const CachedRoadmap c = load_cached_roadmap(entry, scene.world.bounds);
    EXPECT_EQ(c.status, CacheLookup::kUnusable) << what << ": " << c.note;
    EXPECT_TRUE(c.graph.milestones.empty()) << what;
    EXPECT_TRUE(c.graph.edges.empty()) << what;
    EXPECT_FALSE(c.note.empty()) << what;
    restore();
    EXPECT_EQ(load_cached_roadmap(entry, scene.world.bounds).status, CacheLookup::kHit) << what;
  };

  // The graph file.
  write_file(entry.graph_path, ompl.substr(0, ompl.size() / 2));
  expect_unusable("truncated .ompl");
  write_file(entry.graph_path, ompl.substr(0, ompl.size() - 8));
  expect_unusable(".ompl short of its last 8 bytes");
  write_file(entry.graph_path, "this is not a PlannerData archive\n");
  expect_unusable("text .ompl");
  write_file(entry.graph_path, std::string(4096, '\xff'));
  expect_unusable("0xff .ompl");
  write_file(entry.graph_path, "");
  expect_unusable("empty .ompl");
  std::string flipped = ompl;
  flipped[flipped.size() / 2] = static_cast<char>(flipped[flipped.size() / 2] ^ 0x40);
  write_file(entry.graph_path, flipped);
  expect_unusable(".ompl of the right size with one byte changed (never parsed)");

  // The key file's trailer.
  const std::string key = entry.key;
  const std::size_t m = graph.milestones.size();
  const std::size_t e = graph.edges.size();
  const auto trailer = [&](std::size_t milestones, std::size_t edges) {
    return "---\nmilestones " + std::to_string(milestones) + "\nedges " + std::to_string(edges) +
           "\n" + graph_line + "unchecked 0\n";
  };
  write_file(entry.key_path, key + trailer(m + 1, e));
  expect_unusable("one milestone too many");
  write_file(entry.key_path, key + trailer(m, e - 1));
  expect_unusable("one edge too few");
  write_file(entry.key_path, key);
  expect_unusable("no trailer");
  write_file(entry.key_path, key + "---\nmilestones lots\n");
  expect_unusable("garbage trailer");
  write_file(entry.key_path, key_file + "trailing words\n");
  expect_unusable("words after the trailer");
  write_file(entry.key_path, key + "---\nmilestones " + std::to_string(m) + "\nedges " +
                                 std::to_string(e) + "\n" + graph_line + "unchecked " +
                                 std::to_string(e + 1) + "\n");
  expect_unusable("more unchecked edges than edges");
  write_file(entry.key_path, key + "---\nmilestones " + std::to_string(m) + "\nedges " +
                                 std::to_string(e) + "\n" + graph_line + "unchecked 2\n0 1\n");
  expect_unusable("fewer unchecked edges than the count");
}

// The trailer's unchecked edges must be edges of the graph: one naming a milestone that does not
// exist makes the entry unusable (it used to load as a hit that import_graph then refused).
TEST(RoadmapCacheTest, AnUncheckedEdgeNamingAMissingMilestoneIsUnusable) {
  const TempDir dir;
  const Scene scene = box_scene(PlannerKind::kLazyPrm);
  const ObstacleField field(scene.obstacles);
  RoadmapGraph graph;
  const RoadmapCacheEntry entry = stored_entry(dir, scene, field, &graph);
  const std::string key_file = read_file(entry.key_path);
  const std::size_t graph_at = key_file.find("\ngraph ", entry.key.size());
  ASSERT_NE(graph_at, std::string::npos);
  const std::string graph_line =
      key_file.substr(graph_at + 1, key_file.find('\n', graph_at + 1) - graph_at);
  write_file(entry.key_path,
             entry.key + "---\nmilestones " + std::to_string(graph.milestones.size()) + "\nedges " +
                 std::to_string(graph.edges.size()) + "\n" + graph_line + "unchecked 1\n0 " +
                 std::to_string(graph.milestones.size() + 100) + "\n");
  const CachedRoadmap c = load_cached_roadmap(entry, scene.world.bounds);
  EXPECT_EQ(c.status, CacheLookup::kUnusable);
}

// Scene B: scene A with one more obstacle, so B's key differs from A's.
Scene with_ball(const Scene& a, const Vec3& center, double radius) {
  Scene b = a;
  Obstacle ball;
  ball.kind = ObstacleKind::kSphere;
  ball.name = "ball";
  ball.center = center;
  ball.radius = radius;
  b.obstacles.push_back(ball);
  return b;
}

// A's roadmap stored under B's key (the key text copied from B, the trailer and graph from A):
// the files agree with each other, so only a check against B's scene can tell.
RoadmapCacheEntry forge(const TempDir& dir, const RoadmapGraph& a_graph, const Scene& b,
                        const ObstacleField& b_field) {
  const RoadmapCacheEntry entry = roadmap_cache_entry(dir.str(), b, b_field);
  EXPECT_TRUE(store_cached_roadmap(entry, a_graph, b.world.bounds).ok());
  return entry;
}

// A key forged to match another scene: every milestone inside this scene's obstacles is found.
TEST(RoadmapCacheTest, AForgedKeyIsCheckedAgainstTheScene) {
  const TempDir dir;
  const Scene a = box_scene();
  const ObstacleField a_field(a.obstacles);
  const RoadmapGraph a_graph = initial_graph(a, a_field);
  // A big ball on the start side: many of A's milestones are inside it.
  const Scene b = with_ball(a, {-0.6, 0.0, 0.0}, 0.35);
  const ObstacleField b_field(b.obstacles);
  const RoadmapCacheEntry forged = forge(dir, a_graph, b, b_field);
  ASSERT_EQ(load_cached_roadmap(forged, b.world.bounds).status, CacheLookup::kHit)
      << "the files alone cannot tell";
  const Roadmap b_roadmap = make_scene_roadmap(b, b_field);
  const CachedRoadmap c = load_cached_roadmap(forged, b_roadmap);
  EXPECT_EQ(c.status, CacheLookup::kUnusable);
  EXPECT_TRUE(c.graph.milestones.empty());
  EXPECT_NE(c.note.find(forged.key_path + ": milestone "), std::string::npos) << c.note;
  EXPECT_NE(c.note.find("not clear of this scene's obstacles"), std::string::npos) << c.note;
  // The true scene's own entry is a hit, the same graph bit for bit.
  const RoadmapCacheEntry own = roadmap_cache_entry(dir.str(), a, a_field);
  ASSERT_TRUE(store_cached_roadmap(own, a_graph, a.world.bounds).ok());
  const CachedRoadmap hit = load_cached_roadmap(own, make_scene_roadmap(a, a_field));
  ASSERT_EQ(hit.status, CacheLookup::kHit) << hit.note;
  expect_same_graph(hit.graph, a_graph);
}

// Every milestone clear, but one edge through a small ball of this scene: every checked edge's
// motion is validated too (not a sample), so the entry is unusable. A milestone moved out of the
// bounds or to NaN is refused as well.
TEST(RoadmapCacheTest, AForgedEntryWithOneBadEdgeOrMilestoneIsUnusable) {
  const TempDir dir;
  const Scene a = box_scene();
  const ObstacleField a_field(a.obstacles);
  const RoadmapGraph a_graph = initial_graph(a, a_field);
  std::optional<Scene> b;
  for (const RoadmapEdge& e : a_graph.edges) {
    const Vec3 p = a_graph.milestones[static_cast<std::size_t>(e.a)];
    const Vec3 q = a_graph.milestones[static_cast<std::size_t>(e.b)];
    if (norm(q - p) < 0.2) continue;
    const Vec3 mid = 0.5 * (p + q);
    const double radius = 0.02;
    const bool clear = std::all_of(
        a_graph.milestones.begin(), a_graph.milestones.end(),
        [&](const Vec3& m) { return norm(m - mid) > radius + a.planner.clearance + 0.01; });
    if (clear) {
      b = with_ball(a, mid, radius);
      break;
    }
  }
  ASSERT_TRUE(b.has_value()) << "no long edge with clear space around its middle";
  const ObstacleField b_field(b->obstacles);
  const RoadmapCacheEntry forged = forge(dir, a_graph, *b, b_field);
  const Roadmap b_roadmap = make_scene_roadmap(*b, b_field);
  const CachedRoadmap c = load_cached_roadmap(forged, b_roadmap);
  EXPECT_EQ(c.status, CacheLookup::kUnusable);
  EXPECT_NE(c.note.find("crosses this scene's obstacles"), std::string::npos) << c.note;

  const Roadmap a_roadmap = make_scene_roadmap(a, a_field);
  for (const Vec3& bad : {Vec3{1.5, 0.0, 0.0}, Vec3{std::nan(""), 0.0, 0.0}}) {
    RoadmapGraph moved = a_graph;
    moved.milestones[3] = bad;
    EXPECT_NE(cached_roadmap_problem(moved, a_roadmap).find("milestone 3 "), std::string::npos);
  }
  RoadmapGraph dangling = a_graph;
  dangling.edges.push_back({0, static_cast<MilestoneId>(a_graph.milestones.size())});
  EXPECT_EQ(cached_roadmap_problem(dangling, a_roadmap),
            "an edge names a milestone that does not exist");
  EXPECT_EQ(cached_roadmap_problem(a_graph, a_roadmap), "");
}

// 64-bit FNV-1a as the cache writes it (the trailer's graph hash).
std::string fnv_hex(const std::string& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}

// Files that ask for huge allocations: a forged .ompl whose hash the key file records (a state
// vector claiming 16 GiB: boost would allocate it), counts of 10^15, a key file past 64 MiB.
// Nothing huge is allocated (this test runs under the 4 GiB address-space cap of the sanitizer
// jobs too): the .ompl is never parsed (the roadmap is the key file's text), and each of the
// others is unusable with a note, at once.
TEST(RoadmapCacheTest, HugeCountsAndForgedArchivesAllocateNothing) {
  const TempDir dir;
  const Scene scene = box_scene();
  const ObstacleField field(scene.obstacles);
  RoadmapGraph graph;
  const RoadmapCacheEntry entry = stored_entry(dir, scene, field, &graph);
  const std::string ompl = read_file(entry.graph_path);
  const std::string key_file = read_file(entry.key_path);
  const auto expect_unusable = [&](const std::string& what) {
    const CachedRoadmap c = load_cached_roadmap(entry, make_scene_roadmap(scene, field));
    EXPECT_EQ(c.status, CacheLookup::kUnusable) << what << ": " << c.note;
    EXPECT_TRUE(c.graph.milestones.empty()) << what;
    EXPECT_NE(c.note.find(dir.str()), std::string::npos) << what << ": " << c.note;
    write_file(entry.graph_path, ompl);
    write_file(entry.key_path, key_file);
  };

  // The state vector's 8-byte length (24: three doubles) made 2^34, the hash recomputed.
  std::string length(8, '\0');
  length[0] = 24;
  const std::size_t at = ompl.find(length);
  ASSERT_NE(at, std::string::npos);
  std::string forged = ompl;
  forged.replace(at, 8, std::string("\0\0\0\0\4\0\0\0", 8));
  write_file(entry.graph_path, forged);
  std::string forged_key = key_file;
  const std::string old_hash = fnv_hex(ompl);
  ASSERT_NE(forged_key.find(old_hash), std::string::npos);
  forged_key.replace(forged_key.find(old_hash), old_hash.size(), fnv_hex(forged));
  write_file(entry.key_path, forged_key);
  const CachedRoadmap never_parsed = load_cached_roadmap(entry, make_scene_roadmap(scene, field));
  ASSERT_EQ(never_parsed.status, CacheLookup::kHit) << never_parsed.note;
  expect_same_graph(never_parsed.graph, graph);
  write_file(entry.graph_path, ompl);
  write_file(entry.key_path, key_file);

  const auto replace_count = [&](const std::string& line, const std::string& count) {
    std::string text = key_file;
    const std::size_t from = text.find("\n" + line + " ", entry.key.size());
    EXPECT_NE(from, std::string::npos) << line;
    const std::size_t end = text.find('\n', from + 1);
    return text.replace(from + 1, end - from - 1, line + " " + count);
  };
  write_file(entry.key_path, replace_count("milestones", "1000000000000000"));
  expect_unusable("10^15 milestones");
  write_file(entry.key_path, replace_count("edges", "1000000000000000"));
  expect_unusable("10^15 edges");
  write_file(entry.key_path, replace_count("unchecked", "1000000000000000"));
  expect_unusable("10^15 unchecked edges");
  write_file(entry.key_path, key_file.substr(0, key_file.size() - 20));
  expect_unusable("a key file cut in its graph lines");
  write_file(entry.key_path, key_file);
  fs::resize_file(entry.key_path, (std::uintmax_t{64} << 20) + 1);  // sparse: fast
  expect_unusable("a key file past 64 MiB");
}

// A folder that cannot be created: the error names it, and nothing is written.
TEST(RoadmapCacheTest, StoreIntoAnUncreatableFolderNamesThePath) {
  const TempDir dir;
  const Scene scene = box_scene();
  const ObstacleField field(scene.obstacles);
  const RoadmapGraph graph = initial_graph(scene, field);
  const fs::path file = dir.path() / "a_file";
  write_file(file.string(), "not a folder\n");
  for (const fs::path& bad : {file / "cache", file}) {
    const RoadmapCacheEntry entry = roadmap_cache_entry(bad.string(), scene, field);
    const Result<bool> r = store_cached_roadmap(entry, graph, scene.world.bounds);
    ASSERT_FALSE(r.ok()) << bad;
    ASSERT_FALSE(r.diagnostics().empty());
    EXPECT_EQ(r.diagnostics()[0].where.file, bad.string());
    EXPECT_NE(r.diagnostics()[0].to_string().find(bad.string()), std::string::npos)
        << r.diagnostics()[0].to_string();
    EXPECT_EQ(load_cached_roadmap(entry, scene.world.bounds).status, CacheLookup::kMiss);
  }
  EXPECT_EQ(read_file(file.string()), "not a folder\n");
}

// The graph file's name taken by a folder: the error names the graph file, and no key file is
// written (a key file never names an incomplete graph).
TEST(RoadmapCacheTest, StoreReportsAnUnwritableGraphFile) {
  const TempDir dir;
  const Scene scene = box_scene();
  const ObstacleField field(scene.obstacles);
  const RoadmapCacheEntry entry = roadmap_cache_entry(dir.str(), scene, field);
  fs::create_directories(fs::path(entry.graph_path) / "occupied");
  const Result<bool> r =
      store_cached_roadmap(entry, initial_graph(scene, field), scene.world.bounds);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.diagnostics()[0].where.file, entry.graph_path);
  EXPECT_FALSE(fs::exists(entry.key_path));
  EXPECT_EQ(load_cached_roadmap(entry, scene.world.bounds).status, CacheLookup::kMiss);
}

}  // namespace
}  // namespace softplan
