// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_FEEDBACK_CLOSED_LOOP_VERDICT_HPP_
#define KFB_FEEDBACK_CLOSED_LOOP_VERDICT_HPP_

#include <algorithm>

#include <Eigen/Core>

#include "kfb/feedback/fwd.hpp"
#include "kfb/validation.hpp"

namespace kfb {

/// \brief When a closed loop counts as a success (Table 1, kfb robustness): it reached the
/// target, ‖x(T)‖ ≤ success_factor·‖x0‖, and it did not enter the obstacle deeper than the
/// optimal open loop from the same start does, max(C, 0) ≤ max(C*, 0) + penetration_allowance.
/// The allowance is absolute, in the units of C (length²; e.g. 1e-3·r_ob²).
template <typename Scalar>
struct ClosedLoopVerdictRuleTpl {
  Scalar success_factor = Scalar(1e-2);
  Scalar penetration_allowance = Scalar(0);
};

/// \brief The verdict on one closed loop, with the numbers it rests on.
template <typename Scalar>
struct ClosedLoopVerdictTpl {
  Scalar final_state_ratio = 0;  ///< ‖x(T)‖ / ‖x0‖
  bool reached = false;          ///< final_state_ratio ≤ success_factor
  bool penetration_ok = false;   ///< max(C, 0) ≤ max(C*, 0) + allowance
  bool success() const { return reached && penetration_ok; }
};

/// \brief Judges a closed loop. \param[in] x0, x_final start and final state (same size)
/// \param[in] penetration max C of the closed loop \param[in] reference_penetration max C* of
/// the open-loop optimum \param[in] rule the thresholds. A non-finite input gives a failed verdict
/// (a loop that blew up). \throws InvalidArgument for sizes that differ or a bad rule
template <typename Scalar, typename D0, typename D1>
ClosedLoopVerdictTpl<Scalar> judgeClosedLoop(const Eigen::MatrixBase<D0>& x0,
                                             const Eigen::MatrixBase<D1>& x_final,
                                             Scalar penetration,
                                             Scalar reference_penetration,
                                             const ClosedLoopVerdictRuleTpl<Scalar>& rule) {
  requirePositive("success_factor", rule.success_factor);
  requireNonNegative("penetration_allowance", rule.penetration_allowance);
  requireSize("x_final", x_final, x0.size());
  ClosedLoopVerdictTpl<Scalar> v;
  v.final_state_ratio = x_final.norm() / x0.norm();
  // Every comparison with NaN is false: a NaN ratio or penetration fails its test.
  v.reached = v.final_state_ratio <= rule.success_factor;
  v.penetration_ok = std::max(penetration, Scalar(0)) <=
                     std::max(reference_penetration, Scalar(0)) + rule.penetration_allowance;
  return v;
}

}  // namespace kfb

#endif  // KFB_FEEDBACK_CLOSED_LOOP_VERDICT_HPP_
