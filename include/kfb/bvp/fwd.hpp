// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_BVP_FWD_HPP_
#define KFB_BVP_FWD_HPP_

/// \file
/// \brief Forward declarations of bvp/ (the generic two-point BVP solver) and their `double`
/// aliases.

namespace kfb {

template <typename Scalar>
struct SeparatedBoundaryConditionsTpl;
template <typename Scalar>
struct BvpSolutionTpl;
template <typename Scalar>
struct CollocationOptionsTpl;
template <typename Scalar>
class AlmostBlockDiagonalSolverTpl;
template <typename Scalar>
class CollocationWorkspaceTpl;

using SeparatedBoundaryConditions = SeparatedBoundaryConditionsTpl<double>;
using BvpSolution = BvpSolutionTpl<double>;
using CollocationOptions = CollocationOptionsTpl<double>;
using AlmostBlockDiagonalSolver = AlmostBlockDiagonalSolverTpl<double>;
using CollocationWorkspace = CollocationWorkspaceTpl<double>;

}  // namespace kfb

#endif  // KFB_BVP_FWD_HPP_
