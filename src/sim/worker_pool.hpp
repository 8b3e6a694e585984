#pragma once
// The threads one simulator steps with (simulation.threads). A kernel splits its work into fixed
// blocks whose bounds depend on the data's size alone, never on the thread count, and each block
// writes outputs no other block writes (or partial results that are then combined in block
// order): the result is then bit-identical at any thread count (docs/performance.md, "Threads").
// One pool per simulator: no process-wide state; a pool is used by one thread at a time.

#include <condition_variable>
#include <cstddef>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace softplan {

class WorkerPool {
 public:
  // `threads` ≥ 1 in all (the calling thread is one of them); 1 starts no thread.
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  [[nodiscard]] int threads() const { return static_cast<int>(workers_.size()) + 1; }

  // Calls task(b) once for every b in [0, blocks), spread over the threads, and returns when all
  // have returned. Which thread runs which block is not fixed: a task must not depend on it.
  void run(std::size_t blocks, const std::function<void(std::size_t)>& task);

 private:
  void work_loop();
  void drain(std::unique_lock<std::mutex>& lock);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  const std::function<void(std::size_t)>* task_ = nullptr;
  std::size_t blocks_ = 0;
  std::size_t next_block_ = 0;
  std::size_t unfinished_ = 0;
  std::size_t generation_ = 0;
  bool stopping_ = false;
};

// The fixed partition of [0, count) into blocks of `block_size` (the last one shorter).
struct BlockRange {
  std::size_t begin = 0;
  std::size_t end = 0;
};
[[nodiscard]] inline std::size_t block_count(std::size_t count, std::size_t block_size) {
  return (count + block_size - 1) / block_size;
}
[[nodiscard]] inline BlockRange block_range(std::size_t block, std::size_t count,
                                            std::size_t block_size) {
  const std::size_t begin = block * block_size;
  return {begin, begin + block_size < count ? begin + block_size : count};
}

// Runs body(begin, end) over the fixed blocks of [0, count); serially, in block order, when the
// pool is null or has one thread.
void parallel_blocks(WorkerPool* pool, std::size_t count, std::size_t block_size,
                     const std::function<void(std::size_t, std::size_t)>& body);

// simulation.threads resolved for a body of `nodes` nodes: a positive request is kept; 0 (`auto`)
// gives 1. Measured on a quiet 2-core machine (docs/performance.md, "Threads"), a second thread
// made a 10 242-node step 2x slower free and 1.6x slower resting, the fork-join of every parallel
// stage costing more than the halved work saves, so `auto` does not use threads until that changes.
[[nodiscard]] int resolve_threads(int requested, std::size_t nodes);

}  // namespace softplan
