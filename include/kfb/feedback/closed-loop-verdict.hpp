// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_FEEDBACK_CLOSED_LOOP_VERDICT_HPP_
#define KFB_FEEDBACK_CLOSED_LOOP_VERDICT_HPP_

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "kfb/feedback/fwd.hpp"
#include "kfb/validation.hpp"

namespace kfb {

/// \brief When a closed loop counts as a success (Table 1, kfb robustness): it reached the
/// target, ‖x(T)‖ ≤ success_factor·‖x0‖, and it did not enter the obstacle deeper than the
/// optimal open loop from the same start does, max(C, 0) ≤ max(C*, 0) + penetration_allowance.
/// The allowance is absolute, in the units of C (length²; e.g. 1e-3·r_ob²). With a finite
/// cost_factor (kfb coverage: 1.05), the loop's cost must also stay within that factor of the
/// optimum's, J ≤ cost_factor·J*.
template <typename Scalar>
struct ClosedLoopVerdictRuleTpl {
  Scalar success_factor = Scalar(1e-2);
  Scalar penetration_allowance = Scalar(0);
  Scalar cost_factor = std::numeric_limits<Scalar>::infinity();  ///< ∞: the cost is not judged
};

/// \brief The verdict on one closed loop, with the numbers it rests on.
template <typename Scalar>
struct ClosedLoopVerdictTpl {
  Scalar final_state_ratio = 0;  ///< ‖x(T)‖ / ‖x0‖
  bool reached = false;          ///< final_state_ratio ≤ success_factor
  bool penetration_ok = false;   ///< max(C, 0) ≤ max(C*, 0) + allowance
  /// J / J* (NaN when no costs were given), and whether it is ≤ cost_factor (true when the cost
  /// is not judged: no costs given or cost_factor = ∞)
  Scalar cost_ratio = std::numeric_limits<Scalar>::quiet_NaN();
  bool cost_ok = true;
  bool success() const { return reached && penetration_ok && cost_ok; }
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

/// \brief The same, and the cost: J ≤ cost_factor·J* for the closed loop's cost J and the
/// optimum's J* > 0. A non-finite J fails when the cost is judged. \throws InvalidArgument also
/// for J* ≤ 0 or not finite, or a cost_factor < 1
template <typename Scalar, typename D0, typename D1>
ClosedLoopVerdictTpl<Scalar> judgeClosedLoop(const Eigen::MatrixBase<D0>& x0,
                                             const Eigen::MatrixBase<D1>& x_final,
                                             Scalar penetration,
                                             Scalar reference_penetration,
                                             Scalar cost,
                                             Scalar reference_cost,
                                             const ClosedLoopVerdictRuleTpl<Scalar>& rule) {
  if (!(rule.cost_factor >= Scalar(1)))
    internal::throwOutOfRange("cost_factor", rule.cost_factor, "a number >= 1 (or infinity)");
  requirePositive("reference_cost", reference_cost);
  ClosedLoopVerdictTpl<Scalar> v =
      judgeClosedLoop(x0, x_final, penetration, reference_penetration, rule);
  v.cost_ratio = cost / reference_cost;
  v.cost_ok = std::isinf(rule.cost_factor) || v.cost_ratio <= rule.cost_factor;
  return v;
}

}  // namespace kfb

#endif  // KFB_FEEDBACK_CLOSED_LOOP_VERDICT_HPP_
