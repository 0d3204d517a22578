// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/data/open-loop-batch.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "kfb/errors.hpp"
#include "kfb/fem/gst-model.hpp"
#include "kfb/validation.hpp"

namespace kfb {

std::size_t OpenLoopBatchResult::numFailed() const {
  std::size_t failed = 0;
  for (const auto& r : records) failed += r.converged ? 0 : 1;
  return failed;
}

OpenLoopBatch::OpenLoopBatch(const GstModelTpl<double>& model,
                             OpenLoopOptionsTpl<double> options,
                             double sample_step,
                             double sample_until,
                             int threads)
    : model_(model), options_(std::move(options)), until_(sample_until), threads_(threads) {
  requirePositive("sample_step", sample_step);
  requireNonNegative("sample_until", sample_until);
  const double ratio = sample_step / options_.output_step;
  if (std::abs(ratio - std::round(ratio)) > 1e-9 * ratio || std::round(ratio) < 1)
    throw InvalidArgument("sample_step = " + internal::formatValue(sample_step) +
                          " must be a positive multiple of the output step " +
                          internal::formatValue(options_.output_step));
  stride_ = static_cast<Eigen::Index>(std::llround(ratio));
  if (threads < 0) internal::throwOutOfRange("threads", threads, "an integer >= 0 (0: all)");
}

void OpenLoopBatch::sample(const OpenLoopResultTpl<double>& result,
                           long long id,
                           Eigen::Index stride,
                           double until,
                           SampleSetTpl<double>& out) {
  Eigen::Index count = 0;
  while (count * stride < result.t.size() && result.t(count * stride) <= until + 1e-9) ++count;
  Eigen::VectorXd t(count);
  Eigen::MatrixXd x(count, result.x.rows()), p(count, result.p.rows());
  for (Eigen::Index k = 0; k < count; ++k) {
    t(k) = result.t(k * stride);
    x.row(k) = result.x.col(k * stride).transpose();
    p.row(k) = result.p.col(k * stride).transpose();
  }
  out.appendTrajectory(id, t, x, p);
}

OpenLoopBatchResult OpenLoopBatch::run(const std::vector<StartSpec>& starts,
                                       const std::function<void(long, long)>& progress) const {
  const auto begin = std::chrono::steady_clock::now();
  const long total = static_cast<long>(starts.size());
  const int threads = std::max(
      1, std::min<int>(threads_ > 0 ? threads_ : int(std::thread::hardware_concurrency()), total));
  std::vector<SampleSetTpl<double>> per_start(starts.size());
  std::vector<OpenLoopRecord> records(starts.size());
  std::atomic<long> next{0};
  long done = 0;
  std::mutex mutex;
  std::condition_variable changed;

  auto worker = [&]() {
    const OpenLoopSolverTpl<double> solver(model_, options_);
    for (long i; (i = next.fetch_add(1)) < total;) {
      const StartSpec& s = starts[static_cast<std::size_t>(i)];
      OpenLoopRecord& record = records[static_cast<std::size_t>(i)];
      record.start = s;
      const auto t0 = std::chrono::steady_clock::now();
      try {
        const auto result = solver.solve(model_.startState(s.dx, s.dy, s.vx, s.vy));
        record.converged = result.converged();
        record.status = toString(result.status);
        record.message = result.message;
        record.cost = result.cost;
        record.max_penetration = result.max_penetration;
        if (record.converged) {
          auto& samples = per_start[static_cast<std::size_t>(i)];
          samples = SampleSetTpl<double>::empty(model_.stateDim(), model_.stateDim());
          sample(result, i, stride_, until_, samples);
          record.samples = static_cast<long>(samples.size());
        }
      } catch (const std::exception& e) {
        record.converged = false;
        record.status = "error";
        record.message = e.what();
      }
      record.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      {
        std::lock_guard<std::mutex> lock(mutex);
        ++done;
      }
      changed.notify_one();
    }
  };

  std::vector<std::thread> pool;
  for (int k = 0; k < threads; ++k) pool.emplace_back(worker);
  {
    std::unique_lock<std::mutex> lock(mutex);
    for (long shown = -1; shown < total;) {
      changed.wait(lock, [&] { return done != shown; });
      shown = done;
      if (progress) {
        lock.unlock();
        progress(shown, total);
        lock.lock();
      }
    }
  }
  for (auto& t : pool) t.join();

  OpenLoopBatchResult result;
  result.samples =
      SampleSetTpl<double>::concatenate(per_start, model_.stateDim(), model_.stateDim());
  result.records = std::move(records);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  return result;
}

}  // namespace kfb
