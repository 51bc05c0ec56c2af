// ThreadPool runs every index exactly once, names workers in range, and can
// be reused loop after loop.
#include "core/base/thread_pool.h"

#include <atomic>
#include <vector>

#include <gtest/gtest.h>

namespace kinevo::core {
namespace {

TEST(ThreadPool, EveryIndexRunsOnce) {
  ThreadPool pool(3);
  EXPECT_EQ(pool.ThreadCount(), 3);
  std::vector<std::atomic<int>> hits(1000);
  std::atomic<int> bad_worker{0};
  pool.ParallelFor(1000, [&](int i, int worker) {
    hits[static_cast<size_t>(i)].fetch_add(1);
    if (worker < 0 || worker >= 3) bad_worker.fetch_add(1);
  });
  for (const auto& h : hits) EXPECT_EQ(h.load(), 1);
  EXPECT_EQ(bad_worker.load(), 0);
}

TEST(ThreadPool, ReusedManyTimes) {
  ThreadPool pool(2);
  long long total = 0;
  for (int loop = 0; loop < 500; ++loop) {
    std::vector<long long> out(static_cast<size_t>(loop % 7 + 1), 0);
    pool.ParallelFor(static_cast<int>(out.size()),
                     [&](int i, int) { out[static_cast<size_t>(i)] = i + 1; });
    for (long long v : out) total += v;
  }
  // sum over loops of (k (k + 1) / 2) with k = loop % 7 + 1.
  long long expected = 0;
  for (int loop = 0; loop < 500; ++loop) {
    const long long k = loop % 7 + 1;
    expected += k * (k + 1) / 2;
  }
  EXPECT_EQ(total, expected);
}

TEST(ThreadPool, SingleThreadRunsOnTheCaller) {
  ThreadPool pool(1);
  EXPECT_EQ(pool.ThreadCount(), 1);
  std::vector<int> order;
  pool.ParallelFor(5, [&](int i, int worker) {
    EXPECT_EQ(worker, 0);
    order.push_back(i);
  });
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3, 4}));
}

TEST(ThreadPool, ZeroMeansHardwareConcurrency) {
  ThreadPool pool(0);
  EXPECT_GE(pool.ThreadCount(), 1);
  int calls = 0;
  pool.ParallelFor(0, [&](int, int) { ++calls; });
  EXPECT_EQ(calls, 0);
}

}  // namespace
}  // namespace kinevo::core
