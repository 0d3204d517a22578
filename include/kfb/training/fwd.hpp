// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_TRAINING_FWD_HPP_
#define KFB_TRAINING_FWD_HPP_

/// \file
/// \brief Forward declarations of training/ (algorithms that combine data, kernels and feedback:
/// closed-loop-driven aggregation, and the loop that replans where its surrogate's data end),
/// with those of the modules it builds on.

#include "kfb/data/fwd.hpp"
#include "kfb/feedback/fwd.hpp"

namespace kfb {

struct AggregationOptions;
struct AggregationPick;
struct AggregationRound;
struct AggregationResult;
class ClosedLoopAggregation;
struct ReplanningOptions;
struct ReplannedLoop;
class ReplanningClosedLoop;

}  // namespace kfb

#endif  // KFB_TRAINING_FWD_HPP_
