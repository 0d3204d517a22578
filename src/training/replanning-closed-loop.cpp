// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/training/replanning-closed-loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "kfb/errors.hpp"
#include "kfb/feedback/plan-tracking-law.hpp"
#include "kfb/feedback/projected-feedback-law.hpp"
#include "kfb/training/relative-power-along-loop.hpp"
#include "kfb/validation.hpp"

namespace kfb {

void ReplanningOptions::validate() const {
  if (!(threshold > 0 && threshold <= 1))
    internal::throwOutOfRange("replanning threshold", threshold, "a number in (0, 1]");
  requireNonNegative("replanning near_obstacle_level", near_obstacle_level);
  requirePositive("replanning check_step", check_step);
  requireNonNegative("replanning look_ahead", look_ahead);
  requireNonNegative("replanning deviation", deviation);
  if (max_replans < 1)
    internal::throwOutOfRange("replanning max_replans", max_replans, "an integer >= 1");
}

namespace {

// The parts on one grid, each shifted to start where the one before ends and every seam once:
// one loop. At a seam the later part's control is kept (the plan's u where a plan begins).
ClosedLoopResult concatenated(const std::vector<ClosedLoopResult>& parts) {
  Eigen::Index columns = 1;
  for (const ClosedLoopResult& part : parts) columns += part.t.size() - 1;
  ClosedLoopResult out;
  out.t.resize(columns);
  out.x.resize(parts.front().x.rows(), columns);
  out.u.resize(parts.front().u.rows(), columns);
  out.max_penetration = -std::numeric_limits<double>::infinity();
  Eigen::Index at = 0;
  for (const ClosedLoopResult& part : parts) {
    const Eigen::Index k = part.t.size();
    const double seam = at > 0 ? out.t(at) : 0.0;
    out.t.segment(at, k) = part.t.array() + seam;
    out.x.middleCols(at, k) = part.x;
    out.u.middleCols(at, k) = part.u;
    at += k - 1;
    out.cost += part.cost;
    out.max_penetration = std::max(out.max_penetration, part.max_penetration);
    out.steps += part.steps;
    out.rhs_evaluations += part.rhs_evaluations;
    out.jacobian_evaluations += part.jacobian_evaluations;
    out.linear_solver_setups += part.linear_solver_setups;
    out.nonlinear_iterations += part.nonlinear_iterations;
    out.linear_iterations += part.linear_iterations;
    out.seconds += part.seconds;
    out.total_seconds += part.total_seconds;
  }
  return out;
}

// What remains of `plan` `elapsed` after its start, as the warm start of the solve over the time
// that remains: its interpolant shifted, and its β.
OpenLoopResultTpl<double> remainderOf(const OpenLoopResultTpl<double>& plan, double elapsed) {
  OpenLoopResultTpl<double> rest;
  rest.status = plan.status;
  rest.bvp = plan.bvp.tailFrom(elapsed);
  rest.betas = plan.betas;
  return rest;
}

// A time-varying law seen from a loop that starts `offset` into it: K(t + offset, x).
class TimeShiftedLaw : public FeedbackLawTpl<double> {
 public:
  TimeShiftedLaw(const FeedbackLawTpl<double>& law, double offset) : law_(law), offset_(offset) {}
  Eigen::Index stateDim() const override { return law_.stateDim(); }
  Eigen::Index controlDim() const override { return law_.controlDim(); }
  Workspace makeWorkspace() const override { return law_.makeWorkspace(); }
  void evaluate(const Eigen::Ref<const VectorXs>& x,
                Eigen::Ref<VectorXs> u,
                Workspace& workspace) const override {
    law_.evaluateAt(offset_, x, u, workspace);
  }
  void evaluateAt(double t,
                  const Eigen::Ref<const VectorXs>& x,
                  Eigen::Ref<VectorXs> u,
                  Workspace& workspace) const override {
    law_.evaluateAt(t + offset_, x, u, workspace);
  }
  bool hasJacobian() const override { return law_.hasJacobian(); }
  bool jacobian(const Eigen::Ref<const VectorXs>& x,
                Eigen::Ref<MatrixXs> du_dx,
                Workspace& workspace) const override {
    return law_.jacobian(x, du_dx, workspace);
  }

