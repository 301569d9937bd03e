#include "sim/parallel.h"

#include <cassert>

namespace flurry::sim {

ThreadPool::ThreadPool(int threads) {
  for (int i = 1; i < threads; ++i) workers_.emplace_back([this, i] { work(i); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  start_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void ThreadPool::parallelFor(std::size_t n,
                             const std::function<void(std::size_t, std::size_t)>& body) {
  const std::size_t chunks = std::size_t(threads());
  if (chunks == 1 || n < 2 * chunks) {
    body(0, n);
    return;
  }
  std::vector<std::size_t> bounds(chunks + 1);
  for (std::size_t c = 0; c <= chunks; ++c) bounds[c] = n * c / chunks;
  parallelFor(bounds, body);
}

void ThreadPool::parallelFor(const std::vector<std::size_t>& bounds,
                             const std::function<void(std::size_t, std::size_t)>& body) {
  assert(bounds.size() == std::size_t(threads()) + 1);
  if (workers_.empty()) {
    body(bounds[0], bounds[1]);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    body_ = &body;
    bounds_ = bounds.data();
    pending_ = int(workers_.size());
    ++generation_;
  }
  start_.notify_all();
  body(bounds[0], bounds[1]);  // chunk 0 on the caller
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [this] { return pending_ == 0; });
  body_ = nullptr;
  bounds_ = nullptr;
}

void ThreadPool::work(int index) {
  std::size_t seen = 0;
  for (;;) {
    const std::function<void(std::size_t, std::size_t)>* body;
    std::size_t begin, end;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      body = body_;
      begin = bounds_[index];
      end = bounds_[index + 1];
    }
    (*body)(begin, end);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (--pending_ == 0) done_.notify_one();
    }
  }
}

}  // namespace flurry::sim
