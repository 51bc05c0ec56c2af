#include "core/base/background_job.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

namespace kinevo::core {
namespace {

TEST(BackgroundJob, NothingStartedIsNeitherRunningNorFinished) {
  BackgroundJob job;
  EXPECT_FALSE(job.Running());
  EXPECT_FALSE(job.Finished());
  job.Wait();  // no-op
}

TEST(BackgroundJob, ResultsAreVisibleOnceFinished) {
  BackgroundJob job;
  int result = 0;
  ASSERT_TRUE(job.Start([&result](const std::atomic<bool>&) { result = 42; }));
  while (!job.Finished()) std::this_thread::yield();
  EXPECT_EQ(result, 42);
  EXPECT_FALSE(job.Running());
}

TEST(BackgroundJob, StartIsRefusedWhileRunningAndAllowedAfter) {
  BackgroundJob job;
  std::atomic<bool> release{false};
  ASSERT_TRUE(job.Start([&release](const std::atomic<bool>&) {
    while (!release.load()) std::this_thread::yield();
  }));
  EXPECT_TRUE(job.Running());
  EXPECT_FALSE(job.Finished());
  int second = 0;
  EXPECT_FALSE(job.Start([&second](const std::atomic<bool>&) { second = 1; }));
  release = true;
  job.Wait();
  EXPECT_TRUE(job.Finished());
  ASSERT_TRUE(job.Start([&second](const std::atomic<bool>&) { second = 2; }));
  job.Wait();
  EXPECT_EQ(second, 2);
}

TEST(BackgroundJob, CancelReachesTheBody) {
  BackgroundJob job;
  std::atomic<int> loops{0};
  ASSERT_TRUE(job.Start([&loops](const std::atomic<bool>& stop) {
    while (!stop.load()) {
      ++loops;
      std::this_thread::sleep_for(std::chrono::microseconds(50));
    }
  }));
  while (loops.load() == 0) std::this_thread::yield();
  job.Cancel();
  job.Wait();
  EXPECT_TRUE(job.Finished());
  EXPECT_GT(loops.load(), 0);
}

TEST(BackgroundJob, DestructorCancelsAndWaits) {
  std::atomic<bool> saw_stop{false};
  {
    BackgroundJob job;
    ASSERT_TRUE(job.Start([&saw_stop](const std::atomic<bool>& stop) {
      while (!stop.load()) std::this_thread::yield();
      saw_stop = true;
    }));
  }
  EXPECT_TRUE(saw_stop.load());
}

}  // namespace
}  // namespace kinevo::core
