// SPDX-License-Identifier: BSD-3-Clause
// The loop that replans where its surrogate's data end, on a small case: a surrogate fitted on
// two trajectories from rest, a start moving fast onto the ball (outside the data) and a start at
// rest on them.
#include <cmath>

#include <gtest/gtest.h>

#include "kfb/data/lqr-superposition.hpp"
#include "kfb/data/open-loop-batch.hpp"
#include "kfb/errors.hpp"
#include "kfb/feedback/force-pulses.hpp"
#include "kfb/feedback/projected-feedback-law.hpp"
#include "kfb/feedback/surrogate-feedback-law.hpp"
#include "kfb/fem/gst-model.hpp"
#include "kfb/kernels/multi-stage-trainer.hpp"
#include "kfb/kernels/power-function.hpp"
#include "kfb/ocp/gst-ocp.hpp"
#include "kfb/ocp/lqr.hpp"
#include "kfb/ocp/reduced-gst-ocp.hpp"
#include "kfb/training/relative-power-along-loop.hpp"
#include "kfb/training/replanning-closed-loop.hpp"
#include "kfb_test/expect-error.hpp"

namespace {

struct ReplanningCase {
  kfb::GstModel model;
  kfb::DescriptorOcp ocp = kfb::makeGstOcp(model);
  kfb::MultiStageSurrogate surrogate{1, 1};
  Eigen::MatrixXd gain = kfb::Lqr(ocp).gain();

