// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_PARALLEL_FOR_HPP_
#define KFB_PARALLEL_FOR_HPP_

#include <functional>

/// \file
/// \brief The library's one thread pool for coarse, independent tasks (an open-loop solve, a
/// closed loop): each worker takes the next index when it is free, so tasks of very different
/// length (0.1 s and 5 s solves) keep every thread busy. The first exception of any task stops
/// the other workers from taking new indices and is rethrown to the caller once all have joined.
/// Fine-grained loops inside one computation (VKOGA's steps) use OpenMP instead.

namespace kfb {

/// \brief The number of worker threads for `requested` threads and `tasks` tasks: all hardware
/// threads for 0, never more than the tasks, at least 1. \throws InvalidArgument naming
/// `threads` if `requested` < 0
int workerThreads(int requested, long tasks);

/// \brief Runs `task(i)` for every index the workers draw from `next` (called concurrently; a
/// negative index ends the worker that drew it), on workerThreads(threads, max_tasks) threads.
/// \throws the first exception a task (or `next`) threw, after every worker has stopped
void parallelSchedule(int threads,
                      long max_tasks,
                      const std::function<long()>& next,
                      const std::function<void(long)>& task);

/// \brief Runs `task(i)` for i = 0, …, count − 1 on `threads` threads (0: all hardware threads),
/// each index once, in no fixed order. \throws the first exception a task threw
void parallelFor(long count, int threads, const std::function<void(long)>& task);

}  // namespace kfb

#endif  // KFB_PARALLEL_FOR_HPP_
