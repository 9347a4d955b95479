// Private helper: run fn(i, worker) for i in [0, n) on up to `threads`
// threads (work handed out one index at a time). Results must go to
// per-index slots so that they do not depend on the number of threads.
//
// The threads are a process-wide pool kept between calls (parallel.cpp):
// the stretching hands out waves of two rings about a hundred times per
// mesh, and starting a std::thread for each wave cost more than the second
// core gave back (knot1: 14.8 ms stretching on 2 threads, 10.1 ms on 1). A
// call made while the pool is busy (another planner in another thread, or a
// parallelFor inside a parallelFor) runs on the calling thread alone: same
// result, no waiting.
#pragma once

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#include "ropecage/topology/field.hpp"

namespace ropecage::rings::detail {

inline int resolveThreads(int requested) {
  if (requested > 0) return requested;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw > 0 ? static_cast<int>(hw) : 1;
}

/// Runs job(worker) for worker in [0, workers) at once: worker 0 on the
/// calling thread, the others on pool threads. Returns false, having run
/// nothing, when the pool is busy.
bool runOnPool(int workers, const std::function<void(int)>& job);

template <class F>
void parallelFor(int n, int threads, F&& fn) {
  const int workers = std::max(1, std::min(threads, n));
  auto serial = [&] {
    for (int i = 0; i < n; ++i) fn(i, 0);
  };
  if (workers <= 1) return serial();
  std::atomic<int> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto run = [&](int worker) {
    for (;;) {
      const int i = next.fetch_add(1);
      if (i >= n) return;
      try {
        fn(i, worker);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next = n;  // stop handing out work
        return;
      }
    }
  };
  if (!runOnPool(workers, run)) return serial();
  if (error) std::rethrow_exception(error);
}

/// a() and b() at the same time when threads > 1 (b on a pool thread), else
/// one after the other. The first exception (a's before b's) is rethrown.
template <class A, class B>
void concurrently(int threads, A&& a, B&& b) {
  std::exception_ptr ea, eb;
  parallelFor(2, threads, [&](int i, int) {
    try {
      i == 0 ? a() : b();
    } catch (...) {
      (i == 0 ? ea : eb) = std::current_exception();
    }
  });
  if (ea) std::rethrow_exception(ea);
  if (eb) std::rethrow_exception(eb);
}

/// Runs task() on a process-wide background thread kept between calls (not
/// the pool, which stays free for the caller's parallelFor); false, having
/// run nothing, when that thread is busy.
bool runInBackground(const std::function<void()>& task);

/// Starts the pool's threads for `threads` workers and the background thread
/// now, if they are not running yet (they then sleep until used).
void startThreads(int threads);

/// fn() on another thread: the background thread kept between calls
/// (runInBackground), or a std::thread of its own when that one is busy.
/// An empty fn starts nothing and is done at once. join() waits and
/// rethrows fn's exception; the destructor waits too.
class Background {
 public:
  explicit Background(std::function<void()> fn) {
    if (!fn) return;
    state_ = std::make_shared<State>();
    std::function<void()> task = [s = state_, fn = std::move(fn)]() mutable {
      try {
        fn();
      } catch (...) {
        s->error = std::current_exception();
      }
      fn = nullptr;  // what it holds goes before join() returns
      {
        std::lock_guard<std::mutex> lock(s->mutex);
        s->finished = true;
      }
      s->done.store(true, std::memory_order_release);
      s->cv.notify_all();
    };
    if (!runInBackground(task)) thread_ = std::thread(std::move(task));
  }
  Background(const Background&) = delete;
  Background& operator=(const Background&) = delete;
  ~Background() { wait(); }
  bool done() const { return !state_ || state_->done.load(std::memory_order_acquire); }
  void join() {
    wait();
    if (state_ && state_->error) std::rethrow_exception(std::exchange(state_->error, nullptr));
  }

 private:
  struct State {
    std::atomic<bool> done{false};
    std::mutex mutex;
    std::condition_variable cv;
    bool finished = false;
    std::exception_ptr error;
  };
  void wait() {
    if (thread_.joinable()) thread_.join();
    if (!state_) return;
    std::unique_lock<std::mutex> lock(state_->mutex);
    state_->cv.wait(lock, [&] { return state_->finished; });
  }
  std::shared_ptr<State> state_;
  std::thread thread_;
};

/// The vertices a field solver settles, handed from its thread (settled(),
/// close()) to one other (get()): a fixed array of one slot per vertex and
/// a published count, so the producer never waits.
class SettledQueue final : public topology::VertexSink {
 public:
  explicit SettledQueue(int vertices) : items_(vertices) {}
  void settled(int vertex, double distance) override {
    if (written_ >= static_cast<int>(items_.size())) return;  // a solver's bug; the consumer sees too few or a repeat
    items_[written_++] = {vertex, distance};
    // Published in batches: the count's cache line then moves between the
    // cores once per batch, not once per vertex.
    if (written_ % kBatch == 0) count_.store(written_, std::memory_order_release);
  }
  /// No more vertices (the solver returned or threw).
  void close() {
    count_.store(written_, std::memory_order_release);
    closed_.store(true, std::memory_order_release);
  }
  /// The i-th vertex has come (get() would not wait).
  bool ready(int i) const { return count_.load(std::memory_order_acquire) > i; }
  /// How many vertices have come.
  int available() const { return count_.load(std::memory_order_acquire); }
  /// Waits for the i-th vertex; false when the queue closed before it came.
  bool get(int i, int* vertex, double* distance) const {
    for (int spins = 0;; ++spins) {
      const bool closed = closed_.load(std::memory_order_acquire);
      if (count_.load(std::memory_order_acquire) > i) {
        *vertex = items_[i].first;
        *distance = items_[i].second;
        return true;
      }
      if (closed) return false;
      if (spins >= 64) std::this_thread::yield();
    }
  }

 private:
  static constexpr int kBatch = 32;
  std::vector<std::pair<int, double>> items_;
  int written_ = 0;  // the producer's own count
  alignas(64) std::atomic<int> count_{0};
  std::atomic<bool> closed_{false};
};

}  // namespace ropecage::rings::detail
