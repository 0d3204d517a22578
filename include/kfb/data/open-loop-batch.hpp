// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_DATA_OPEN_LOOP_BATCH_HPP_
#define KFB_DATA_OPEN_LOOP_BATCH_HPP_

#include <functional>
#include <string>
#include <vector>

#include "kfb/data/fwd.hpp"
#include "kfb/data/open-loop-checkpoint.hpp"
#include "kfb/data/open-loop-part.hpp"
#include "kfb/data/sample-set.hpp"
#include "kfb/data/start-grid.hpp"
#include "kfb/data/start-shorthand.hpp"
#include "kfb/ocp/descriptor-ocp.hpp"
#include "kfb/ocp/open-loop-solver.hpp"

namespace kfb {

/// \brief The open-loop solves of a batch of starts and their (x, p) samples.
struct OpenLoopBatchResult {
  SampleSetTpl<double> samples;         ///< trajectory id = index of the start in the batch
  std::vector<OpenLoopRecord> records;  ///< one per start, in order
  double seconds = 0;                   ///< wall time of this run
  long resumed = 0;                     ///< solves loaded from the checkpoint, not solved again
  std::size_t numFailed() const;
};

/// \brief Solves the open-loop problem from many starts on a pool of threads and samples every
/// trajectory into (x, p = ∇v) pairs every `sample_step` along the spec's grid.
///
/// Each thread owns its solver; start i always yields trajectory id i and the samples are
/// assembled in start order, so the result is identical for any number of threads. A solve that
/// fails numerically (not converged, or a kfb::NumericalError) is recorded with its reason and
/// contributes no samples; the batch goes on. Any other exception (bad input such as a start
/// inside the obstacle, std::bad_alloc) ends the batch and is rethrown.
class OpenLoopBatch {
 public:
  /// \param[in] ocp the problem (copied)
  /// \param[in] shorthand how a start [dx dy vx vy] becomes a state of the problem
  /// \param[in] options the open-loop solver's options for every solve
  /// \param[in] sample_step time between samples (a multiple of the solver's output step)
  /// \param[in] sample_until last sample time (samples at t ≤ sample_until; ≥ 0)
  /// \param[in] threads 0: all hardware threads
  OpenLoopBatch(DescriptorOcpTpl<double> ocp,
                StartShorthand shorthand,
                OpenLoopOptionsTpl<double> options,
                double sample_step,
                double sample_until,
                int threads = 0);
  /// \brief The batch of the GST model: its problem makeGstOcp(model), its rigid-translation
  /// starts gstStartShorthand(model).
  OpenLoopBatch(const GstModelTpl<double>& model,
                OpenLoopOptionsTpl<double> options,
                double sample_step,
                double sample_until,
                int threads = 0);

  const DescriptorOcpTpl<double>& ocp() const { return ocp_; }

  /// \param[in] starts the starts, in the order of their trajectory ids
  /// \param[in] progress optional, called with (done, total), one call at a time
  /// \param[in] checkpoint optional: solves it has saved are loaded instead of solved, new
  ///   ones saved as they finish (OpenLoopCheckpoint; the result is the same either way)
  /// \throws Interrupted if the checkpoint asked to stop before every start was solved
  OpenLoopBatchResult run(const std::vector<StartSpec>& starts,
                          const std::function<void(long, long)>& progress = {},
                          OpenLoopCheckpoint* checkpoint = nullptr) const;

  /// \brief The same from full start states (size N each): states a closed loop visits, say,
  /// which no shorthand writes. With the solver option allow_infeasible_start they may lie
  /// inside the obstacle (the penalised problem is defined there). Trajectory id i is states[i];
  /// the records' `start` is all 0.
  OpenLoopBatchResult runStates(const std::vector<Eigen::VectorXd>& states,
                                const std::function<void(long, long)>& progress = {},
                                OpenLoopCheckpoint* checkpoint = nullptr) const;

  /// \brief One solve (thread-safe): start `index` of a batch, its samples with that id. A
  /// numerical failure (not converged, or a kfb::NumericalError) is recorded, not thrown.
  /// \throws InvalidArgument for a bad start; other exceptions pass through
  OpenLoopPart solve(const StartSpec& start, long long index) const;
  /// \brief The same from a full start state (size N); the record's `start` is all 0.
  OpenLoopPart solveState(const Eigen::VectorXd& x0, long long index) const;

  /// \brief The building block of distributed runs: the pool's threads take start indices from
  /// `next` (called concurrently; a negative index ends a thread) and hand each finished part to
  /// `done` (called one at a time, from the worker threads).
  void runScheduled(const std::vector<StartSpec>& starts,
                    const std::function<long()>& next,
                    const std::function<void(long index, OpenLoopPart&& part)>& done) const;

  /// \brief The batch result from one part per start, in start order: the same result as
  /// run(), however the parts were computed. \throws InvalidArgument if a part is missing.
  static OpenLoopBatchResult assemble(std::vector<OpenLoopPart> parts, Eigen::Index state_dim);

  /// Every `stride`-th grid point at t ≤ until of a solved trajectory, as (x, p) rows.
  static void sample(const OpenLoopResultTpl<double>& result,
                     long long id,
                     Eigen::Index stride,
                     double until,
                     SampleSetTpl<double>& out);

 private:
  /// run() and runStates(): `count` solves by `solve_one(i)` on the pool (those the checkpoint
  /// has not got), assembled in order.
  OpenLoopBatchResult runAll(long count,
                             const std::function<OpenLoopPart(long)>& solve_one,
                             const std::function<void(long, long)>& progress,
                             OpenLoopCheckpoint* checkpoint) const;

  DescriptorOcpTpl<double> ocp_;
  StartShorthand shorthand_;
  OpenLoopOptionsTpl<double> options_;
  Eigen::Index stride_;
  double until_;
  int threads_;
};

}  // namespace kfb

#endif  // KFB_DATA_OPEN_LOOP_BATCH_HPP_
