// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_OCP_FWD_HPP_
#define KFB_OCP_FWD_HPP_

/// \file
/// \brief Forward declarations of ocp/ (the optimal control problem) and their `double` aliases,
/// with those of the modules it builds on.

#include "kfb/bvp/fwd.hpp"
#include "kfb/fem/fwd.hpp"

namespace kfb {

template <typename Scalar>
class StateConstraintsTpl;
template <typename Scalar>
class BallObstacleTpl;
template <typename Scalar>
class ReducedBallObstacleTpl;
template <typename Scalar>
class BoundConstraintsTpl;
template <typename Scalar>
class ExponentialPenaltyTpl;
template <typename Scalar>
class DescriptorLuTpl;
template <typename Scalar>
class DescriptorOcpTpl;
template <typename Scalar>
class LyapunovSolverTpl;
template <typename Scalar>
struct CareSolutionTpl;
template <typename Scalar>
class CareSolverTpl;
template <typename Scalar>
class LqrTpl;
template <typename Scalar>
class PenalizedPmpProblemTpl;
template <typename Scalar>
struct OpenLoopOptionsTpl;
template <typename Scalar>
struct OpenLoopAttemptTpl;
template <typename Scalar>
struct OpenLoopResultTpl;
template <typename Scalar>
class OpenLoopSolverTpl;

using StateConstraints = StateConstraintsTpl<double>;
using BallObstacle = BallObstacleTpl<double>;
using ReducedBallObstacle = ReducedBallObstacleTpl<double>;
using BoundConstraints = BoundConstraintsTpl<double>;
using ExponentialPenalty = ExponentialPenaltyTpl<double>;
using DescriptorLu = DescriptorLuTpl<double>;
using DescriptorOcp = DescriptorOcpTpl<double>;
using LyapunovSolver = LyapunovSolverTpl<double>;
using CareSolution = CareSolutionTpl<double>;
using CareSolver = CareSolverTpl<double>;
using Lqr = LqrTpl<double>;
using PenalizedPmpProblem = PenalizedPmpProblemTpl<double>;
using OpenLoopOptions = OpenLoopOptionsTpl<double>;
using OpenLoopAttempt = OpenLoopAttemptTpl<double>;
using OpenLoopResult = OpenLoopResultTpl<double>;
using OpenLoopSolver = OpenLoopSolverTpl<double>;

}  // namespace kfb

#endif  // KFB_OCP_FWD_HPP_
