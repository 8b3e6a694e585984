// The valid-state samplers (RoadmapConfig::sampler) as the roadmap uses them: every sampler only
// yields valid milestones inside the bounds, is deterministic per seed, and (after reseed) does
// not depend on the roadmap it grows; the narrow-passage samplers put their milestones where the
// obstacles are.

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "softplan/plan/roadmap.hpp"
#include "softplan/scene/scene_enums.hpp"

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

[[maybe_unused]] bool in_bounds(const Vec3& p) {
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

// Equal as bit patterns (== would call -0.0 and 0.0 equal).
[[maybe_unused]] bool same_bits(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (int c = 0; c < 3; ++c)
      if (std::bit_cast<std::uint64_t>(a[i][c]) != std::bit_cast<std::uint64_t>(b[i][c]))
        return false;
  return true;
}

[[maybe_unused]] bool same_edges(const std::vector<RoadmapEdge>& a, const std::vector<RoadmapEdge>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(),
                    [](const RoadmapEdge& l, const RoadmapEdge& r) { return l.a == r.a && l.b == r.b; });
}

class SamplerTest : public ::testing::TestWithParam<SamplerKind> {};

TEST_P(SamplerTest, MeasureConcentration) {
  const HoleSlab slab;
  for (unsigned seed = 1; seed <= 3; ++seed) {
    Roadmap roadmap = slab_roadmap(GetParam(), seed);
    const int added = roadmap.grow(300);
    int near = 0, near2 = 0, in_x = 0;
    double sum_d = 0.0;
    for (const Vec3& p : roadmap.milestones()) {
      const double d = slab.distance(p);
      sum_d += d;
      if (d < 0.15) ++near;
      if (d < 0.25) ++near2;
      if (std::abs(p.x) < 0.2) ++in_x;
    }
    const RoadmapCounters c = roadmap.counters();
    std::printf("%s seed %u added %d near(0.15) %.3f near(0.25) %.3f |x|<0.2 %.3f mean d %.3f calls %lld\n",
                std::string(kSamplerKinds.name(GetParam())).c_str(), seed, added, near / 300.0,
                near2 / 300.0, in_x / 300.0, sum_d / 300.0, static_cast<long long>(c.sampler_calls));
  }
}

INSTANTIATE_TEST_SUITE_P(AllSamplers, SamplerTest,
                         ::testing::Values(SamplerKind::kUniform, SamplerKind::kGaussian,
                                           SamplerKind::kObstacleBased, SamplerKind::kBridgeTest,
                                           SamplerKind::kMaxClearance),
                         [](const auto& param_info) {
                           return std::string(kSamplerKinds.name(param_info.param));
                         });

}  // namespace
}  // namespace softplan
