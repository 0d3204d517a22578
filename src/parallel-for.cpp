// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/parallel-for.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "kfb/validation.hpp"

namespace kfb {

int workerThreads(int requested, long tasks) {
  if (requested < 0) internal::throwOutOfRange("threads", requested, "an integer >= 0 (0: all)");
  const long hardware = std::max(1u, std::thread::hardware_concurrency());
  return static_cast<int>(std::max(1L, std::min(requested > 0 ? requested : hardware, tasks)));
}

void parallelSchedule(int threads,
                      long max_tasks,
                      const std::function<long()>& next,
                      const std::function<void(long)>& task) {
  const int workers = workerThreads(threads, max_tasks);
  std::mutex mutex;
  std::exception_ptr error;  // the first exception of any worker
  std::atomic<bool> failed{false};
  auto work = [&] {
    try {
      for (long i; !failed && (i = next()) >= 0;) task(i);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!error) error = std::current_exception();
      failed = true;
    }
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < workers; ++k) pool.emplace_back(work);
  work();  // the calling thread is a worker too
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

void parallelFor(long count, int threads, const std::function<void(long)>& task) {
  std::atomic<long> next{0};
  parallelSchedule(
      threads, count,
      [&] {
        const long i = next.fetch_add(1);
        return i < count ? i : -1L;
      },
      task);
}

}  // namespace kfb
