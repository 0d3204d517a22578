// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_FWD_HPP_
#define KFB_FWD_HPP_

/// \file
/// \brief Forward declarations of the class templates and their `double` aliases.

namespace kfb {

template <typename Scalar>
class StructuredMeshTpl;
template <typename Scalar>
struct PlaneStressMaterialTpl;
template <typename Scalar>
class Q1ElementTpl;
template <typename Scalar>
class FemAssemblerTpl;
template <typename Scalar>
class GripperCouplingTpl;
template <typename Scalar>
struct GstParametersTpl;
template <typename Scalar>
class GstModelTpl;
template <typename Scalar>
class BallObstacleTpl;
template <typename Scalar>
class ExponentialPenaltyTpl;
template <typename Scalar>
struct ModalSpectrumTpl;
template <typename Scalar>
class LyapunovSolverTpl;
template <typename Scalar>
struct CareSolutionTpl;
template <typename Scalar>
class CareSolverTpl;
template <typename Scalar>
class LqrTpl;
template <typename Scalar>
struct SeparatedBoundaryConditionsTpl;
template <typename Scalar>
struct BvpSolutionTpl;
template <typename Scalar>
struct CollocationOptionsTpl;
template <typename Scalar>
class PenalizedPmpProblemTpl;
template <typename Scalar>
struct OpenLoopOptionsTpl;
template <typename Scalar>
struct OpenLoopResultTpl;
template <typename Scalar>
class OpenLoopSolverTpl;
template <typename Scalar>
class AlmostBlockDiagonalSolverTpl;
class KluSolver;
template <typename Scalar>
class KernelTpl;
template <typename Scalar>
class KernelExpansionTpl;
template <typename Scalar>
struct VkogaOptionsTpl;
template <typename Scalar>
struct VkogaResultTpl;
template <typename Scalar>
class VkogaTpl;
template <typename Scalar>
class MultiStageSurrogateTpl;
template <typename Scalar>
class GammaCrossValidationTpl;
template <typename Scalar>
struct SampleSetTpl;
template <typename Scalar>
class FeedbackLawTpl;
template <typename Scalar>
class LqrFeedbackLawTpl;
template <typename Scalar>
class SurrogateFeedbackLawTpl;
template <typename Scalar>
class BoxLimitedFeedbackLawTpl;
template <typename Scalar>
class FunctionFeedbackLawTpl;
class ClosedLoopSimulator;
template <typename Scalar>
struct ClosedLoopVerdictRuleTpl;
template <typename Scalar>
struct ClosedLoopVerdictTpl;

using StructuredMesh = StructuredMeshTpl<double>;
using PlaneStressMaterial = PlaneStressMaterialTpl<double>;
using Q1Element = Q1ElementTpl<double>;
using FemAssembler = FemAssemblerTpl<double>;
using GripperCoupling = GripperCouplingTpl<double>;
using GstParameters = GstParametersTpl<double>;
using GstModel = GstModelTpl<double>;
using BallObstacle = BallObstacleTpl<double>;
using ExponentialPenalty = ExponentialPenaltyTpl<double>;
using ModalSpectrum = ModalSpectrumTpl<double>;
using LyapunovSolver = LyapunovSolverTpl<double>;
using CareSolution = CareSolutionTpl<double>;
using CareSolver = CareSolverTpl<double>;
using Lqr = LqrTpl<double>;
using SeparatedBoundaryConditions = SeparatedBoundaryConditionsTpl<double>;
using BvpSolution = BvpSolutionTpl<double>;
using CollocationOptions = CollocationOptionsTpl<double>;
using AlmostBlockDiagonalSolver = AlmostBlockDiagonalSolverTpl<double>;
using PenalizedPmpProblem = PenalizedPmpProblemTpl<double>;
using OpenLoopOptions = OpenLoopOptionsTpl<double>;
using OpenLoopResult = OpenLoopResultTpl<double>;
using OpenLoopSolver = OpenLoopSolverTpl<double>;
using Kernel = KernelTpl<double>;
using KernelExpansion = KernelExpansionTpl<double>;
using VkogaOptions = VkogaOptionsTpl<double>;
using VkogaResult = VkogaResultTpl<double>;
using Vkoga = VkogaTpl<double>;
using MultiStageSurrogate = MultiStageSurrogateTpl<double>;
using GammaCrossValidation = GammaCrossValidationTpl<double>;
using SampleSet = SampleSetTpl<double>;
using FeedbackLaw = FeedbackLawTpl<double>;
using LqrFeedbackLaw = LqrFeedbackLawTpl<double>;
using SurrogateFeedbackLaw = SurrogateFeedbackLawTpl<double>;
using BoxLimitedFeedbackLaw = BoxLimitedFeedbackLawTpl<double>;
using FunctionFeedbackLaw = FunctionFeedbackLawTpl<double>;
using ClosedLoopVerdictRule = ClosedLoopVerdictRuleTpl<double>;
using ClosedLoopVerdict = ClosedLoopVerdictTpl<double>;

}  // namespace kfb

#endif  // KFB_FWD_HPP_
