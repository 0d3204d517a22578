// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_TRAINING_REPLANNING_CLOSED_LOOP_HPP_
#define KFB_TRAINING_REPLANNING_CLOSED_LOOP_HPP_

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "kfb/feedback/closed-loop.hpp"
#include "kfb/kernels/power-function.hpp"
#include "kfb/ocp/descriptor-ocp.hpp"
#include "kfb/ocp/open-loop-solver.hpp"
#include "kfb/training/full-order-plant.hpp"
#include "kfb/training/fwd.hpp"

namespace kfb {

/// \brief When a surrogate law hands over to an online open-loop solve (docs/coverage.md, "Acting
/// on P: replanning").
struct ReplanningOptions {
  /// Replan once the relative power P(x)/√k(x, x) of the surrogate's last stage reaches this (in
  /// (0, 1]) at a predicted state where the penalty is felt (β·max C ≥ −near_obstacle_level).
  double threshold = 0.3;
  double near_obstacle_level = 5;
  /// Every `check_step` (> 0, a multiple of the loop's output step) the controller predicts its
  /// own loop `look_ahead` (≥ 0) ahead on the nominal model and checks the predicted states.
  double check_step = 0.05;
  double look_ahead = 1.5;
  /// Once a plan is tracked, a check that finds the measured state further than
  /// deviation·‖x(t_plan)‖ (≥ 0) from the plan replans from there, up to max_replans (≥ 1)
  /// solves per loop — a disturbance or a model error the plan did not foresee. The default,
  /// 0.1 % (above the tracking's own error on the nominal plant), replans at nearly every check
  /// of a perturbed plant: a receding-horizon controller, each solve warm-started (below), for
  /// the first max_replans checks after the handover (5 time units at the default), then the
  /// last plan is tracked to the end; 0 replans at every check. The nominal plant stays on its
  /// plan and replans once.
  double deviation = 1e-3;
  int max_replans = 100;
  /// Such a replan is first warm-started by the last plan's remainder (BvpSolution::tailFrom):
  /// near the new optimum when the deviation is small, one Newton sequence at the final β. The
  /// cold strategies (β continuation, start homotopy) follow if it fails, or alone if false.
  bool warm_start = true;

  /// \throws InvalidArgument naming the option out of range.
  void validate() const;
};

/// \brief A loop of a law that may have handed over to an open-loop plan: on [0, replanned_at]
/// the law's loop, after it the loop that tracks the plan solved from the state there.
struct ReplannedLoop {
  ClosedLoopResult loop;  ///< the whole loop on [0, T] (the cost and penetration of both parts)
  /// When the first plan took over (NaN: never; the loop is the law's alone).
  double replanned_at;
  int replans = 0;  ///< online solves (plans started from a check)
  /// The largest predicted relative power near the obstacle at the check that replanned, or
  /// over the whole loop if none did (NaN: the loop never came near the obstacle).
  double trigger_power;
  bool plan_converged = false;  ///< of the last solve; a failed first solve keeps the law's loop
  std::string plan_status;      ///< the last solve's status, or "error: …" (empty: no solve)
  double plan_seconds = 0;      ///< wall time of the online open-loop solves
  /// Replans (after the first plan) that converged from the warm start by the last plan's
  /// remainder, without the cold strategies.
  int warm_replans = 0;
};

/// \brief The closed loop of a surrogate law that knows when it is outside its data: it watches
/// the relative power of its last stage along its own predicted loop and, when the loop is about
/// to pass the obstacle where the data do not reach, solves the open-loop problem from the
/// current state over the remaining horizon and tracks that plan, u = u*(t) − G (x − x*(t))
/// (PlanTrackingLawTpl), for the rest of the horizon — replanning when the plant leaves the plan
/// (ReplanningOptions::deviation).
///
/// The prediction is the nominal model's: on the nominal plant it is the loop itself, so a
/// check at t that looks `look_ahead` ahead sees exactly the states the loop would reach. The
/// online solve is not real-time (0.1–1 s against a loop that moves up to 10 units/s); the
/// simulation lets the plant wait for it, and its wall time is reported.
class ReplanningClosedLoop {
 public:
  /// Anchors of the start homotopy for a state (StartShorthand::atRest, say); may be empty.
  using Anchors = std::function<std::vector<Eigen::VectorXd>(const Eigen::VectorXd&)>;

  /// \param[in] ocp the plant, its cost and horizon T
  /// \param[in] loop the simulator's options (horizon 0: the OCP's)
  /// \param[in] open_loop the online solves' options (a start inside the obstacle is allowed:
  ///   the plant is where it is; the plan's grid is a tenth of the loop's output step, for
  ///   its linear interpolation)
  /// \param[in] options when to replan
  /// \param[in] plant the plant the loop runs on, if not `ocp` (a mismatched one: the
  ///   controller predicts and plans on `ocp`, the model it knows); of `ocp`'s sizes
  /// \throws InvalidArgument for options out of range or a plant of other sizes
  ReplanningClosedLoop(DescriptorOcpTpl<double> ocp,
                       ClosedLoopOptions loop,
                       OpenLoopOptionsTpl<double> open_loop,
                       ReplanningOptions options,
                       std::optional<DescriptorOcpTpl<double>> plant = std::nullopt);
  /// \brief The loop of a reduced model's controller on the full-order plant it reduces: the
  /// controller sees z = diag(P, …) x of the plant's state x, predicts, checks the power and the
  /// plan's deviation, and plans on `ocp` (the reduced model) in z; its laws act on the plant
  /// through the projection (ProjectedFeedbackLawTpl). simulate() takes the law, the power
  /// function and the gain of `ocp`, and a start and hooks of the plant.
  /// \throws InvalidArgument as above, or for a full plant whose projector does not map its
  /// state onto `ocp`'s
  ReplanningClosedLoop(DescriptorOcpTpl<double> ocp,
                       ClosedLoopOptions loop,
                       OpenLoopOptionsTpl<double> open_loop,
                       ReplanningOptions options,
                       FullOrderPlant full_plant);

