#include "sim/worker_pool.hpp"

#include <algorithm>

namespace softplan {

WorkerPool::WorkerPool(int threads) {
  const int extra = std::max(threads, 1) - 1;
  workers_.reserve(static_cast<std::size_t>(extra));
  for (int i = 0; i < extra; ++i) workers_.emplace_back([this] { work_loop(); });
}

WorkerPool::~WorkerPool() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (std::thread& worker : workers_) worker.join();
}

void WorkerPool::drain(std::unique_lock<std::mutex>& lock) {
  // Takes blocks until none is left, running each without the lock.
  while (next_block_ < blocks_) {
    const std::size_t block = next_block_++;
    const std::function<void(std::size_t)>* task = task_;
    lock.unlock();
    (*task)(block);
    lock.lock();
    if (--unfinished_ == 0) done_.notify_all();
  }
}

void WorkerPool::work_loop() {
  std::size_t seen = 0;
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return stopping_ || generation_ != seen; });
    if (stopping_) return;
    seen = generation_;
    drain(lock);
  }
}

void WorkerPool::run(std::size_t blocks, const std::function<void(std::size_t)>& task) {
  if (blocks == 0) return;
  if (workers_.empty() || blocks == 1) {
    for (std::size_t b = 0; b < blocks; ++b) task(b);
    return;
  }
  std::unique_lock<std::mutex> lock(mutex_);
  task_ = &task;
  blocks_ = blocks;
  next_block_ = 0;
  unfinished_ = blocks;
  ++generation_;
  wake_.notify_all();
  drain(lock);
  done_.wait(lock, [&] { return unfinished_ == 0; });
  task_ = nullptr;
  blocks_ = 0;
}

void parallel_blocks(WorkerPool* pool, std::size_t count, std::size_t block_size,
                     const std::function<void(std::size_t, std::size_t)>& body) {
  const std::size_t blocks = block_count(count, block_size);
  if (pool == nullptr || pool->threads() == 1 || blocks <= 1) {
    for (std::size_t b = 0; b < blocks; ++b) {
      const BlockRange r = block_range(b, count, block_size);
      body(r.begin, r.end);
    }
    return;
  }
  pool->run(blocks, [&](std::size_t b) {
    const BlockRange r = block_range(b, count, block_size);
    body(r.begin, r.end);
  });
}

int resolve_threads(int requested, std::size_t /*nodes*/) { return requested > 0 ? requested : 1; }

}  // namespace softplan