  ReplanningCase() {
    const auto lqr = kfb::lqrSuperposedSamples(
        model, kfb::OpenLoopOptions(), {{8, 4, 0, 0}, {9, 0, 0, 0}, {3, 5, 1, -1}}, 0.5, 16.0);
    kfb::MultiStageTrainer trainer(ocp.stateDim(), ocp.stateDim());
    kfb::StageSpecTpl<double> linear;
    linear.vkoga.max_centers = 36;
    trainer.addStage(linear, lqr.x, lqr.y);
    const auto rest = kfb::OpenLoopBatch(model, kfb::OpenLoopOptions(), 0.1, 3.0, 2)
                          .run({{8, 4, 0, 0}, {9, 0, 0, 0}})
                          .samples;
    kfb::StageSpecTpl<double> stage;
    stage.kernel = kfb::KernelType::kLinearGaussian;
    stage.gamma = 0.1;
    stage.vkoga.max_centers = 40;
    trainer.addStage(stage, rest.x, rest.y, rest.trajectory);
    surrogate = trainer.surrogate();
  }
};

const ReplanningCase& replanningCase() {
  static const ReplanningCase c;
  return c;
}

kfb::ReplanningClosedLoop replanning(const ReplanningCase& c, kfb::ReplanningOptions options = {}) {
  return kfb::ReplanningClosedLoop(c.ocp, kfb::ClosedLoopOptions(), kfb::OpenLoopOptions(),
                                   options);
}

// From the moving start the law's own loop passes the ball far from the data: the loop replans at
// the first check (every 0.05) whose next 1.5 time units hold a state near the ball (β·max C ≥ −5)
// with relative power ≥ 0.3 — found here state by state — and from there it is the open-loop
// optimum over the rest of the horizon, solved here on its own: the same cost after the seam, and
// less penetration than the law alone.
TEST(ReplanningClosedLoop, HandsOverToTheOptimumFromTheFirstCheckThatSeesTheDataEnd) {
  const ReplanningCase& c = replanningCase();
  const kfb::SurrogateFeedbackLaw law(c.surrogate, c.ocp);
  const kfb::PowerFunction power(c.surrogate.stages().back());
  const Eigen::VectorXd x0 = c.model.startState(7.5, 4, 0, -9);
  const auto alone = kfb::ClosedLoopSimulator(c.ocp).simulate(law, x0);
  Eigen::Index expected = -1;
  for (Eigen::Index k = 0; k < alone.t.size() && expected < 0; k += 5)
    for (Eigen::Index j = k; j < alone.t.size() && j <= k + 150; ++j)
      if (kfb::nearObstacle(c.ocp, alone.x.col(j), 5) && power.relative(alone.x.col(j)) >= 0.3) {
        expected = k;
        break;
      }
  ASSERT_GE(expected, 0) << "the moving start must leave the data near the ball";

  const auto replanned = replanning(c).simulate(law, power, c.gain, x0);
  ASSERT_TRUE(replanned.plan_converged) << replanned.plan_status;
  EXPECT_DOUBLE_EQ(replanned.replanned_at, alone.t(expected));
  EXPECT_GE(replanned.trigger_power, 0.3);
  EXPECT_GT(replanned.plan_seconds, 0);
  ASSERT_EQ(replanned.loop.t.size(), alone.t.size());
  EXPECT_NEAR(replanned.loop.t(replanned.loop.t.size() - 1), c.ocp.horizon(), 1e-12);
  for (Eigen::Index k = 0; k <= expected; ++k)
    EXPECT_LE((replanned.loop.x.col(k) - alone.x.col(k)).norm(), 1e-5 * x0.norm()) << k;

  // The optimum from the state at the seam over what remains of the horizon.
  const double rest = c.ocp.horizon() - replanned.replanned_at;
  const kfb::DescriptorOcp rest_ocp(c.ocp.E(), c.ocp.A(), c.ocp.D(), c.ocp.Q(), c.ocp.R(), rest,
                                    c.ocp.penalty());
  kfb::OpenLoopOptions fine;
  fine.output_step = 0.001;
  fine.allow_infeasible_start = true;
  const auto optimum =
      kfb::OpenLoopSolver(rest_ocp, fine).solve(Eigen::VectorXd(replanned.loop.x.col(expected)));
  ASSERT_TRUE(optimum.converged());
  kfb::ClosedLoopOptions before;
  before.horizon = replanned.replanned_at;
  const double prefix_cost =
      expected > 0 ? kfb::ClosedLoopSimulator(c.ocp, before).simulate(law, x0).cost : 0.0;
  EXPECT_NEAR(replanned.loop.cost - prefix_cost, optimum.cost, 1e-3 * optimum.cost);
  for (Eigen::Index k = expected; k < replanned.loop.t.size(); ++k)
    EXPECT_LE((replanned.loop.x.col(k) - optimum.x.col(10 * (k - expected))).norm(),
              1e-4 * x0.norm())
        << k;
  EXPECT_LT(replanned.loop.max_penetration, alone.max_penetration);
  EXPECT_LT(replanned.loop.cost, alone.cost);
}

// Where the data reach, nothing changes: the loop from a training start passes the ball on its
// data (x0,2 enters it, as its optimum does), so there is no replan and the loop is the law's.
TEST(ReplanningClosedLoop, LeavesALoopOnItsDataAlone) {
  const ReplanningCase& c = replanningCase();
  const kfb::SurrogateFeedbackLaw law(c.surrogate, c.ocp);
  const kfb::PowerFunction power(c.surrogate.stages().back());
  const Eigen::VectorXd x0 = c.model.startState(9, 0, 0, 0);
  const auto replanned = replanning(c).simulate(law, power, c.gain, x0);
  const auto alone = kfb::ClosedLoopSimulator(c.ocp).simulate(law, x0);
  EXPECT_TRUE(std::isnan(replanned.replanned_at));
  EXPECT_TRUE(replanned.plan_status.empty());
  EXPECT_LT(replanned.trigger_power, 0.3);
  EXPECT_EQ(replanned.loop.x, alone.x);
  EXPECT_EQ(replanned.loop.cost, alone.cost);
}

// Replans only when the plant is 5 % off its plan (not at every check), at most 5 times: a few
// solves per loop.
kfb::ReplanningOptions onDeviation(bool warm_start = true) {
  kfb::ReplanningOptions o;
  o.deviation = 0.05;
  o.max_replans = 5;
  o.warm_start = warm_start;
  return o;
}

// Plans to the online tolerance of kfb robustness (coverage.replanning.plan_tol), 1e-4.
kfb::ReplanningClosedLoop shortReplanning(const ReplanningCase& c,
                                          std::vector<double> breakpoints = {},
                                          kfb::ReplanningOptions options = onDeviation()) {
  kfb::ClosedLoopOptions loop;
  loop.horizon = 4;  // long enough to pass the ball, short enough for a check-by-check run
  loop.breakpoints = std::move(breakpoints);
  kfb::OpenLoopOptions online;
  online.rel_tol = 1e-4;
  return kfb::ReplanningClosedLoop(c.ocp, loop, online, options);
}

// Check by check (the path a disturbance takes; here one that is zero) and the nominal shortcut
// (the law's loop as its own prediction) are the same loop.
TEST(ReplanningClosedLoop, ChecksOneByOneAgreeWithTheNominalShortcut) {
  const ReplanningCase& c = replanningCase();
  const kfb::SurrogateFeedbackLaw law(c.surrogate, c.ocp);
  const kfb::PowerFunction power(c.surrogate.stages().back());
  const Eigen::VectorXd x0 = c.model.startState(7.5, 4, 0, -9);
  // The default options: the tracking's own error on the nominal plant is below their deviation.
  const auto replanning = shortReplanning(c, {}, {});
  const auto nominal = replanning.simulate(law, power, c.gain, x0);
  const kfb::Disturbance zero = [](double, Eigen::Ref<Eigen::VectorXd>) {};
  const auto checked = replanning.simulate(law, power, c.gain, x0, {}, zero);
  ASSERT_TRUE(nominal.plan_converged);
  ASSERT_TRUE(checked.plan_converged);
  EXPECT_EQ(checked.replans, 1);
  EXPECT_DOUBLE_EQ(checked.replanned_at, nominal.replanned_at);
  EXPECT_NEAR(checked.trigger_power, nominal.trigger_power, 1e-6);
  ASSERT_EQ(checked.loop.t.size(), nominal.loop.t.size());
  EXPECT_LE((checked.loop.t - nominal.loop.t).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LE((checked.loop.x - nominal.loop.x).cwiseAbs().maxCoeff(), 1e-5 * x0.norm());
  EXPECT_NEAR(checked.loop.cost, nominal.loop.cost, 1e-5 * nominal.loop.cost);
}

// A push the controller cannot foresee: from a training start, which never replans, a downward
// pulse on the gripper at t = 0.5 drives the body onto the ball away from the data. The loop
// replans after the push began, not before, and from the pushed state.
TEST(ReplanningClosedLoop, ReplansAfterAnUnforeseenPush) {
  const ReplanningCase& c = replanningCase();
  const kfb::SurrogateFeedbackLaw law(c.surrogate, c.ocp);
  const kfb::PowerFunction power(c.surrogate.stages().back());
  const Eigen::VectorXd x0 = c.model.startState(8, 4, 0, 0);
  const std::vector<kfb::ForcePulse> pulses = {{0.5, 0.3, Eigen::Vector2d(-20, -250)}};
  const auto replanning = shortReplanning(c, kfb::pulseEdges(pulses));
  ASSERT_TRUE(std::isnan(replanning.simulate(law, power, c.gain, x0).replanned_at));
  const auto pushed =
      replanning.simulate(law, power, c.gain, x0, {}, kfb::forcePulses(c.ocp.D(), pulses));
  ASSERT_FALSE(std::isnan(pushed.replanned_at)) << "the push must drive the loop off its data";
  EXPECT_GT(pushed.replanned_at, 0.5);
  EXPECT_TRUE(pushed.plan_converged) << pushed.plan_status;
  EXPECT_NEAR(pushed.loop.t(pushed.loop.t.size() - 1), 4.0, 1e-12);
}

// Pushes while a plan is tracked (the first one goes on after the handover, a second one comes
// later) move the plant off it: the loop replans from the pushed state, warm-started by the plan's
// remainder (BvpSolution::tailFrom), which converges without the cold strategies; the first plan
// had no plan before it and was solved cold.
TEST(ReplanningClosedLoop, PushesOffThePlanReplanWarmFromItsRemainder) {
  const ReplanningCase& c = replanningCase();
  const kfb::SurrogateFeedbackLaw law(c.surrogate, c.ocp);
  const kfb::PowerFunction power(c.surrogate.stages().back());
  const Eigen::VectorXd x0 = c.model.startState(8, 4, 0, 0);
  const std::vector<kfb::ForcePulse> pulses = {{0.5, 0.3, Eigen::Vector2d(-20, -250)},
                                               {2.0, 0.1, Eigen::Vector2d(60, 60)}};
  const auto replanning = shortReplanning(c, kfb::pulseEdges(pulses));
  const auto pushed =
      replanning.simulate(law, power, c.gain, x0, {}, kfb::forcePulses(c.ocp.D(), pulses));
  EXPECT_GT(pushed.replanned_at, 0.5);
  ASSERT_GE(pushed.replans, 2) << "the pushes must move the plant off its plan";
  EXPECT_TRUE(pushed.plan_converged) << pushed.plan_status;
  EXPECT_GE(pushed.warm_replans, 1);
  EXPECT_EQ(pushed.warm_replans, pushed.replans - 1);
  // Cold replans reach the same plans: the same loop.
  const auto cold = shortReplanning(c, kfb::pulseEdges(pulses), onDeviation(false))
                        .simulate(law, power, c.gain, x0, {}, kfb::forcePulses(c.ocp.D(), pulses));
  EXPECT_EQ(cold.warm_replans, 0);
  ASSERT_EQ(cold.replans, pushed.replans);
  ASSERT_EQ(cold.loop.x.cols(), pushed.loop.x.cols());
  EXPECT_LE((cold.loop.x - pushed.loop.x).cwiseAbs().maxCoeff(), 1e-4 * x0.norm());
  EXPECT_NEAR(cold.loop.cost, pushed.loop.cost, 1e-4 * cold.loop.cost);
}

// deviation 0 replans at every check, a receding-horizon controller: from the handover after the
// push on, each check replans — from the last plan's remainder — until max_replans solves. The
// default, 0.1 %, replans while the push acts and leaves the plant on its plan once it is over.
TEST(ReplanningClosedLoop, ARecedingPlanReplansAtEveryCheckFromItsRemainder) {
  const ReplanningCase& c = replanningCase();
  const kfb::SurrogateFeedbackLaw law(c.surrogate, c.ocp);
  const kfb::PowerFunction power(c.surrogate.stages().back());
  const Eigen::VectorXd x0 = c.model.startState(8, 4, 0, 0);
  const std::vector<kfb::ForcePulse> pulses = {{0.5, 0.3, Eigen::Vector2d(-20, -250)}};
  const kfb::Disturbance push = kfb::forcePulses(c.ocp.D(), pulses);
  kfb::ReplanningOptions every_check;
  every_check.deviation = 0;
  every_check.max_replans = 8;
  const auto receding = shortReplanning(c, kfb::pulseEdges(pulses), every_check)
                            .simulate(law, power, c.gain, x0, {}, push);
  EXPECT_GT(receding.replanned_at, 0.5);
  EXPECT_EQ(receding.replans, 8);
  EXPECT_EQ(receding.warm_replans, 7);
  EXPECT_TRUE(receding.plan_converged) << receding.plan_status;
  kfb::ReplanningOptions defaults;
  defaults.max_replans = 8;
  const auto while_pushed = shortReplanning(c, kfb::pulseEdges(pulses), defaults)
                                .simulate(law, power, c.gain, x0, {}, push);
  EXPECT_DOUBLE_EQ(while_pushed.replanned_at, receding.replanned_at);
  EXPECT_GE(while_pushed.replans, 2);
  EXPECT_LT(while_pushed.replans, 8);
  EXPECT_EQ(while_pushed.warm_replans, while_pushed.replans - 1);
  // Both follow the push more closely than replanning on a 5 % deviation.
  const auto on_deviation =
      shortReplanning(c, kfb::pulseEdges(pulses)).simulate(law, power, c.gain, x0, {}, push);
  EXPECT_LE(receding.loop.max_penetration, on_deviation.loop.max_penetration + 1e-6);
  EXPECT_LE(while_pushed.loop.max_penetration, on_deviation.loop.max_penetration + 1e-6);
}

// The full-order plant of a reduction that keeps every mode (the full problem in the
// mass-orthonormal coordinates z = P x, x = T z): the controller that predicts, checks and plans
// in z on the reduced problem runs the loop of the full-order controller — the same checks replan,
// to the same plans. Its law is the full law through the lift, K(T z); the threshold is so low
// that a check replans wherever the penalty is felt ahead, so both power functions agree on it.
TEST(ReplanningClosedLoop, OnAnExactReductionsFullOrderPlantItRunsTheFullOrderLoop) {
  const ReplanningCase& c = replanningCase();
  const kfb::SurrogateFeedbackLaw law(c.surrogate, c.ocp);
  const kfb::PowerFunction power(c.surrogate.stages().back());
  const auto cb = kfb::reduceGstModel(c.model, c.model.numReducedDofs() - 2).orthonormalized();
  const kfb::DescriptorOcp reduced = kfb::makeReducedGstOcp(c.model, cb);
  const kfb::ProjectedFeedbackLaw reduced_law(law, cb.basis(), 2);
  const Eigen::MatrixXd centers = kfb::FullOrderPlant{c.ocp, cb.basis(), cb.projector(), 2}.project(
      c.surrogate.stages().back().centers().transpose());
  const kfb::PowerFunction reduced_power(c.surrogate.stages().back().kernel(), centers.transpose());
  kfb::ReplanningOptions options = onDeviation();
  options.threshold = 1e-12;
  options.max_replans = 2;
  kfb::ClosedLoopOptions loop;
  loop.horizon = 3;
  const std::vector<kfb::ForcePulse> pulses = {{0.5, 0.3, Eigen::Vector2d(-20, -250)}};
  loop.breakpoints = kfb::pulseEdges(pulses);
  kfb::OpenLoopOptions online;
  online.rel_tol = 1e-4;
  const kfb::Disturbance push = kfb::forcePulses(c.ocp.D(), pulses);
  const Eigen::VectorXd x0 = c.model.startState(8, 4, 0, 0);
  const auto full = kfb::ReplanningClosedLoop(c.ocp, loop, online, options)
                        .simulate(law, power, c.gain, x0, {}, push);
  const auto seen_reduced =
      kfb::ReplanningClosedLoop(reduced, loop, online, options,
                                kfb::FullOrderPlant{c.ocp, cb.basis(), cb.projector(), 2})
          .simulate(reduced_law, reduced_power, kfb::Lqr(reduced).gain(), x0, {}, push);
  ASSERT_TRUE(full.plan_converged) << full.plan_status;
  ASSERT_TRUE(seen_reduced.plan_converged) << seen_reduced.plan_status;
  EXPECT_EQ(seen_reduced.replans, full.replans);
  EXPECT_EQ(seen_reduced.warm_replans, full.warm_replans);
  EXPECT_DOUBLE_EQ(seen_reduced.replanned_at, full.replanned_at);
  ASSERT_EQ(seen_reduced.loop.x.rows(), c.ocp.stateDim()) << "the loop runs on the full plant";
  ASSERT_EQ(seen_reduced.loop.x.cols(), full.loop.x.cols());
  EXPECT_LE((seen_reduced.loop.x - full.loop.x).cwiseAbs().maxCoeff(), 1e-5 * x0.norm());
  EXPECT_NEAR(seen_reduced.loop.cost, full.loop.cost, 1e-5 * full.loop.cost);
  EXPECT_THROW(kfb::ReplanningClosedLoop(reduced, loop, online, options,
                                         kfb::FullOrderPlant{c.ocp, cb.basis(), cb.projector(), 1}),
               kfb::InvalidArgument);
}

TEST(ReplanningClosedLoop, RefusesOptionsOutOfRange) {
  const ReplanningCase& c = replanningCase();
  kfb::ReplanningOptions o;
  o.threshold = 0;
  EXPECT_TRUE(kfb_test::throwsWith<kfb::InvalidArgument>([&] { replanning(c, o); },
                                                         {"replanning threshold", "(0, 1]"}));
  o = {};
  o.check_step = 0.015;
  EXPECT_TRUE(kfb_test::throwsWith<kfb::InvalidArgument>(
      [&] { replanning(c, o); }, {"replanning check_step", "multiple", "output_step"}));
  o = {};
  o.look_ahead = -1;
  EXPECT_TRUE(kfb_test::throwsWith<kfb::InvalidArgument>([&] { replanning(c, o); },
                                                         {"replanning look_ahead"}));
  const kfb::SurrogateFeedbackLaw law(c.surrogate, c.ocp);
  const kfb::PowerFunction wrong(kfb::Kernel::gaussian(1.0), Eigen::MatrixXd::Zero(2, 3));
  EXPECT_TRUE(kfb_test::throwsWith<kfb::InvalidArgument>(
      [&] { replanning(c).simulate(law, wrong, c.gain, c.model.startState(8, 4, 0, 0)); },
      {"power function", "input dimension 3"}));
}

}  // namespace
