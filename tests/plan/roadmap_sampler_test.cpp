// The valid-state samplers (RoadmapConfig::sampler) as the roadmap uses them: every sampler only
// yields valid milestones inside the bounds, is deterministic per seed, and (after reseed) does
// not depend on the roadmap it grows; the narrow-passage samplers put their milestones where the
// obstacles are.

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "plan/roadmap.hpp"
#include "plan/roadmap_test_support.hpp"
#include "scene/scene_enums.hpp"

namespace softplan {
namespace {

// Signed distance from p to the box [lo, hi] (negative inside).
double box_signed_distance(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  const Vec3 c = 0.5 * (lo + hi);
  const Vec3 h = 0.5 * (hi - lo);
  const Vec3 q{std::abs(p.x - c.x) - h.x, std::abs(p.y - c.y) - h.y, std::abs(p.z - c.z) - h.z};
  const double inside = std::min(std::max({q.x, q.y, q.z}), 0.0);
  return norm(component_max(q, Vec3{})) + inside;
}

// The slab |x| < 0.1 across the whole world, with a square hole |y|, |z| < 0.3 through it: four
// boxes. Validity keeps `clearance` from the slab. The bounds are deliberately not a cube, so a
// sampler that mixed up the axes would leave them.
struct HoleSlab {
  double hole_half = 0.3;
  double clearance = 0.05;

