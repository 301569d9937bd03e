// A small fixed pool of worker threads for per-particle loops. Work is split into contiguous
// chunks by index (equal ones, or split points the caller chooses), each particle's result is
// written by exactly one thread and no value is reduced across chunks, so results are bit-identical
// whatever the thread count.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace flurry::sim {

class ThreadPool {
 public:
  explicit ThreadPool(int threads);  // threads <= 1: everything runs on the caller
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int threads() const { return int(workers_.size()) + 1; }
  // Calls body(begin, end) over [0, n) in threads() chunks and returns when all are done.
  void parallelFor(std::size_t n, const std::function<void(std::size_t, std::size_t)>& body);
  // Calls body(bounds[c], bounds[c + 1]) for each chunk c < threads(); bounds has threads() + 1
  // ascending entries.
  void parallelFor(const std::vector<std::size_t>& bounds,
                   const std::function<void(std::size_t, std::size_t)>& body);

 private:
  void work(int index);
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  const std::function<void(std::size_t, std::size_t)>* body_ = nullptr;
  const std::size_t* bounds_ = nullptr;
  std::size_t generation_ = 0;
  int pending_ = 0;
  bool stop_ = false;
};

}  // namespace flurry::sim
