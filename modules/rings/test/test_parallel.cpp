// The planner's thread pool (src/parallel.hpp): every index runs exactly
// once, whatever the number of threads, callers or nesting; errors come back.
#include <gtest/gtest.h>

#include <numeric>
#include <stdexcept>
#include <thread>

#include "../src/parallel.hpp"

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
