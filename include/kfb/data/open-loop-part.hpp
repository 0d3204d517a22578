// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_DATA_OPEN_LOOP_PART_HPP_
#define KFB_DATA_OPEN_LOOP_PART_HPP_

#include <string>

#include "kfb/data/fwd.hpp"
#include "kfb/data/sample-set.hpp"
#include "kfb/data/start-grid.hpp"

namespace kfb {

/// \file
/// \brief What one solve of an OpenLoopBatch gave: the unit a checkpoint saves.

/// \brief What one solve of a batch gave.
struct OpenLoopRecord {
  StartSpec start;  ///< the shorthand start (all 0 for a batch of full states: runStates())
  bool converged = false;
  std::string status;   ///< BvpStatus name, or "error" (a kfb::NumericalError was thrown)
  std::string message;  ///< the solver's message or the exception's
  double cost = 0, max_penetration = 0, seconds = 0;
  long samples = 0;  ///< samples this trajectory contributed
};

/// \brief One start's solve: its record and, if it converged, its samples.
struct OpenLoopPart {
  OpenLoopRecord record;
  SampleSetTpl<double> samples;  ///< trajectory id = the start's index in the batch
};

}  // namespace kfb

#endif  // KFB_DATA_OPEN_LOOP_PART_HPP_