 private:
  const FeedbackLawTpl<double>& law_;
  double offset_;
};

}  // namespace

ReplanningClosedLoop::ReplanningClosedLoop(DescriptorOcpTpl<double> ocp,
                                           ClosedLoopOptions loop,
                                           OpenLoopOptionsTpl<double> open_loop,
                                           ReplanningOptions options,
                                           std::optional<DescriptorOcpTpl<double>> plant)
    : ocp_(std::move(ocp)),
      plant_(std::move(plant)),
      loop_(std::move(loop)),
      open_loop_(std::move(open_loop)),
      options_(options) {
  loop_.validate();
  options_.validate();
  requireMultipleOf("replanning check_step", options_.check_step, "the loop's output_step",
                    loop_.output_step);
  if (plant_ &&
      (plant_->stateDim() != ocp_.stateDim() || plant_->controlDim() != ocp_.controlDim()))
    throw InvalidArgument("replanning: the plant has " + std::to_string(plant_->stateDim()) +
                          " states and " + std::to_string(plant_->controlDim()) +
                          " inputs, the model " + std::to_string(ocp_.stateDim()) + " and " +
                          std::to_string(ocp_.controlDim()));
  open_loop_.allow_infeasible_start = true;
  open_loop_.output_step = loop_.output_step / 10;
}

ReplanningClosedLoop::ReplanningClosedLoop(DescriptorOcpTpl<double> ocp,
                                           ClosedLoopOptions loop,
                                           OpenLoopOptionsTpl<double> open_loop,
                                           ReplanningOptions options,
                                           FullOrderPlant full_plant)
    : ReplanningClosedLoop(std::move(ocp), std::move(loop), std::move(open_loop), options) {
  full_plant.requireMapsOnto(ocp_.stateDim(), "replanning");
  if (full_plant.ocp.controlDim() != ocp_.controlDim())
    throw InvalidArgument("replanning: the full-order plant has " +
                          std::to_string(full_plant.ocp.controlDim()) + " inputs, the model " +
                          std::to_string(ocp_.controlDim()));
  full_plant_ = std::move(full_plant);
}

Eigen::Index ReplanningClosedLoop::firstTrigger(const PowerFunctionTpl<double>& power,
                                                const Eigen::MatrixXd& states,
                                                double& worst) const {
  const Eigen::Index count = states.cols();
  Eigen::VectorXd near_power(count);  // P/√k where the penalty is felt, NaN elsewhere
  for (Eigen::Index k = 0; k < count; ++k) near_power(k) = nearPower(power, states.col(k));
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

double ReplanningClosedLoop::nearPower(const PowerFunctionTpl<double>& power,
                                       const Eigen::Ref<const Eigen::VectorXd>& x) const {
  return nearObstacle(ocp_, x, options_.near_obstacle_level) ? power.relative(x) : std::nan("");
}

ClosedLoopResult ReplanningClosedLoop::run(const FeedbackLawTpl<double>& law,
                                           const DescriptorOcpTpl<double>& ocp,
                                           const Eigen::VectorXd& x,
                                           double t0,
                                           double duration,
                                           const Disturbance& disturbance,
                                           const Measurement& measurement,
                                           bool from_anywhere) const {
  ClosedLoopOptions options = loop_;
  options.horizon = duration;
  options.allow_infeasible_start = from_anywhere;
  options.breakpoints.clear();
  // Edges on the segment's ends (a noise hold of the check step, say) are its ends already; a
  // rounding error must not make them a step of zero length.
  const double margin = 1e-9 * (1 + t0 + duration);
  for (double b : loop_.breakpoints)
    if (b - t0 > margin && b - t0 < duration - margin) options.breakpoints.push_back(b - t0);
  Disturbance d;
  if (disturbance)
    d = [&disturbance, t0](double t, Eigen::Ref<Eigen::VectorXd> out) { disturbance(t0 + t, out); };
  Measurement m;
  if (measurement)
    m = [&measurement, t0](double t, const Eigen::Ref<const Eigen::VectorXd>& state,
                           Eigen::Ref<Eigen::VectorXd> out) { measurement(t0 + t, state, out); };
  return ClosedLoopSimulator(ocp, options).simulate(law, x, d, m);
}

ClosedLoopResult ReplanningClosedLoop::runOnPlant(const FeedbackLawTpl<double>& law,
                                                  const Eigen::VectorXd& x,
                                                  double t0,
                                                  const Disturbance& disturbance,
                                                  const Measurement& measurement) const {
  if (!full_plant_)
    return run(law, plant(), x, t0, options_.check_step, disturbance, measurement, t0 > 0);
  const ProjectedFeedbackLawTpl<double> projected(law, full_plant_->projector, full_plant_->blocks);
  return run(projected, plant(), x, t0, options_.check_step, disturbance, measurement, t0 > 0);
}

bool ReplanningClosedLoop::replan(const Eigen::VectorXd& x,
                                  double t,
                                  double horizon,
                                  const Anchors& anchors,
                                  const OpenLoopResultTpl<double>* previous,
                                  ReplannedLoop& result,
                                  OpenLoopResultTpl<double>& plan,
                                  CollocationWorkspace& workspace) const {
  result.replanned_at = t;
  ++result.replans;
  result.plan_converged = false;
  const OpenLoopSolverTpl<double> solver(ocp_.withHorizon(horizon - t), open_loop_);
  const auto t0 = std::chrono::steady_clock::now();
  try {
    const std::vector<Eigen::VectorXd> starts =
        anchors ? anchors(x) : std::vector<Eigen::VectorXd>{};
    plan = previous ? solver.solve(x, *previous, starts, workspace)
                    : solver.solve(x, starts, workspace);
    result.plan_status = toString(plan.status);
    result.plan_converged = plan.converged();
    if (plan.converged() && plan.strategy == OpenLoopSolverTpl<double>::kWarmStartStrategy)
      ++result.warm_replans;
  } catch (const NumericalError& e) {
    result.plan_status = std::string("error: ") + e.what();
  }
  result.plan_seconds +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result.plan_converged;
}

ReplannedLoop ReplanningClosedLoop::simulate(const FeedbackLawTpl<double>& law,
                                             const PowerFunctionTpl<double>& power,
                                             const Eigen::MatrixXd& gain,
                                             const Eigen::VectorXd& x0,
                                             const Anchors& anchors,
                                             const Disturbance& disturbance,
                                             const Measurement& measurement) const {
  if (power.inputDim() != ocp_.stateDim())
    throw InvalidArgument("replanning: the power function has input dimension " +
                          std::to_string(power.inputDim()) + ", expected the problem's " +
                          std::to_string(ocp_.stateDim()));
  if (disturbance || measurement || plant_ || full_plant_)
    return simulatePerturbed(law, power, gain, x0, anchors, disturbance, measurement);
  // On the nominal plant the law's loop is its own prediction: simulated once, it tells every
  // check what that check would predict.
  ReplannedLoop result;
  result.loop = ClosedLoopSimulator(ocp_, loop_).simulate(law, x0);
  const Eigen::Index k = firstTrigger(power, result.loop.x, result.trigger_power);
  result.replanned_at = std::nan("");
  const double horizon = result.loop.t(result.loop.t.size() - 1);
  if (k < 0 || k + 1 >= result.loop.t.size()) return result;
  const double t_plan = result.loop.t(k);
  // The law's loop up to the check, simulated again to that time for its exact cost.
  std::optional<ClosedLoopResult> prefix;
  if (k > 0) prefix = run(law, ocp_, x0, 0, t_plan, {}, {}, false);
  const Eigen::VectorXd x_plan = prefix ? Eigen::VectorXd(prefix->x.rightCols(1)) : x0;
  OpenLoopResultTpl<double> plan;
  CollocationWorkspace workspace;
  if (!replan(x_plan, t_plan, horizon, anchors, nullptr, result, plan, workspace))
    return result;  // the law goes on
  const PlanTrackingLawTpl<double> tracking(plan.t, plan.x, plan.u, gain);
  const ClosedLoopResult tracked = run(tracking, ocp_.withHorizon(horizon - t_plan), x_plan, t_plan,
                                       horizon - t_plan, {}, {}, true);
  result.loop = prefix ? concatenated({*prefix, tracked}) : tracked;
  return result;
}

ReplannedLoop ReplanningClosedLoop::simulatePerturbed(const FeedbackLawTpl<double>& law,
                                                      const PowerFunctionTpl<double>& power,
                                                      const Eigen::MatrixXd& gain,
                                                      const Eigen::VectorXd& x0,
                                                      const Anchors& anchors,
                                                      const Disturbance& disturbance,
                                                      const Measurement& measurement) const {
  const double horizon = loop_.horizon > 0 ? loop_.horizon : double(ocp_.horizon());
  const auto checks = requireMultipleOf("the loop's horizon", horizon, "replanning check_step",
                                        options_.check_step);
  ReplannedLoop result;
  result.replanned_at = result.trigger_power = std::nan("");
  std::vector<ClosedLoopResult> done;  // the loop so far, check by check
  std::optional<PlanTrackingLawTpl<double>> tracking;
  std::optional<OpenLoopResultTpl<double>> last_plan;  // the plan `tracking` follows
  double plan_start = 0, plan_scale = 0;  // when the plan began, and the norm of its start
  Eigen::VectorXd x = x0, seen(x0.size());
  CollocationWorkspace workspace;  // the replans' factor storage, allocated once for the loop
  for (Eigen::Index k = 0; k < checks; ++k) {
    const double t = double(k) * options_.check_step;
    seen = x;
    if (measurement) measurement(t, x, seen);
    const Eigen::VectorXd z = observed(seen);  // the controller's view of the state
    bool replan_now = false;
    if (tracking) {  // off the plan: a disturbance or the model's error pushed the plant away
      replan_now = result.replans < options_.max_replans &&
                   (z - tracking->stateAt(t - plan_start)).norm() > options_.deviation * plan_scale;
    } else if (result.replans == 0) {  // the law's nominal prediction from the measured state
      double window = nearPower(power, z);
      const double ahead = std::min(options_.look_ahead, horizon - t);
      if (ahead >= loop_.output_step) {
        const Eigen::MatrixXd predicted = run(law, ocp_, z, t, ahead, {}, {}, true).x;
        for (Eigen::Index j = 0; j < predicted.cols(); ++j)
          window = std::fmax(window, nearPower(power, predicted.col(j)));
      }
      replan_now = window >= options_.threshold;
      result.trigger_power = replan_now ? window : std::fmax(result.trigger_power, window);
    }
    if (replan_now) {
      OpenLoopResultTpl<double> plan;
      const double first = result.replanned_at;
      std::optional<OpenLoopResultTpl<double>> remainder;
      if (last_plan && options_.warm_start) remainder = remainderOf(*last_plan, t - plan_start);
      const bool converged = replan(z, t, horizon, anchors, remainder ? &*remainder : nullptr,
                                    result, plan, workspace);
      if (!std::isnan(first)) result.replanned_at = first;
      tracking.reset();
      last_plan.reset();
      if (converged) {
        tracking.emplace(plan.t, plan.x, plan.u, gain);
        plan_start = t;
        plan_scale = z.norm();
        last_plan = std::move(plan);
      }
    }
    ClosedLoopResult part = tracking ? runOnPlant(TimeShiftedLaw(*tracking, t - plan_start), x, t,
                                                  disturbance, measurement)
                                     : runOnPlant(law, x, t, disturbance, measurement);
    x = part.x.rightCols(1);
    done.push_back(std::move(part));
  }
  result.loop = concatenated(done);
  return result;
}

}  // namespace kfb
