// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_DATA_OPEN_LOOP_CHECKPOINT_HPP_
#define KFB_DATA_OPEN_LOOP_CHECKPOINT_HPP_

#include <optional>

#include "kfb/data/fwd.hpp"
#include "kfb/data/open-loop-part.hpp"

namespace kfb {

/// \brief Where a batch keeps the solves it finished, so that an interrupted run resumes.
///
/// OpenLoopBatch::run() and runStates() given a checkpoint first load() every solve, run only
/// those it has not got, and save() each part as it finishes; the assembled result is the one
/// an uninterrupted run gives, bit for bit. When stopRequested() turns true they hand out no
/// further solve, let the running ones finish and be saved, and throw kfb::Interrupted (even if
/// the last solves finished meanwhile: the caller's next step would not look). The
/// kfb command line implements it with one pair of files per solve (docs/pipeline.md,
/// "Checkpoints"); an implementation in memory or in a database works the same way.
class OpenLoopCheckpoint {
 public:
  virtual ~OpenLoopCheckpoint() = default;
  /// \brief The saved part of solve `index`, or nothing: not saved, or not to be kept (a failed
  /// solve to be retried, a corrupt record) — the batch then solves it. Called one at a time.
  virtual std::optional<OpenLoopPart> load(long index) = 0;
  /// \brief Keeps the finished part of solve `index`. Called one at a time, from the worker
  /// that solved it; an exception ends the batch.
  virtual void save(long index, const OpenLoopPart& part) = 0;
  /// \brief Whether to stop handing out solves (a signal, a deadline). Called concurrently.
  virtual bool stopRequested() const { return false; }
};

}  // namespace kfb

#endif  // KFB_DATA_OPEN_LOOP_CHECKPOINT_HPP_
