// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_TRAINING_RELATIVE_POWER_ALONG_LOOP_HPP_
#define KFB_TRAINING_RELATIVE_POWER_ALONG_LOOP_HPP_

#include <Eigen/Core>

#include "kfb/kernels/power-function.hpp"
#include "kfb/ocp/descriptor-ocp.hpp"
#include "kfb/training/fwd.hpp"

namespace kfb {

/// \brief Whether the obstacle penalty is felt at `x`: β·max C(x) ≥ −level, i.e. the penalty
/// e^{β max C} is at least e^{−level} (false for a problem without constraints).
bool nearObstacle(const DescriptorOcpTpl<double>& ocp,
                  const Eigen::Ref<const Eigen::VectorXd>& x,
                  double level);

/// \brief How far from its data a surrogate stage was where a loop passed the obstacle: the
/// largest relative power P(x)/√k(x, x) of `power` over the states (columns of `states`) where
/// the penalty is felt, β·max C(x) ≥ −level (every state of a problem without constraints).
/// NaN if no state comes that near. Elsewhere the last stage matters little: near the target
/// only the linear stage does, and the last stage's centres are far away there, so its P/√k is
/// ≈ 1 on every loop (docs/coverage.md, "Know when you are outside").
/// \throws InvalidArgument for states of the wrong size or a negative level
double maxRelativePowerNearObstacle(const PowerFunctionTpl<double>& power,
                                    const DescriptorOcpTpl<double>& ocp,
                                    const Eigen::Ref<const Eigen::MatrixXd>& states,
                                    double level = 5);

}  // namespace kfb

#endif  // KFB_TRAINING_RELATIVE_POWER_ALONG_LOOP_HPP_
