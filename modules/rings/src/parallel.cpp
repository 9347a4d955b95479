#include "parallel.hpp"

#include <chrono>
#include <condition_variable>
#include <memory>
#include <system_error>

namespace ropecage::rings::detail {

namespace {

/// Pool threads wait for a new generation: they spin for a while first (the
/// stretching's waves come every few tens of microseconds, far less than a
/// futex wake-up round trip), then sleep on the condition variable.
class Pool {
  /// Clears the busy flag when it goes.
  struct Release {
    std::atomic<bool>& b;
    ~Release() { b = false; }
  };

 public:
  ~Pool() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
      generation_.fetch_add(1);
    }
    wake_.notify_all();
    for (auto& t : threads_) t.join();
  }

  /// Starts threads up to workers − 1 (the caller holds busy_).
  void grow(int workers) {
    try {
      while (static_cast<int>(threads_.size()) < workers - 1) {
        const int id = static_cast<int>(threads_.size()) + 1;
        const unsigned long now = generation_.load();  // a new thread waits for the next generation
        threads_.emplace_back([this, id, now] { loop(id, now); });
      }
    } catch (const std::system_error&) {  // no more threads: run with those there are
    }
  }

  /// The threads for `workers`, started now (they sleep until a job comes).
  void start(int workers) {
    bool expected = false;
    if (!busy_.compare_exchange_strong(expected, true)) return;
    const Release release{busy_};
    grow(workers);
  }

  bool run(int workers, const std::function<void(int)>& job) {
    bool expected = false;
    if (!busy_.compare_exchange_strong(expected, true)) return false;
    const Release release{busy_};
    const int extra = workers - 1;
    grow(workers);
    const int helpers = std::min(extra, static_cast<int>(threads_.size()));
    {
      std::lock_guard<std::mutex> lock(mutex_);
      job_ = &job;
      helpers_ = helpers;
      pending_.store(helpers);
      generation_.fetch_add(1);
    }
    wake_.notify_all();
    job(0);
    for (int spins = 0; pending_.load(std::memory_order_acquire) > 0; ++spins)
      if (spins < 4096) relax(); else std::this_thread::yield();
    return true;
  }

 private:
  void loop(int id, unsigned long seen) {
    for (;;) {
      const auto spin_until = std::chrono::steady_clock::now() + kSpin;
      while (generation_.load(std::memory_order_acquire) == seen && std::chrono::steady_clock::now() < spin_until)
        relax();
      const std::function<void(int)>* job;
      int helpers;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [&] { return generation_.load() != seen; });
        if (stop_) return;
        seen = generation_.load();  // the newest one: each generation is run at most once
        job = job_;
        helpers = helpers_;
      }
      if (id <= helpers) {  // a helper of generation G cannot miss it: G + 1 waits for its pending_
        (*job)(id);
        pending_.fetch_sub(1, std::memory_order_release);
      }
    }
  }

  static void relax() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#else
    std::this_thread::yield();
#endif
  }

  /// How long an idle pool thread spins before it sleeps.
  static constexpr std::chrono::microseconds kSpin{300};

  std::mutex mutex_;
  std::condition_variable wake_;
  std::atomic<unsigned long> generation_{0};
  std::atomic<int> pending_{0};
  std::atomic<bool> busy_{false};
  const std::function<void(int)>* job_ = nullptr;
  int helpers_ = 0;
  bool stop_ = false;
  std::vector<std::thread> threads_;
};

/// One thread kept for Background tasks, one task at a time; it sleeps
/// between them.
class BackgroundThread {
 public:
  ~BackgroundThread() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
  }

  bool run(const std::function<void()>& task) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (busy_ || stop_ || !startLocked()) return false;
    task_ = task;
    busy_ = true;
    wake_.notify_all();
    return true;
  }

  void start() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!stop_) startLocked();
  }

 private:
  bool startLocked() {
    if (thread_.joinable()) return true;
    try {
      thread_ = std::thread([this] { loop(); });
    } catch (const std::system_error&) {
      return false;
    }
    return true;
  }

  void loop() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      wake_.wait(lock, [&] { return stop_ || static_cast<bool>(task_); });
      if (!task_) return;  // stopping, nothing left
      std::function<void()> task = std::move(task_);
      task_ = nullptr;
      lock.unlock();
      task();  // catches its own exceptions (Background)
      task = nullptr;
      lock.lock();
      busy_ = false;
    }
  }

  std::mutex mutex_;
  std::condition_variable wake_;
  std::function<void()> task_;
  bool busy_ = false;
  bool stop_ = false;
  std::thread thread_;
};

Pool& pool() {
  static Pool p;
  return p;
}

BackgroundThread& backgroundThread() {
  static BackgroundThread t;
  return t;
}

}  // namespace

bool runOnPool(int workers, const std::function<void(int)>& job) { return pool().run(workers, job); }

bool runInBackground(const std::function<void()>& task) { return backgroundThread().run(task); }

void startThreads(int threads) {
  if (threads <= 1) return;
  pool().start(threads);
  backgroundThread().start();
}

}  // namespace ropecage::rings::detail