  [[nodiscard]] double distance(const Vec3& p) const {
    const double h = hole_half;
    const double big = 10.0;
    const Vec3 boxes[4][2] = {{{-0.1, h, -big}, {0.1, big, big}},
                              {{-0.1, -big, -big}, {0.1, -h, big}},
                              {{-0.1, -h, h}, {0.1, h, big}},
                              {{-0.1, -h, -big}, {0.1, h, -h}}};
    double d = big;
    for (const auto& box : boxes) d = std::min(d, box_signed_distance(p, box[0], box[1]));
    return d;
  }
  [[nodiscard]] bool valid(const Vec3& p) const { return distance(p) >= clearance; }
};

const Aabb kBounds{{-1.0, -0.9, -0.8}, {1.1, 0.9, 0.8}};

bool in_bounds(const Vec3& p) {
  return p.x >= kBounds.min.x && p.y >= kBounds.min.y && p.z >= kBounds.min.z &&
         p.x <= kBounds.max.x && p.y <= kBounds.max.y && p.z <= kBounds.max.z;
}

RoadmapConfig slab_config(SamplerKind sampler, unsigned seed) {
  const HoleSlab slab;
  RoadmapConfig config;
  config.kind = PlannerKind::kPrm;
  config.bounds = kBounds;
  config.sampler = sampler;
  // What roadmap_config derives for this clearance: max(2·clearance, 4·motion_resolution).
  config.sampler_std_dev = 0.1;
  config.clearance = [slab](const Vec3& p) { return slab.distance(p); };
  config.k_nearest = 8;
  config.motion_resolution = 0.02;
  config.seed = seed;
  return config;
}

Roadmap slab_roadmap(SamplerKind sampler, unsigned seed) {
  const HoleSlab slab;
  return Roadmap(slab_config(sampler, seed), [slab](const Vec3& p) { return slab.valid(p); });
}

using test::same_bits;
using test::same_edges;

class SamplerTest : public ::testing::TestWithParam<SamplerKind> {};

// Whatever the sampler proposes, grow() keeps only states the predicate accepts, inside the
// (non-cubic) bounds. The bridge test finds few bridges within its budget of 1601 sampler calls
// (15 of the 150 asked for with seed 2), so only "some" is asserted for it.
TEST_P(SamplerTest, MilestonesAreValidAndInsideTheBounds) {
  const HoleSlab slab;
  Roadmap roadmap = slab_roadmap(GetParam(), 2);
  const int added = roadmap.grow(150);
  EXPECT_GT(added, 0);
  if (GetParam() != SamplerKind::kBridgeTest) {
    EXPECT_EQ(added, 150);
  }
  EXPECT_EQ(roadmap.milestone_count(), static_cast<std::size_t>(added));
  for (const Vec3& p : roadmap.milestones()) {
    EXPECT_TRUE(in_bounds(p)) << p.x << " " << p.y << " " << p.z;
    EXPECT_TRUE(slab.valid(p)) << p.x << " " << p.y << " " << p.z;
  }
}

// The same seed gives the same roadmap bit for bit (the cache and the reports rely on it); a
// different seed gives a different one (so the seed is really used by this sampler).
TEST_P(SamplerTest, SameSeedGivesBitwiseTheSameMilestones) {
  Roadmap a = slab_roadmap(GetParam(), 5);
  a.grow(80);
  Roadmap b = slab_roadmap(GetParam(), 5);
  b.grow(80);
  Roadmap c = slab_roadmap(GetParam(), 6);
  c.grow(80);
  ASSERT_GT(a.milestone_count(), 2U);
  EXPECT_TRUE(same_bits(a.milestones(), b.milestones()));
  EXPECT_TRUE(same_edges(a.edges(), b.edges()));
  EXPECT_FALSE(same_bits(a.milestones(), c.milestones()));
}

// After reseed, the milestones a sampler proposes depend on the seed only, not on the roadmap
// so far: two roadmaps of different seeds and sizes, reseeded alike, add the same new milestones.
TEST_P(SamplerTest, ReseededGrowthDoesNotDependOnTheHistory) {
  Roadmap a = slab_roadmap(GetParam(), 3);
  a.grow(40);
  Roadmap b = slab_roadmap(GetParam(), 4);
  b.grow(70);
  const std::size_t na = a.milestone_count();
  const std::size_t nb = b.milestone_count();
  // 60 asked for: the bridge test finds about 1 in 100 of its sampler calls (grow(30) makes
  // 401 of them), so fewer could leave nothing to compare for some seeds.
  a.reseed(9);
  const int added_a = a.grow(60);
  b.reseed(9);
  const int added_b = b.grow(60);
  ASSERT_GT(added_a, 0);
  ASSERT_EQ(added_a, added_b);
  const std::vector<Vec3> ma = a.milestones();
  const std::vector<Vec3> mb = b.milestones();
  const std::vector<Vec3> tail_a(ma.begin() + static_cast<std::ptrdiff_t>(na), ma.end());
  const std::vector<Vec3> tail_b(mb.begin() + static_cast<std::ptrdiff_t>(nb), mb.end());
  EXPECT_TRUE(same_bits(tail_a, tail_b));
}

INSTANTIATE_TEST_SUITE_P(AllSamplers, SamplerTest,
                         ::testing::Values(SamplerKind::kUniform, SamplerKind::kGaussian,
                                           SamplerKind::kObstacleBased, SamplerKind::kBridgeTest,
                                           SamplerKind::kMaxClearance),
                         [](const auto& param_info) {
                           return std::string(kSamplerKinds.name(param_info.param));
                         });

struct Spread {
  int milestones = 0;
  int near_wall = 0;  // within 0.15 m of the slab (0.1 m beyond the clearance band)
  double mean_distance = 0.0;
  [[nodiscard]] double near_fraction() const {
    return milestones > 0 ? static_cast<double>(near_wall) / milestones : 0.0;
  }
};

// Milestones of grow(300) pooled over seeds 1..3.
Spread spread(SamplerKind sampler) {
  const HoleSlab slab;
  Spread s;
  double sum = 0.0;
  for (unsigned seed = 1; seed <= 3; ++seed) {
    Roadmap roadmap = slab_roadmap(sampler, seed);
    roadmap.grow(300);
    for (const Vec3& p : roadmap.milestones()) {
      const double d = slab.distance(p);
      ++s.milestones;
      if (d < 0.15) ++s.near_wall;
      sum += d;
    }
  }
  s.mean_distance = s.milestones > 0 ? sum / s.milestones : 0.0;
  return s;
}

// The narrow-passage samplers put their milestones at the slab and in its hole, where a uniform
// roadmap is thin. Measured (grow(300), seeds 1..3 pooled, spread 0.1 m): fraction within
// 0.15 m of the slab: uniform 0.12 (of 900), gaussian 0.80 (of 900), obstacle_based 0.52
// (of 900), bridge_test 1.00 (of 75: a bridge needs both ends in the slab band and its middle
// in the hole, so it gives up at the call budget). Mean distance from the slab: uniform 0.50 m,
// max_clearance 0.77 m. The bounds below leave wide margins.
TEST(SamplerSpreadTest, NarrowPassageSamplersConcentrateAtTheWall) {
  const Spread uniform = spread(SamplerKind::kUniform);
  const Spread gaussian = spread(SamplerKind::kGaussian);
  const Spread obstacle = spread(SamplerKind::kObstacleBased);
  const Spread bridge = spread(SamplerKind::kBridgeTest);
  const Spread clear = spread(SamplerKind::kMaxClearance);
  ASSERT_EQ(uniform.milestones, 900);
  ASSERT_GE(bridge.milestones, 30);  // enough for a fraction to mean something
  EXPECT_LT(uniform.near_fraction(), 0.2);
  EXPECT_GT(gaussian.near_fraction(), 0.5);
  EXPECT_GT(obstacle.near_fraction(), 0.3);
  EXPECT_GT(bridge.near_fraction(), 0.8);
  EXPECT_GT(bridge.near_fraction(), 4.0 * uniform.near_fraction());
  EXPECT_GT(gaussian.near_fraction(), 3.0 * uniform.near_fraction());
  // max_clearance goes the other way: it uses RoadmapConfig::clearance to move away from the slab
  // (without that function it would be uniform).
  EXPECT_GT(clear.mean_distance, uniform.mean_distance + 0.15);
}

// A bridge is a valid midpoint of two invalid states. Both ends lie in the band |x| < 0.15 (the
// only invalid region: the sampler clamps to the bounds), so every bridge_test milestone lies in
// the hole's tunnel: |x| < 0.15 and |y|, |z| < hole_half (a valid point with |x| < 0.15 is in the
// hole, whose corners the clearance rounds off).
TEST(SamplerSpreadTest, BridgeTestMilestonesLieInTheHole) {
  const HoleSlab slab;
  Roadmap roadmap = slab_roadmap(SamplerKind::kBridgeTest, 4);
  roadmap.grow(200);
  ASSERT_GT(roadmap.milestone_count(), 5U);
  for (const Vec3& p : roadmap.milestones()) {
    EXPECT_LT(std::abs(p.x), 0.1 + slab.clearance) << p.x << " " << p.y << " " << p.z;
    EXPECT_LT(std::abs(p.y), slab.hole_half) << p.x << " " << p.y << " " << p.z;
    EXPECT_LT(std::abs(p.z), slab.hole_half) << p.x << " " << p.y << " " << p.z;
  }
}

}  // namespace
}  // namespace softplan
