// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/data/open-loop-batch.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>

#include "kfb/errors.hpp"
#include "kfb/fem/gst-model.hpp"
#include "kfb/ocp/gst-ocp.hpp"
#include "kfb/parallel-for.hpp"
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
    : OpenLoopBatch(makeGstOcp(model),
                    gstStartShorthand(model),
                    std::move(options),
                    sample_step,
                    sample_until,
                    threads) {}

OpenLoopBatch::OpenLoopBatch(DescriptorOcpTpl<double> ocp,
                             StartShorthand shorthand,
                             OpenLoopOptionsTpl<double> options,
                             double sample_step,
                             double sample_until,
                             int threads)
    : ocp_(std::move(ocp)),
      shorthand_(std::move(shorthand)),
      options_(std::move(options)),
      until_(sample_until),
      threads_(threads) {
  requireNonNegative("sample_until", sample_until);
  stride_ = requireMultipleOf("sample_step", sample_step, "the output step", options_.output_step);
  workerThreads(threads, 1);  // validates the count
  // Solves side by side use the cores already; a solve's own two sweeps would only contend.
  if (threads != 1) options_.threads = 1;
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

OpenLoopPart OpenLoopBatch::solve(const StartSpec& start, long long index) const {
  OpenLoopPart part = solveState(shorthand_.apply(start, ocp_.stateDim()), index);
  part.record.start = start;
  return part;
}

OpenLoopPart OpenLoopBatch::solveState(const Eigen::VectorXd& x0, long long index) const {
  const OpenLoopSolverTpl<double> solver(ocp_, options_);
  OpenLoopPart part;
  OpenLoopRecord& record = part.record;
  const Eigen::Index n = ocp_.stateDim();
  part.samples = SampleSetTpl<double>::empty(n, n);
  const auto t0 = std::chrono::steady_clock::now();
  try {
    // A start whose β continuation stalls gets the homotopy from the same position at rest.
    const auto result = solver.solve(x0, {shorthand_.atRest(x0)});
    record.converged = result.converged();
    record.status = toString(result.status);
    record.message = result.message;
    record.cost = result.cost;
    record.max_penetration = result.max_penetration;
    if (record.converged) {
      sample(result, index, stride_, until_, part.samples);
      record.samples = static_cast<long>(part.samples.size());
    }
  } catch (const NumericalError& e) {
    // Only the solver's own numerical failures make a failed record. Bad input, a logic error or
    // std::bad_alloc is not a property of this start: it propagates and ends the batch.
    record.converged = false;
    record.status = "error";
    record.message = e.what();
  }
  record.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return part;
}

void OpenLoopBatch::runScheduled(const std::vector<StartSpec>& starts,
                                 const std::function<long()>& next,
                                 const std::function<void(long, OpenLoopPart&&)>& done) const {
  const long total = static_cast<long>(starts.size());
  std::mutex mutex;  // done() is called one at a time
  parallelSchedule(threads_, total, next, [&](long i) {
    if (i >= total)
      throw InvalidArgument("open-loop batch: scheduled start index " + std::to_string(i) +
                            " >= " + std::to_string(total) + " starts");
    OpenLoopPart part = solve(starts[static_cast<std::size_t>(i)], i);
    std::lock_guard<std::mutex> lock(mutex);
    done(i, std::move(part));
  });
}

OpenLoopBatchResult OpenLoopBatch::assemble(std::vector<OpenLoopPart> parts,
                                            Eigen::Index state_dim) {
  OpenLoopBatchResult result;
  std::vector<SampleSetTpl<double>> samples;
  samples.reserve(parts.size());
  for (auto& part : parts) {
    if (part.samples.inputDim() != state_dim || part.samples.outputDim() != state_dim)
      throw InvalidArgument("open-loop batch: a part has samples R^" +
                            std::to_string(part.samples.inputDim()) + " -> R^" +
                            std::to_string(part.samples.outputDim()) + ", expected R^" +
                            std::to_string(state_dim) + " (missing part?)");
    result.seconds += part.record.seconds;
    result.records.push_back(std::move(part.record));
    samples.push_back(std::move(part.samples));
  }
  result.samples = SampleSetTpl<double>::concatenate(samples, state_dim, state_dim);
  return result;
}

OpenLoopBatchResult OpenLoopBatch::runAll(long count,
                                          const std::function<OpenLoopPart(long)>& solve_one,
                                          const std::function<void(long, long)>& progress,
                                          OpenLoopCheckpoint* checkpoint) const {
  const auto begin = std::chrono::steady_clock::now();
  std::vector<OpenLoopPart> parts(static_cast<std::size_t>(count));
  std::vector<long> todo;
  for (long i = 0; i < count; ++i) {
    auto saved = checkpoint ? checkpoint->load(i) : std::nullopt;
    if (saved)
      parts[static_cast<std::size_t>(i)] = std::move(*saved);
    else
      todo.push_back(i);
  }
  const long resumed = count - static_cast<long>(todo.size());
  std::atomic<std::size_t> next{0};
  long done = resumed;
  std::mutex mutex;
  if (progress) progress(done, count);
  parallelSchedule(
      threads_, static_cast<long>(todo.size()),
      [&] {
        if (checkpoint && checkpoint->stopRequested()) return -1L;
        const std::size_t k = next.fetch_add(1);
        return k < todo.size() ? todo[k] : -1L;
      },
      [&](long i) {
        OpenLoopPart part = solve_one(i);
        std::lock_guard<std::mutex> lock(mutex);
        if (checkpoint) checkpoint->save(i, part);
        parts[static_cast<std::size_t>(i)] = std::move(part);
        ++done;
        if (progress) progress(done, count);
      });
  // Asked to stop, the batch stops even if its last solves finished meanwhile: the work after
  // it (a fit, the next round) would not look, and everything is saved for the rerun.
  if (done < count || (checkpoint && checkpoint->stopRequested()))
    throw Interrupted("open-loop batch stopped on request: " + std::to_string(done) + " of " +
                      std::to_string(count) + " solves are saved (" + std::to_string(resumed) +
                      " of them were already)");
  OpenLoopBatchResult result = assemble(std::move(parts), ocp_.stateDim());
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  result.resumed = resumed;
  return result;
}

OpenLoopBatchResult OpenLoopBatch::run(const std::vector<StartSpec>& starts,
                                       const std::function<void(long, long)>& progress,
                                       OpenLoopCheckpoint* checkpoint) const {
  return runAll(
      static_cast<long>(starts.size()),
      [&](long i) { return solve(starts[static_cast<std::size_t>(i)], i); }, progress, checkpoint);
}

OpenLoopBatchResult OpenLoopBatch::runStates(const std::vector<Eigen::VectorXd>& states,
                                             const std::function<void(long, long)>& progress,
                                             OpenLoopCheckpoint* checkpoint) const {
  for (std::size_t i = 0; i < states.size(); ++i) {
    requireSize("states[" + std::to_string(i) + "]", states[i], ocp_.stateDim());
    requireAllFinite("states[" + std::to_string(i) + "]", states[i]);
  }
  return runAll(
      static_cast<long>(states.size()),
      [&](long i) { return solveState(states[static_cast<std::size_t>(i)], i); }, progress,
      checkpoint);
}

}  // namespace kfb
