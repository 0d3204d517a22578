// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/training/relative-power-along-loop.hpp"

#include <cmath>

#include "kfb/errors.hpp"
#include "kfb/validation.hpp"

namespace kfb {

double maxRelativePowerNearObstacle(const PowerFunctionTpl<double>& power,
                                    const DescriptorOcpTpl<double>& ocp,
                                    const Eigen::Ref<const Eigen::MatrixXd>& states,
                                    double level) {
  requireNonNegative("near-obstacle level", level);
  if (states.cols() > 0 && states.rows() != ocp.stateDim())
    throw InvalidArgument("loop states have " + std::to_string(states.rows()) +
                          " rows, expected the problem's " + std::to_string(ocp.stateDim()));
  const double near = ocp.hasConstraints() ? -level / ocp.penalty().beta() : -HUGE_VAL;
  double worst = std::nan("");  // never near
  for (Eigen::Index k = 0; k < states.cols(); ++k)
    if (!ocp.hasConstraints() || ocp.maxConstraint(states.col(k)) >= near)
      worst = std::fmax(worst, power.relative(states.col(k)));
  return worst;
}

}  // namespace kfb
