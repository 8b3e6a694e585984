#pragma once
// Internal to src/plan: seeding OMPL. Include only from a translation unit that includes OMPL.

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

namespace softplan::detail {

// OMPL's generator refuses 0.
inline std::uint_fast32_t ompl_seed(unsigned seed) { return seed == 0U ? 0x9e3779b9U : seed; }

// Seeds OMPL's process-wide seed sequence: every sampler, planner and nearest-neighbour structure
// constructed after this draws its seed from it (docs/planning.md, "OMPL facts").
inline void seed_ompl(unsigned seed) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);  // re-seeding logs an error otherwise
  ompl::RNG::setSeed(ompl_seed(seed));
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
}

}  // namespace softplan::detail
