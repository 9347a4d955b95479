// The planner's thread pool (src/parallel.hpp): every index runs exactly
// once, whatever the number of threads, callers or nesting; errors come back.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <numeric>
#include <stdexcept>
#include <thread>

#include "../src/parallel.hpp"
#include "../src/planner_steps.hpp"
#include "ropecage/core/shapes.hpp"
#include "ropecage/rings/isocurve.hpp"

using ropecage::rings::detail::concurrently;
using ropecage::rings::detail::parallelFor;

namespace {
std::vector<int> counts(int n, int threads) {
  std::vector<int> c(n, 0);
  parallelFor(n, threads, [&](int i, int worker) {
    EXPECT_GE(worker, 0);
    EXPECT_LT(worker, std::max(1, threads));
    ++c[i];
  });
  return c;
}
}  // namespace

TEST(Parallel, EveryIndexRunsOnceOnAnyNumberOfThreads) {
  for (int threads : {1, 2, 3, 8})
    for (int n : {0, 1, 2, 7, 1000}) {
      const std::vector<int> c = counts(n, threads);
      EXPECT_EQ(std::accumulate(c.begin(), c.end(), 0), n) << threads << " threads, n " << n;
      EXPECT_EQ(std::count(c.begin(), c.end(), 1), n);
    }
  // Many small calls in a row (the stretching's waves of two): none is lost.
  for (int k = 0; k < 2000; ++k) ASSERT_EQ(counts(2, 2), std::vector<int>({1, 1})) << "call " << k;
}

TEST(Parallel, CallsFromTwoThreadsAndNestedCallsAllComplete) {
  std::vector<long> sums(2, 0);
  auto work = [&](int t) {
    for (int k = 0; k < 200; ++k) {
      std::vector<int> c(64, 0);
      parallelFor(8, 2, [&](int i, int) {
        parallelFor(8, 2, [&](int j, int) { __atomic_add_fetch(&c[8 * i + j], 1, __ATOMIC_RELAXED); });
      });
      sums[t] += std::accumulate(c.begin(), c.end(), 0);
    }
  };
  std::thread a(work, 0), b(work, 1);
  a.join();
  b.join();
  EXPECT_EQ(sums[0], 200 * 64);
  EXPECT_EQ(sums[1], 200 * 64);
}

TEST(Parallel, TheFirstErrorComesBackAndTheOtherTaskStillRuns) {
  EXPECT_THROW(parallelFor(100, 2, [](int i, int) { if (i == 37) throw std::runtime_error("37"); }),
               std::runtime_error);
  bool b_ran = false;
  try {
    concurrently(
        2, [] { throw std::invalid_argument("a"); },
        [&] {
          b_ran = true;
          throw std::runtime_error("b");
        });
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "a");  // a's error, even when b failed first
  }
  EXPECT_TRUE(b_ran);
  try {
    concurrently(2, [] {}, [] { throw std::runtime_error("b"); });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "b");
  }
}

TEST(Parallel, BackgroundTasksRunOnceAndTheirErrorsComeBack) {
  using ropecage::rings::detail::Background;
  ropecage::rings::detail::startThreads(2);
  ropecage::rings::detail::startThreads(2);  // started once: a second call does nothing
  for (int k = 0; k < 200; ++k) {  // the kept thread, task after task
    std::atomic<int> ran{0};
    {
      Background b([&] { ++ran; });
      b.join();
      EXPECT_TRUE(b.done());
    }
    ASSERT_EQ(ran.load(), 1) << "task " << k;
  }
  // Two at once: the second gets a thread of its own; both finish.
  std::atomic<bool> release{false};
  std::atomic<int> ran{0};
  {
    Background a([&] {
      while (!release) std::this_thread::yield();
      ++ran;
    });
    Background b([&] { ++ran; });
    b.join();
    EXPECT_EQ(ran.load(), 1);
    EXPECT_FALSE(a.done());
    release = true;
    a.join();
    EXPECT_EQ(ran.load(), 2);
  }
  Background failing([] { throw std::runtime_error("background"); });
  try {
    failing.join();
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "background");
  }
  {
    Background never_joined([] { throw std::runtime_error("dropped"); });
  }  // the destructor waits, without rethrowing
  Background empty{std::function<void()>()};
  EXPECT_TRUE(empty.done());
  empty.join();
}

// The planner's early stability tests (src/planner_steps.hpp): a ring's
// result is the test of its latest offer, the same as settleRing's.
TEST(EarlySettler, GivesTheTestOfEachRingsLatestOfferOnly) {
  using namespace ropecage;
  const auto soup = core::shapes::spool(1.0, 0.4, 2.0, 48, 64);
  const core::SurfaceMesh m(soup.points, soup.triangles);
  std::vector<double> z(m.numVertices());
  for (int v = 0; v < m.numVertices(); ++v) z[v] = m.position(v).z();
  const double diag = m.bbox().diagonal();
  const rings::PlannerOptions o;
  std::vector<rings::StretchResult> ring;
  for (double c : {0.8, 1.0, 1.3}) ring.push_back(rings::stretchRing(m, rings::extractIsoLoops(m, z, c)[0].sleeve, diag));
  for (const auto& r : ring) ASSERT_TRUE(r.converged);
  rings::detail::EarlySettler settler(m, o, diag);
  EXPECT_FALSE(settler.idle()) << "not idle before work() runs";
  settler.offer(0, ring[0]);
  settler.offer(1, ring[1]);
  std::thread worker([&] { settler.work(); });
  settler.offer(1, ring[2]);  // ring 1 replaced: only this offer's test counts
  settler.offer(3, ring[0]);  // index 2 is never offered
  for (int k = 0; k < 2000 && !settler.idle(); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_TRUE(settler.idle());
  settler.stop();
  worker.join();
  settler.offer(0, ring[1]);  // after stop(): ring 0's earlier test no longer counts, and none is run
  const auto res = settler.results(5);
  ASSERT_EQ(res.size(), 5u);
  EXPECT_FALSE(res[0].has_value());
  ASSERT_TRUE(res[1].has_value());
  EXPECT_FALSE(res[2].has_value());
  ASSERT_TRUE(res[3].has_value());
  EXPECT_FALSE(res[4].has_value());
  const auto direct = rings::settleRing(m, ring[2], diag, o.stretch, o.stability);
  EXPECT_EQ(res[1]->ring.length, direct.ring.length);
  EXPECT_EQ(res[1]->descents, direct.descents);
  EXPECT_EQ(res[1]->stable, direct.stable);
  EXPECT_EQ(res[3]->ring.length, rings::settleRing(m, ring[0], diag, o.stretch, o.stability).ring.length);
}
