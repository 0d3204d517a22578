// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/parallel-for.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include "kfb/errors.hpp"

namespace {

TEST(ParallelFor, RunsEveryIndexExactlyOnce) {
  for (int threads : {0, 1, 2, 7})
    for (long count : {0L, 1L, 3L, 1000L}) {
      std::vector<std::atomic<int>> hits(static_cast<std::size_t>(count));
      kfb::parallelFor(count, threads, [&](long i) { ++hits[static_cast<std::size_t>(i)]; });
      for (long i = 0; i < count; ++i)
        EXPECT_EQ(hits[static_cast<std::size_t>(i)], 1)
            << "index " << i << " of " << count << ", threads " << threads;
    }
}

TEST(ParallelFor, UsesTheRequestedThreadsAtMostOnePerTask) {
  EXPECT_EQ(kfb::workerThreads(3, 100), 3);
  EXPECT_EQ(kfb::workerThreads(8, 2), 2);
  EXPECT_EQ(kfb::workerThreads(4, 0), 1);
  EXPECT_GE(kfb::workerThreads(0, 1000), 1);
  EXPECT_THROW(kfb::workerThreads(-1, 10), kfb::InvalidArgument);
  EXPECT_THROW(kfb::parallelFor(10, -2, [](long) {}), kfb::InvalidArgument);

  // Four tasks that each wait until four are running at once: only possible on four threads.
  std::atomic<int> running{0};
  std::mutex mutex;
  std::set<std::thread::id> ids;
  kfb::parallelFor(4, 4, [&](long) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      ids.insert(std::this_thread::get_id());
    }
    ++running;
    while (running < 4) std::this_thread::yield();
  });
  EXPECT_EQ(ids.size(), 4u);
}

TEST(ParallelFor, RethrowsTheFirstExceptionAndStopsTakingTasks) {
  std::atomic<long> started{0};
  try {
    kfb::parallelFor(100000, 2, [&](long i) {
      ++started;
      if (i == 10) throw std::runtime_error("task 10 failed");
      std::this_thread::sleep_for(std::chrono::microseconds(20));
    });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "task 10 failed");
  }
  // The other worker stops at its next draw, far before the end.
  EXPECT_LT(started, 1000);
}

TEST(ParallelSchedule, EndsAWorkerOnANegativeIndex) {
  std::atomic<long> next{0};
  std::atomic<long> sum{0};
  kfb::parallelSchedule(
      3, 50,
      [&] {
        const long i = next++;
        return i < 50 ? i : -1L;
      },
      [&](long i) { sum += i; });
  EXPECT_EQ(sum, 49 * 50 / 2);
}

}  // namespace
