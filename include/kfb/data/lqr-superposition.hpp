// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_DATA_LQR_SUPERPOSITION_HPP_
#define KFB_DATA_LQR_SUPERPOSITION_HPP_

#include <vector>

#include "kfb/data/fwd.hpp"
#include "kfb/data/open-loop-batch.hpp"
#include "kfb/data/sample-set.hpp"
#include "kfb/data/start-grid.hpp"
#include "kfb/data/start-shorthand.hpp"

namespace kfb {

/// \brief The LQR-stage data (docs/benchmark.md §5): the obstacle-free problem is linear in x0 and
/// a start [dx dy vx vy] is dx·e₁ + dy·e₂ + vx·e₃ + vy·e₄ in the four unit starts of the
/// shorthand, so four solves give every trajectory: x(t) = Σ cᵢ xᵢ(t), p(t) = Σ cᵢ pᵢ(t).
///
/// Solves the four unit starts (obstacle-free, `options.with_obstacle` is ignored), then samples
/// the superposed trajectory of each start every `sample_step` up to `sample_until`; trajectory
/// id = index of the start.
/// `basis` receives the four solves' records. \throws NumericalError if a unit solve fails.
SampleSetTpl<double> lqrSuperposedSamples(const DescriptorOcpTpl<double>& ocp,
                                          const StartShorthand& shorthand,
                                          OpenLoopOptionsTpl<double> options,
                                          const std::vector<StartSpec>& starts,
                                          double sample_step,
                                          double sample_until,
                                          std::vector<OpenLoopRecord>* basis = nullptr);
/// \brief The same for the GST model (makeGstOcp(model), gstStartShorthand(model)).
SampleSetTpl<double> lqrSuperposedSamples(const GstModelTpl<double>& model,
                                          OpenLoopOptionsTpl<double> options,
                                          const std::vector<StartSpec>& starts,
                                          double sample_step,
                                          double sample_until,
                                          std::vector<OpenLoopRecord>* basis = nullptr);

}  // namespace kfb

#endif  // KFB_DATA_LQR_SUPERPOSITION_HPP_
