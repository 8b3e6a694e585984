#include "sim/worker_pool.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <numeric>
#include <vector>

namespace softplan {
namespace {

// A sum whose rounding depends on the order of its terms: each block sums its own range in
// index order, the blocks' partial sums are added in block order.
double blocked_sum(WorkerPool* pool, const std::vector<double>& values, std::size_t block_size) {
  std::vector<double> partial(block_count(values.size(), block_size), 0.0);
  parallel_blocks(pool, values.size(), block_size, [&](std::size_t begin, std::size_t end) {
    double s = 0.0;
    for (std::size_t i = begin; i < end; ++i) s += values[i];
    partial[begin / block_size] = s;
  });
  return std::accumulate(partial.begin(), partial.end(), 0.0);
}

TEST(WorkerPool, EveryBlockRunsOnceAtAnyThreadCount) {
  for (const int threads : {1, 2, 3, 8}) {
    WorkerPool pool(threads);
    EXPECT_EQ(pool.threads(), threads);
    for (int repeat = 0; repeat < 50; ++repeat) {
      std::vector<std::atomic<int>> calls(97);
      pool.run(calls.size(), [&](std::size_t b) { calls[b].fetch_add(1); });
      for (const std::atomic<int>& c : calls) ASSERT_EQ(c.load(), 1) << threads << " threads";
    }
  }
}

TEST(WorkerPool, BlockedSumIsBitIdenticalAtAnyThreadCount) {
  std::vector<double> values(10'001);
  // Terms of very different size, so that another order would round differently.
  for (std::size_t i = 0; i < values.size(); ++i) {
    values[i] = (i % 7 == 0 ? 1e8 : 1e-3) * (1.0 + 1e-9 * static_cast<double>(i));
  }
  const double serial = blocked_sum(nullptr, values, 256);
  for (const int threads : {1, 2, 4}) {
    WorkerPool pool(threads);
    for (int repeat = 0; repeat < 20; ++repeat) {
      ASSERT_EQ(blocked_sum(&pool, values, 256), serial) << threads << " threads";
    }
  }
}

TEST(WorkerPool, BlockRangesCoverTheCountExactly) {
  EXPECT_EQ(block_count(0, 64), 0U);
  EXPECT_EQ(block_count(64, 64), 1U);
  EXPECT_EQ(block_count(65, 64), 2U);
  const BlockRange last = block_range(1, 65, 64);
  EXPECT_EQ(last.begin, 64U);
  EXPECT_EQ(last.end, 65U);
}

TEST(WorkerPool, AutoPicksOneThreadForSmallBodiesAndKeepsARequest) {
  EXPECT_EQ(resolve_threads(0, 642), 1);
  EXPECT_EQ(resolve_threads(3, 642), 3);
  EXPECT_GE(resolve_threads(0, 10'242), 1);
  EXPECT_LE(resolve_threads(0, 10'242), kMaxAutoThreads);
}

}  // namespace
}  // namespace softplan
