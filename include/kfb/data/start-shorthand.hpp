// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_DATA_START_SHORTHAND_HPP_
#define KFB_DATA_START_SHORTHAND_HPP_

#include <array>
#include <vector>

#include <Eigen/Core>

#include "kfb/data/fwd.hpp"
#include "kfb/data/start-grid.hpp"

namespace kfb {

/// \brief How a four-number start [dx dy vx vy] (StartSpec) becomes a state: the state entries
/// each of the four values goes to; every other entry is 0. For the GST model it is a rigid
/// translation (gstStartShorthand(): every x, every y displacement, every x, every y velocity,
/// docs/benchmark.md §5); an imported model defines its own in problem.json (`start_shorthand`).
/// A direction with no entries (dy and vy of a chain along x) contributes nothing. An entry may
/// carry a weight (the value times the weight goes to it): how a rigid translation reads in the
/// mass-orthonormal coordinates of a reduced model (CraigBamptonReductionTpl::orthonormalized()).
///
/// The map is linear, so the obstacle-free trajectories of all starts follow from the four unit
/// starts (lqrSuperposedSamples()).
struct StartShorthand {
  std::array<std::vector<int>, 4> entries;
  /// The weight of each entry, in the order of `entries`; empty: every weight is 1.
  std::array<std::vector<double>, 4> weights;

  /// \brief The state x0 of size n. \throws InvalidArgument for an entry outside [0, n), weights
  /// that are not one per entry, or a start that is not finite
  Eigen::VectorXd apply(const StartSpec& start, Eigen::Index n) const;
  /// \brief x with the entries of the velocity directions (vx, vy) set to 0: the same
  /// configuration at rest, whose optimum a start homotopy continues to x
  /// (OpenLoopSolverTpl::solve(x0, anchors)). \throws InvalidArgument for an entry outside x
  Eigen::VectorXd atRest(const Eigen::VectorXd& x) const;
};

/// \brief The GST model's shorthand: apply() gives GstModel::startState().
StartShorthand gstStartShorthand(const GstModelTpl<double>& model);

}  // namespace kfb

#endif  // KFB_DATA_START_SHORTHAND_HPP_
