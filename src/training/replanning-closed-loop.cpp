// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/training/replanning-closed-loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <utility>

#include "kfb/errors.hpp"
#include "kfb/feedback/plan-tracking-law.hpp"
#include "kfb/training/relative-power-along-loop.hpp"
#include "kfb/validation.hpp"

namespace kfb {

void ReplanningOptions::validate() const {
  if (!(threshold > 0 && threshold <= 1))
    internal::throwOutOfRange("replanning threshold", threshold, "a number in (0, 1]");
  requireNonNegative("replanning near_obstacle_level", near_obstacle_level);
  requirePositive("replanning check_step", check_step);
  requireNonNegative("replanning look_ahead", look_ahead);
}

namespace {

// The same problem over another horizon (the time that remains when the plan starts).
DescriptorOcpTpl<double> withHorizon(const DescriptorOcpTpl<double>& ocp, double horizon) {
  std::optional<ExponentialPenaltyTpl<double>> penalty;
  if (ocp.hasConstraints()) penalty = ocp.penalty();
  return DescriptorOcpTpl<double>(ocp.E(), ocp.A(), ocp.D(), ocp.Q(), ocp.R(), horizon,
                                  std::move(penalty));
}

// `first` on its grid up to its end, then `second` (which starts where `first` ends) shifted by
// that time: one loop of both parts.
ClosedLoopResult concatenated(const ClosedLoopResult& first, const ClosedLoopResult& second) {
  const Eigen::Index k1 = first.t.size(), k2 = second.t.size() - 1;  // the seam once
  ClosedLoopResult out;
  const double seam = first.t(k1 - 1);
  out.t.resize(k1 + k2);
  out.t << first.t, second.t.tail(k2).array() + seam;
  out.x.resize(first.x.rows(), k1 + k2);
  out.x << first.x, second.x.rightCols(k2);
  out.u.resize(first.u.rows(), k1 + k2);
  out.u << first.u.leftCols(k1 - 1), second.u.leftCols(k2 + 1);  // the plan's u at the seam
  out.cost = first.cost + second.cost;
  out.max_penetration = std::max(first.max_penetration, second.max_penetration);
  out.steps = first.steps + second.steps;
  out.rhs_evaluations = first.rhs_evaluations + second.rhs_evaluations;
  out.jacobian_evaluations = first.jacobian_evaluations + second.jacobian_evaluations;
  out.linear_solver_setups = first.linear_solver_setups + second.linear_solver_setups;
  out.nonlinear_iterations = first.nonlinear_iterations + second.nonlinear_iterations;
  out.linear_iterations = first.linear_iterations + second.linear_iterations;
  out.seconds = first.seconds + second.seconds;
  out.total_seconds = first.total_seconds + second.total_seconds;
  return out;
}

}  // namespace

ReplanningClosedLoop::ReplanningClosedLoop(DescriptorOcpTpl<double> ocp,
                                           ClosedLoopOptions loop,
                                           OpenLoopOptionsTpl<double> open_loop,
                                           ReplanningOptions options)
    : ocp_(std::move(ocp)),
      loop_(std::move(loop)),
      open_loop_(std::move(open_loop)),
      options_(options) {
  loop_.validate();
  options_.validate();
  requireMultipleOf("replanning check_step", options_.check_step, "the loop's output_step",
                    loop_.output_step);
  open_loop_.allow_infeasible_start = true;
  open_loop_.output_step = loop_.output_step / 10;
}

Eigen::Index ReplanningClosedLoop::firstTrigger(const PowerFunctionTpl<double>& power,
                                                const Eigen::MatrixXd& states,
                                                double& worst) const {
  const Eigen::Index count = states.cols();
  Eigen::VectorXd near_power(count);  // P/√k where the penalty is felt, NaN elsewhere
  for (Eigen::Index k = 0; k < count; ++k)
    near_power(k) = nearObstacle(ocp_, states.col(k), options_.near_obstacle_level)
                        ? power.relative(states.col(k))
                        : std::nan("");
  const auto stride =
      static_cast<Eigen::Index>(std::llround(options_.check_step / loop_.output_step));
  const auto ahead =
      static_cast<Eigen::Index>(std::llround(options_.look_ahead / loop_.output_step));
  worst = std::nan("");
  for (Eigen::Index k = 0; k < count; k += stride) {
    double window = std::nan("");
    for (Eigen::Index j = k; j < std::min(count, k + ahead + 1); ++j)
      window = std::fmax(window, near_power(j));
    if (window >= options_.threshold) {
      worst = window;
      return k;
    }
  }
  for (Eigen::Index k = 0; k < count; ++k) worst = std::fmax(worst, near_power(k));
  return -1;
}

ReplannedLoop ReplanningClosedLoop::simulate(const FeedbackLawTpl<double>& law,
                                             const PowerFunctionTpl<double>& power,
                                             const Eigen::MatrixXd& gain,
                                             const Eigen::VectorXd& x0,
                                             const Anchors& anchors) const {
  if (power.inputDim() != ocp_.stateDim())
    throw InvalidArgument("replanning: the power function has input dimension " +
                          std::to_string(power.inputDim()) + ", expected the problem's " +
                          std::to_string(ocp_.stateDim()));
  ReplannedLoop result;
  result.loop = ClosedLoopSimulator(ocp_, loop_).simulate(law, x0);  // the nominal prediction
  const Eigen::Index k = firstTrigger(power, result.loop.x, result.trigger_power);
  result.replanned_at = std::nan("");
  const double horizon = result.loop.t(result.loop.t.size() - 1);
  if (k < 0 || k + 1 >= result.loop.t.size()) return result;
  const double t_plan = result.loop.t(k);
  result.replanned_at = t_plan;

  // The law's loop up to the check, simulated again to that time for its exact cost.
  ClosedLoopOptions before = loop_;
  before.horizon = t_plan;
  std::optional<ClosedLoopResult> prefix;
  if (k > 0) prefix = ClosedLoopSimulator(ocp_, before).simulate(law, x0);
  const Eigen::VectorXd x_plan = prefix ? Eigen::VectorXd(prefix->x.rightCols(1)) : x0;

  const DescriptorOcpTpl<double> rest = withHorizon(ocp_, horizon - t_plan);
  const OpenLoopSolverTpl<double> solver(rest, open_loop_);
  const auto t0 = std::chrono::steady_clock::now();
  OpenLoopResultTpl<double> plan;
  try {
    plan = anchors ? solver.solve(x_plan, anchors(x_plan)) : solver.solve(x_plan);
    result.plan_status = toString(plan.status);
    result.plan_converged = plan.converged();
  } catch (const NumericalError& e) {
    result.plan_status = std::string("error: ") + e.what();
  }
  result.plan_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!result.plan_converged) return result;  // no plan: the law goes on

  ClosedLoopOptions after = loop_;
  after.horizon = horizon - t_plan;
  after.allow_infeasible_start = true;  // the plant may already be inside
  const PlanTrackingLawTpl<double> tracking(plan.t, plan.x, plan.u, gain);
  const ClosedLoopResult tracked = ClosedLoopSimulator(rest, after).simulate(tracking, x_plan);
  result.loop = prefix ? concatenated(*prefix, tracked) : tracked;
  return result;
}

}  // namespace kfb
