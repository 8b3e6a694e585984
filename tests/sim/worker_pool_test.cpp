#include "sim/worker_pool.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <memory>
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

// A soft world steps each body on its pool, and each body's stages use that body's own pool:
// pools nest, and every inner block still runs exactly once.
TEST(WorkerPool, NestedPoolsRunEveryInnerBlockOnce) {
  constexpr std::size_t kBodies = 3;
  constexpr std::size_t kBlocks = 41;
  WorkerPool outer(2);
  std::vector<std::unique_ptr<WorkerPool>> inner;
  for (std::size_t b = 0; b < kBodies; ++b) inner.push_back(std::make_unique<WorkerPool>(2));
  std::vector<std::vector<std::atomic<int>>> calls(kBodies);
  for (auto& c : calls) c = std::vector<std::atomic<int>>(kBlocks);
  for (int repeat = 0; repeat < 20; ++repeat) {
    outer.run(kBodies, [&](std::size_t b) {
      inner[b]->run(kBlocks, [&](std::size_t k) { calls[b][k].fetch_add(1); });
    });
  }
  for (const auto& body : calls)
    for (const std::atomic<int>& c : body) ASSERT_EQ(c.load(), 20);
}

// One thread (or no pool) is the serial loop: blocks in order, on the calling thread.
TEST(WorkerPool, OneThreadRunsTheBlocksInOrder) {
  WorkerPool pool(1);
  for (WorkerPool* p : {static_cast<WorkerPool*>(nullptr), &pool}) {
    std::vector<std::size_t> begins;
    parallel_blocks(p, 1000, 300, [&](std::size_t begin, std::size_t end) {
      EXPECT_EQ(end, std::min<std::size_t>(begin + 300, 1000));
      begins.push_back(begin);
    });
    EXPECT_EQ(begins, (std::vector<std::size_t>{0, 300, 600, 900}));
  }
}

TEST(WorkerPool, AutoPicksOneThreadAndARequestIsKept) {
  // auto: one thread at every size, where threads were measured not to pay.
  EXPECT_EQ(resolve_threads(0, 162), 1);
  EXPECT_EQ(resolve_threads(0, 10'242), 1);
  EXPECT_EQ(resolve_threads(0, 163'842), 1);
  EXPECT_EQ(resolve_threads(3, 642), 3);
  EXPECT_EQ(resolve_threads(1, 100'000), 1);  // a request is kept whatever the size
}

}  // namespace
}  // namespace softplan
