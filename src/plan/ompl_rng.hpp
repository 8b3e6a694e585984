#pragma once
// Internal to src/plan: every plan owns its randomness. Include only from a translation unit that
// includes OMPL.
//
// OMPL gives each object that draws random numbers its own ompl::RNG, seeded at construction
// from one process-wide seed sequence (ompl::RNG::setSeed). Seeding that sequence per plan makes
// a plan's numbers depend on what every other thread constructs meanwhile, so instead each RNG a
// plan uses is given a seed of its own, derived from the plan's seed and the RNG's role
// (RunSeeds), before it draws anything:
//   state samplers      every sampler of a plan's space comes from seeded_state_samplers (the
//                       valid-state samplers, PRM's, RRTConnect's, RRT/SST/KPIECE's, a
//                       projection's bounds estimate all ask the space for theirs);
//   control samplers    kinodynamic.cpp's allocator on the control space (the planners and
//                       SimpleDirectedControlSampler ask the control space for theirs);
//   nearest neighbours  SeededGnat: OMPL's default structure picks its first pivot at random;
//   planners            each planner's own rng_ (goal bias, KPIECE's cell choice) is seeded in a
//                       thin subclass (roadmap.cpp, kinodynamic.cpp).
// OMPL's RNG() constructor still takes one number from the process-wide sequence (under OMPL's
// mutex) before the seed is replaced; no number is drawn from it before setLocalSeed, so nothing
// a plan computes depends on that sequence.

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/datastructures/NearestNeighborsGNATNoThreadSafety.h>
#include <ompl/util/RandomNumbers.h>

#include <array>
#include <cstdint>
#include <memory>

namespace softplan::detail {

// SplitMix64's finaliser: consecutive inputs give unrelated outputs.
constexpr std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30U)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27U)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31U);
}

// What a seed is for. Each role has its own stream, so that adding an object of one role does
// not shift the seeds of the others.
enum class RngRole : std::uint8_t {
  kStateSampler,
  kControlSampler,
  kNearestNeighbors,
  kPlanner,
  kCount
};

// The seeds of one plan's OMPL objects: the n-th object of a role gets the n-th seed of that
// role's stream. Owned by one plan and used from the thread that runs it.
class RunSeeds {
 public:
  explicit RunSeeds(unsigned seed) { restart(seed, 0U); }

  // Starts over from `seed` in generation `generation` (Roadmap::reseed uses 1, so that a reseed
  // with the constructor's seed does not replay the constructor's samples).
  void restart(unsigned seed, unsigned generation) {
    base_ = splitmix64(splitmix64(seed) ^ (0x5eed0000ULL + generation));
    issued_.fill(0U);
  }

  std::uint_fast32_t next(RngRole role) {
    const auto r = static_cast<std::size_t>(role);
    const std::uint64_t stream = splitmix64(base_ ^ (0xa5a5a5a5ULL * (r + 1U)));
    return static_cast<std::uint32_t>(splitmix64(stream + issued_[r]++) >> 32U);
  }

 private:
  std::uint64_t base_ = 0;
  std::array<std::uint64_t, static_cast<std::size_t>(RngRole::kCount)> issued_{};
};

// ompl::base::RealVectorStateSampler with a seed of its own.
class SeededRealVectorSampler final : public ompl::base::RealVectorStateSampler {
 public:
  SeededRealVectorSampler(const ompl::base::StateSpace* space, std::uint_fast32_t seed)
      : ompl::base::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

// For StateSpace::setStateSamplerAllocator of a RealVectorStateSpace (or a subclass).
inline ompl::base::StateSamplerAllocator seeded_state_samplers(std::shared_ptr<RunSeeds> seeds) {
  return [seeds = std::move(seeds)](const ompl::base::StateSpace* space) {
    return std::make_shared<SeededRealVectorSampler>(space, seeds->next(RngRole::kStateSampler));
  };
}

// OMPL's default nearest-neighbour structure for these planners (SelfConfig picks
// NearestNeighborsGNATNoThreadSafety for a metric space), with its pivot selector's generator
// seeded. GreedyKCenters keeps that generator protected and GNAT keeps the selector protected,
// so it is reached through a pointer to member formed in a class derived from GreedyKCenters
// (which the access rules allow).
template <typename T>
class SeededGnat final : public ompl::NearestNeighborsGNATNoThreadSafety<T> {
 public:
  explicit SeededGnat(std::uint_fast32_t seed) {
    KCentersRng::of(this->pivotSelector_).setLocalSeed(seed);
  }

 private:
  struct KCentersRng : ompl::GreedyKCenters<T> {
    static ompl::RNG& of(ompl::GreedyKCenters<T>& centers) { return centers.*(&KCentersRng::rng_); }
  };
};

}  // namespace softplan::detail
