// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/training/full-order-plant.hpp"

#include <string>

#include "kfb/errors.hpp"

namespace kfb {

namespace {

// diag(m, …, m) · states, with `blocks` copies of m.
Eigen::MatrixXd blockDiagonalTimes(const Eigen::MatrixXd& m,
                                   int blocks,
                                   const Eigen::MatrixXd& states) {
  Eigen::MatrixXd out(blocks * m.rows(), states.cols());
  for (int b = 0; b < blocks; ++b)
    out.middleRows(b * m.rows(), m.rows()).noalias() =
        m * states.middleRows(b * m.cols(), m.cols());
  return out;
}

}  // namespace

Eigen::MatrixXd FullOrderPlant::project(const Eigen::MatrixXd& states) const {
  return blockDiagonalTimes(projector, blocks, states);
}

Eigen::MatrixXd FullOrderPlant::lift(const Eigen::MatrixXd& states) const {
  return blockDiagonalTimes(basis, blocks, states);
}

void FullOrderPlant::requireMapsOnto(Eigen::Index reduced_dim, const std::string& what) const {
  const Eigen::Index n = ocp.stateDim();
  if (blocks < 1 || basis.rows() * blocks != n || basis.cols() * blocks != reduced_dim ||
      projector.rows() != basis.cols() || projector.cols() != basis.rows())
    throw InvalidArgument(what + ": the full-order plant's basis (" + std::to_string(basis.rows()) +
                          "x" + std::to_string(basis.cols()) + ") and projector (" +
                          std::to_string(projector.rows()) + "x" +
                          std::to_string(projector.cols()) + ") in " + std::to_string(blocks) +
                          " blocks do not map its N = " + std::to_string(n) + " to the problem's " +
                          std::to_string(reduced_dim));
}

}  // namespace kfb
