// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/training/relative-power-along-loop.hpp"

#include <cmath>

#include "kfb/errors.hpp"
#include "kfb/validation.hpp"

namespace kfb {

bool nearObstacle(const DescriptorOcpTpl<double>& ocp,
                  const Eigen::Ref<const Eigen::VectorXd>& x,
                  double level) {
  return ocp.hasConstraints() && ocp.penalty().beta() * ocp.maxConstraint(x) >= -level;
}

double maxRelativePowerNearObstacle(const PowerFunctionTpl<double>& power,
                                    const DescriptorOcpTpl<double>& ocp,
                                    const Eigen::Ref<const Eigen::MatrixXd>& states,
                                    double level) {
  requireNonNegative("near-obstacle level", level);
  if (states.cols() > 0 && states.rows() != ocp.stateDim())
    throw InvalidArgument("loop states have " + std::to_string(states.rows()) +
                          " rows, expected the problem's " + std::to_string(ocp.stateDim()));
  double worst = std::nan("");  // never near
  for (Eigen::Index k = 0; k < states.cols(); ++k)
    if (!ocp.hasConstraints() || nearObstacle(ocp, states.col(k), level))
      worst = std::fmax(worst, power.relative(states.col(k)));
  return worst;
}

}  // namespace kfb