  /// \param[in] law the surrogate's law  \param[in] power its last stage's power function
  /// \param[in] gain the tracking gain G (m × N; the LQR gain, say)
  /// \param[in] x0 the plant's start (full-order with a FullOrderPlant; may lie inside the
  ///   obstacle only if the law's loop allows it)
  /// \param[in] anchors the start homotopy's anchors for the state where the plan starts
  /// \param[in] disturbance, measurement perturb the plant and what the controller sees, as
  ///   for ClosedLoopSimulator::simulate (empty: none). With either, the loop runs check by
  ///   check: each check predicts from the measured state on the nominal model, and the plant
  ///   moves on under the disturbance. Without, the law's loop is its own prediction and is
  ///   simulated once (the same loop, cheaper) — unless the plant is not the model.
  /// \throws InvalidArgument for sizes that do not fit or a horizon that is not a multiple of
  /// check_step (with a perturbation); NumericalError when CVODE fails
  ReplannedLoop simulate(const FeedbackLawTpl<double>& law,
                         const PowerFunctionTpl<double>& power,
                         const Eigen::MatrixXd& gain,
                         const Eigen::VectorXd& x0,
                         const Anchors& anchors = {},
                         const Disturbance& disturbance = {},
                         const Measurement& measurement = {}) const;

 private:
  /// simulate() with a disturbance, a measurement hook or another plant: check by check.
  ReplannedLoop simulatePerturbed(const FeedbackLawTpl<double>& law,
                                  const PowerFunctionTpl<double>& power,
                                  const Eigen::MatrixXd& gain,
                                  const Eigen::VectorXd& x0,
                                  const Anchors& anchors,
                                  const Disturbance& disturbance,
                                  const Measurement& measurement) const;
  /// P(x)/√k(x, x) where the penalty is felt, NaN elsewhere.
  double nearPower(const PowerFunctionTpl<double>& power,
                   const Eigen::Ref<const Eigen::VectorXd>& x) const;
  /// The loop of `law` on `ocp` from x at time t0 for `duration`, the hooks and breakpoints
  /// shifted by t0; a start inside the obstacle is allowed if `from_anywhere`.
  ClosedLoopResult run(const FeedbackLawTpl<double>& law,
                       const DescriptorOcpTpl<double>& ocp,
                       const Eigen::VectorXd& x,
                       double t0,
                       double duration,
                       const Disturbance& disturbance,
                       const Measurement& measurement,
                       bool from_anywhere) const;
  /// Solves the open loop from x at time t over the rest of the horizon into `plan` — first
  /// from `previous`, if given (the last plan's remainder over that time); records the time,
  /// status and wall time in `result`; whether it converged. A loop's replans share `workspace`.
  bool replan(const Eigen::VectorXd& x,
              double t,
              double horizon,
              const Anchors& anchors,
              const OpenLoopResultTpl<double>* previous,
              ReplannedLoop& result,
              OpenLoopResultTpl<double>& plan,
              CollocationWorkspace& workspace) const;
  /// The first check (a column of the loop's grid) whose look-ahead window reaches the
  /// threshold, or −1; `worst` gets that window's (or the whole loop's) largest power.
  Eigen::Index firstTrigger(const PowerFunctionTpl<double>& power,
                            const Eigen::MatrixXd& states,
                            double& worst) const;

  /// The plant the loop runs on.
  const DescriptorOcpTpl<double>& plant() const {
    return full_plant_ ? full_plant_->ocp : plant_ ? *plant_ : ocp_;
  }
  /// A state of the plant as the controller sees it: z = diag(P, …) x on a full-order plant.
  Eigen::VectorXd observed(const Eigen::VectorXd& x) const {
    return full_plant_ ? Eigen::VectorXd(full_plant_->project(x)) : x;
  }
  /// The loop of the controller's `law` on the plant, from x at time t0 (see run()).
  ClosedLoopResult runOnPlant(const FeedbackLawTpl<double>& law,
                              const Eigen::VectorXd& x,
                              double t0,
                              const Disturbance& disturbance,
                              const Measurement& measurement) const;

  DescriptorOcpTpl<double> ocp_;
  std::optional<DescriptorOcpTpl<double>> plant_;
  std::optional<FullOrderPlant> full_plant_;
  ClosedLoopOptions loop_;
  OpenLoopOptionsTpl<double> open_loop_;
  ReplanningOptions options_;
};

}  // namespace kfb

#endif  // KFB_TRAINING_REPLANNING_CLOSED_LOOP_HPP_
