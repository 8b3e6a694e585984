// The narrow-passage targets, statistically over fixed seeds 1..N (N = 20 on the release
// build, 3 under the sanitizers, where the same code paths matter and the statistics do not):
// the shipped scenes with their 642-node balls, native backend, each scene's own settings.
//   plate_hole_fits     a ball that fits the hole          every seed reaches the goal
//   plate_hole_squeeze  a ball 20% larger than the hole     every seed reaches the goal
//   bug_trap            out of a room through a tunnel      >= 95% of the seeds reach the goal
//   plate_hole_sealed   the hole closed                     every seed: roadmap_budget
//   plate_hole_too_big  a ball 2.5x the hole                every seed: no_safe_path
// Planning seconds per scene are a benchmark (`softplan bench`, docs/performance.md), not
// asserted here.

#include <gtest/gtest.h>

#include <string>

#include "run/report_names.hpp"
#include "run/run_test_support.hpp"
#include "softplan/scene/scene_loader.hpp"

#ifndef SOFTPLAN_STAT_SEEDS
#define SOFTPLAN_STAT_SEEDS 20
#endif

namespace softplan::run {
namespace {

constexpr int kSeeds = SOFTPLAN_STAT_SEEDS;

struct Target {
  const char* scene;
  RunOutcome outcome;
  int min_hits_of_20;  // seeds with `outcome`, scaled to kSeeds (rounded up)
};

void PrintTo(const Target& t, std::ostream* os) { *os << t.scene; }

class NarrowPassage : public testing::TestWithParam<Target> {};

TEST_P(NarrowPassage, OutcomeOverFixedSeeds) {
  const Target& target = GetParam();
  Result<Scene> loaded =
      load_scene(std::string(SOFTPLAN_SOURCE_DIR) + "/scenes/" + target.scene + ".yaml");
  ASSERT_TRUE(loaded.ok());
  int hits = 0;
  std::string misses;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    RunOverrides overrides;
    overrides.seed = static_cast<unsigned>(seed);
    RunContext context = test::make_context(loaded.value(), overrides);
    const RunResult r = run_planning(context);
    if (r.outcome == target.outcome) {
      ++hits;
    } else {
      misses += "\n  seed " + std::to_string(seed) + ": " +
                std::string(kRunOutcomes.name(r.outcome)) + " (" + r.message + ")";
    }
    // Whatever the verdict, a failed run says why, with counts that add up.
    if (!r.success()) {
      ASSERT_TRUE(r.failure.has_value()) << r.message;
      EXPECT_EQ(r.failure->removed_strain + r.failure->removed_volume + r.failure->removed_stall,
                static_cast<int>(r.planning->removed_edges.size()));
    }
  }
  const int needed = (target.min_hits_of_20 * kSeeds + 19) / 20;
  EXPECT_GE(hits, needed) << target.scene << ": " << hits << " of " << kSeeds << " seeds ended "
                          << kRunOutcomes.name(target.outcome) << misses;
}

INSTANTIATE_TEST_SUITE_P(
    Scenes, NarrowPassage,
    testing::Values(Target{"plate_hole_fits", RunOutcome::kSuccess, 20},
                    Target{"plate_hole_squeeze", RunOutcome::kSuccess, 20},
                    Target{"bug_trap", RunOutcome::kSuccess, 19},
                    Target{"plate_hole_sealed", RunOutcome::kRoadmapBudget, 20},
                    Target{"plate_hole_too_big", RunOutcome::kNoSafePath, 20}),
    [](const testing::TestParamInfo<Target>& param) { return std::string(param.param.scene); });

}  // namespace
}  // namespace softplan::run
