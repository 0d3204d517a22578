// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_FEEDBACK_FWD_HPP_
#define KFB_FEEDBACK_FWD_HPP_

/// \file
/// \brief Forward declarations of feedback/ (feedback laws and the closed loop) and their `double`
/// aliases, with those of the modules it builds on.

#include "kfb/kernels/fwd.hpp"
#include "kfb/ocp/fwd.hpp"

namespace kfb {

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
template <typename Scalar>
class ProjectedFeedbackLawTpl;
template <typename Scalar>
class PlanTrackingLawTpl;
class ClosedLoopSimulator;
template <typename Scalar>
struct ClosedLoopVerdictRuleTpl;
template <typename Scalar>
struct ClosedLoopVerdictTpl;

using FeedbackLaw = FeedbackLawTpl<double>;
using LqrFeedbackLaw = LqrFeedbackLawTpl<double>;
using SurrogateFeedbackLaw = SurrogateFeedbackLawTpl<double>;
using BoxLimitedFeedbackLaw = BoxLimitedFeedbackLawTpl<double>;
using FunctionFeedbackLaw = FunctionFeedbackLawTpl<double>;
using ProjectedFeedbackLaw = ProjectedFeedbackLawTpl<double>;
using PlanTrackingLaw = PlanTrackingLawTpl<double>;
using ClosedLoopVerdictRule = ClosedLoopVerdictRuleTpl<double>;
using ClosedLoopVerdict = ClosedLoopVerdictTpl<double>;

}  // namespace kfb

#endif  // KFB_FEEDBACK_FWD_HPP_
