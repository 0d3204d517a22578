// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/ocp/open-loop-solver.hpp"

#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "kfb/feedback/closed-loop.hpp"
#include "kfb/feedback/lqr-feedback-law.hpp"
#include "kfb/ocp/gst-ocp.hpp"
#include "kfb/ocp/lqr.hpp"
#include "kfb/ocp/penalized-pmp.hpp"
#include "kfb_test/eigen-matchers.hpp"

namespace {

using kfb::OpenLoopOptions;
using kfb::OpenLoopSolver;

TEST(OpenLoop, ObstacleFreeProblemReproducesTheLqr) {
  const kfb::GstModel model;
  const kfb::Lqr lqr(model);
  OpenLoopOptions o;
  o.with_obstacle = false;
  o.rel_tol = 1e-8;
  const OpenLoopSolver solver(model, o);
  for (const auto& s : {std::array<double, 4>{8, 4, 0, 0}, {8, 4, 0, -10}}) {
    const Eigen::VectorXd x0 = model.startState(s[0], s[1], s[2], s[3]);
    const auto r = solver.solve(x0);
    ASSERT_TRUE(r.converged()) << r.message;
    const double v = lqr.value(x0);
    // Horizon truncation: 0 ≤ v_∞(x0) − v_T(x0) ≤ v_∞(x(T)) = x(T)ᵀPx(T).
    const Eigen::VectorXd xt = r.x.col(r.x.cols() - 1);
    const double truncation = lqr.value(xt);
    EXPECT_LT(truncation, 1e-12 * v) << "T = 22 is long: the tail is negligible";
    EXPECT_NEAR(r.cost, v, truncation + 1e-7 * v);
    // p(0) = ∇v_T(x0) → 2P x0.
    const Eigen::VectorXd p0 = r.p.col(0);
    EXPECT_LT((p0 - lqr.valueGradient(x0)).norm(), 1e-6 * p0.norm());
    EXPECT_EQ(r.t.size(), 2201);
    EXPECT_NEAR(r.t(2200), 22.0, 1e-12);
  }
}

// The LQR value as terminal cost, x(T)ᵀPx(T), is the cost of the problem without constraints
// beyond T (Bellman): over any horizon the optimum is then the infinite-horizon one — cost
// x0ᵀPx0, p(0) = 2Px0, and x(T) where the LQR law's closed loop is at T. Without it the
// short horizon's optimum is cheaper and ends elsewhere.
TEST(OpenLoop, TheLqrValueAsTerminalCostGivesTheInfiniteHorizonOptimumOverAnyHorizon) {
  const kfb::GstModel model;
  const kfb::DescriptorOcp ocp = kfb::makeGstOcp(model);
  const kfb::Lqr lqr(ocp);
  OpenLoopOptions o;
  o.with_obstacle = false;
  o.rel_tol = 1e-8;
  kfb::ClosedLoopOptions loop;
  loop.with_obstacle = false;
  loop.rel_tol = 1e-10;
  loop.abs_tol = 1e-12;
  const Eigen::VectorXd x0 = model.startState(8, 4, 0, -10);
  const double v = lqr.value(x0);
  for (const double horizon : {1.0, 3.0}) {
    const kfb::DescriptorOcp short_ocp = ocp.withHorizon(horizon);
    const auto r = OpenLoopSolver(short_ocp.withTerminalCost(lqr.p()), o).solve(x0);
    ASSERT_TRUE(r.converged()) << r.message;
    EXPECT_NEAR(r.cost, v, 1e-9 * v) << "T = " << horizon;
    EXPECT_LT((r.p.col(0) - lqr.valueGradient(x0)).norm(), 1e-10 * r.p.col(0).norm());
    loop.horizon = horizon;
    const auto lqr_loop =
        kfb::ClosedLoopSimulator(short_ocp, loop).simulate(kfb::LqrFeedbackLaw(lqr), x0);
    const Eigen::VectorXd x_end = r.x.col(r.x.cols() - 1);
    EXPECT_LT((x_end - lqr_loop.x.col(lqr_loop.x.cols() - 1)).norm(), 1e-8 * x0.norm());
    const auto truncated = OpenLoopSolver(short_ocp, o).solve(x0);
    ASSERT_TRUE(truncated.converged()) << truncated.message;
    EXPECT_LT(truncated.cost, (1 - 1e-3) * v);
  }
}

TEST(OpenLoop, TestStartsConvergeWithTheObstacleAndTheCostIsTolStable) {
  const kfb::GstModel model;
  OpenLoopOptions coarse, fine;
  coarse.rel_tol = 1e-6;
  fine.rel_tol = 1e-7;
  const OpenLoopSolver a(model, coarse), b(model, fine);
  for (const auto& s : {std::array<double, 4>{8, 4, 0, 0}, {9, 0, 0, 0}, {8, 4, 0, -10}}) {
    const Eigen::VectorXd x0 = model.startState(s[0], s[1], s[2], s[3]);
    const auto ra = a.solve(x0);
    const auto rb = b.solve(x0);
    ASSERT_TRUE(ra.converged()) << ra.message;
    ASSERT_TRUE(rb.converged()) << rb.message;
    EXPECT_LT(std::abs(ra.cost - rb.cost), 1e-6 * rb.cost) << s[0] << "," << s[1];
    EXPECT_LE(ra.bvp.max_error_estimate, 1e-6);
    EXPECT_EQ(ra.betas.back(), model.parameters().obstacle.beta);
    // The optimal control keeps u* = −½R⁻¹Dᵀλ: check the boundary conditions on the grid.
    EXPECT_EIGEN_NEAR(ra.x.col(0), x0, 1e-12);
    EXPECT_LT(ra.p.col(ra.p.cols() - 1).norm(), 1e-9);
  }
}

TEST(OpenLoop, AgreesWithTheIndependentImplementationAtX02) {
  // docs/benchmark.md §8: scipy solve_bvp at tol 1e-5, cost 1195.2147, max C ≈ 0.197.
  const kfb::GstModel model;
  const auto r = OpenLoopSolver(model).solve(model.startState(9, 0, 0, 0));
  ASSERT_TRUE(r.converged()) << r.message;
  EXPECT_NEAR(r.cost, 1195.2147, 1e-5 * 1195.2147);
  EXPECT_NEAR(r.max_penetration, 0.197, 0.005);
}

TEST(OpenLoop, FourStageFormulaAgreesWithTheThreeStageAndTheLqr) {
  // The order-6 formula on the same problems: x0,2 with the obstacle (same cost and penetration
  // within the tolerance, on a coarser mesh) and x0,1 without it (the LQR value).
  const kfb::GstModel model;
  OpenLoopOptions four;
  four.formula = kfb::CollocationFormula::kOrder6;
  const Eigen::VectorXd x02 = model.startState(9, 0, 0, 0);
  const auto a = OpenLoopSolver(model).solve(x02);
  const auto b = OpenLoopSolver(model, four).solve(x02);
  ASSERT_TRUE(a.converged()) << a.message;
  ASSERT_TRUE(b.converged()) << b.message;
  EXPECT_LT(std::abs(a.cost - b.cost), 1e-6 * a.cost);
  EXPECT_NEAR(a.max_penetration, b.max_penetration, 1e-5);
  EXPECT_LT(b.bvp.numNodes(), a.bvp.numNodes());
  EXPECT_EQ(b.bvp.y_mid.cols(), b.bvp.numNodes() - 1);
  four.with_obstacle = false;
  const Eigen::VectorXd x01 = model.startState(8, 4, 0, 0);
  const auto free = OpenLoopSolver(model, four).solve(x01);
  ASSERT_TRUE(free.converged()) << free.message;
  const double v = kfb::Lqr(model).value(x01);
  EXPECT_NEAR(free.cost, v, 1e-7 * v);
}

TEST(OpenLoop, TwoThreadsGiveTheSameSolveBitForBit) {
  // x0,2 with the obstacle: the β continuation's many factorisations, with both formulas.
  const kfb::GstModel model;
  const Eigen::VectorXd x02 = model.startState(9, 0, 0, 0);
  for (const auto formula : {kfb::CollocationFormula::kOrder4, kfb::CollocationFormula::kOrder6}) {
    OpenLoopOptions one, two;
    one.formula = two.formula = formula;
    two.threads = 2;
    const auto a = OpenLoopSolver(model, one).solve(x02);
    const auto b = OpenLoopSolver(model, two).solve(x02);
    ASSERT_TRUE(a.converged()) << a.message;
    EXPECT_EQ(a.cost, b.cost);
    EXPECT_EQ(a.x, b.x);
    EXPECT_EQ(a.p, b.p);
    EXPECT_EQ(a.bvp.factorizations, b.bvp.factorizations);
  }
}

TEST(OpenLoop, AWorkspaceSharedBySolvesChangesNoResult) {
  // A receding loop's replans share one workspace: x0,3 (the larger mesh) first, then x0,2 from
  // its storage, then x0,2 warm-started from x0,3 — each as with a fresh workspace, bit for bit.
  const kfb::GstModel model;
  const OpenLoopSolver solver(model);
  const Eigen::VectorXd x03 = model.startState(8, 4, 0, -10), x02 = model.startState(9, 0, 0, 0);
  const std::vector<Eigen::VectorXd> anchors{model.startState(8, 4, 0, 0)};
  OpenLoopSolver::Workspace shared;
  const auto first = solver.solve(x03, anchors, shared);
  ASSERT_TRUE(first.converged()) << first.message;
  EXPECT_GT(shared.bytes(), 0u);
  const auto expectSame = [](const kfb::OpenLoopResult& a, const kfb::OpenLoopResult& b) {
    ASSERT_TRUE(b.converged()) << b.message;
    EXPECT_EQ(a.cost, b.cost);
    EXPECT_EQ(a.x, b.x);
    EXPECT_EQ(a.p, b.p);
    EXPECT_EQ(a.factorizations, b.factorizations);
    EXPECT_EQ(a.strategy, b.strategy);
  };
  expectSame(solver.solve(x02, anchors, shared), solver.solve(x02, anchors));
  expectSame(solver.solve(x02, first, anchors, shared), solver.solve(x02, first, anchors));
  expectSame(first, solver.solve(x03, anchors));
}

TEST(OpenLoop, WarmStartFromANeighbourConverges) {
  const kfb::GstModel model;
  const OpenLoopSolver solver(model);
  const auto first = solver.solve(model.startState(9, 0, 0, 0));
  ASSERT_TRUE(first.converged());
  const auto second = solver.solve(model.startState(9.5, 0, 0, 0), first);
  ASSERT_TRUE(second.converged()) << second.message;
  const auto cold = solver.solve(model.startState(9.5, 0, 0, 0));
  EXPECT_NEAR(second.cost, cold.cost, 1e-6 * cold.cost);
}

// Bellman's principle: the optimum from x*(t1) over the time that remains is the tail of the
// optimum from x0. The plan's remainder warm-starts that solve, which then needs no β
// continuation, and lands on the same tail as the cold solve.
TEST(OpenLoop, ThePlansRemainderWarmStartsTheSolveOverTheTimeThatRemains) {
  const kfb::GstModel model;
  const OpenLoopSolver whole(model);
  const auto plan = whole.solve(model.startState(8, 4, 0, -10));
  ASSERT_TRUE(plan.converged()) << plan.message;
  const Eigen::Index k1 = 60;  // t1 = 0.6, on the output grid, just before the approach
  const double t1 = plan.t(k1);
  const OpenLoopSolver rest(whole.ocp().withHorizon(whole.ocp().horizon() - t1));
  kfb::OpenLoopResult remainder;
  remainder.status = plan.status;
  remainder.bvp = plan.bvp.tailFrom(t1);
  remainder.betas = plan.betas;
  const Eigen::VectorXd x1 = plan.x.col(k1);
  const auto warm = rest.solve(x1, remainder, {});
  const auto cold = rest.solve(x1);
  ASSERT_TRUE(warm.converged()) << warm.message;
  ASSERT_TRUE(cold.converged()) << cold.message;
  EXPECT_EQ(warm.strategy, OpenLoopSolver::kWarmStartStrategy);
  EXPECT_EQ(warm.betas.size(), 1u) << "one solve at the final beta";
  EXPECT_LT(warm.factorizations, cold.factorizations);
  // The tail of the whole plan, the warm and the cold solve: one trajectory (to the tolerance).
  const Eigen::MatrixXd tail = plan.x.rightCols(plan.x.cols() - k1);
  ASSERT_EQ(warm.x.cols(), tail.cols());
  const double scale = tail.cwiseAbs().maxCoeff();
  EXPECT_LT((warm.x - tail).cwiseAbs().maxCoeff(), 1e-4 * scale);
  EXPECT_LT((warm.x - cold.x).cwiseAbs().maxCoeff(), 1e-4 * scale);
  EXPECT_NEAR(warm.cost, cold.cost, 1e-6 * cold.cost);
  // The ball is passed after t1: the remainder's deepest point is the plan's.
  EXPECT_NEAR(warm.max_penetration, plan.max_penetration, 1e-4);
}

TEST(OpenLoop, ANeighbourOnAnotherHorizonIsRefused) {
  const kfb::GstModel model;
  const OpenLoopSolver whole(model);
  const auto plan = whole.solve(model.startState(8, 4, 0, 0));
  ASSERT_TRUE(plan.converged()) << plan.message;
  const OpenLoopSolver rest(whole.ocp().withHorizon(whole.ocp().horizon() - 1));
  const Eigen::VectorXd x1 = plan.x.col(100);
  EXPECT_THROW(rest.solve(x1, plan), kfb::InvalidArgument);  // not shifted: the old horizon
  EXPECT_THROW(rest.solve(x1, plan, {}), kfb::InvalidArgument);
  EXPECT_THROW(whole.ocp().withHorizon(0), kfb::InvalidArgument);
}

TEST(OpenLoop, BadStartIsRejected) {
  const kfb::GstModel model;
  const OpenLoopSolver solver(model);
  EXPECT_THROW(solver.solve(Eigen::VectorXd::Zero(5)), kfb::InvalidArgument);
  EXPECT_THROW(solver.solve(Eigen::VectorXd::Constant(model.stateDim(), NAN)),
               kfb::InvalidArgument);
  OpenLoopOptions o;
  o.rel_tol = -1;
  EXPECT_THROW(OpenLoopSolver(model, o), kfb::InvalidArgument);
}

}  // namespace

namespace {

// One solver, two threads solving with the obstacle at once: the same results, bit for bit, as
// one after the other (the continuation's state lives in each call, not in the solver).
TEST(OpenLoop, OneSolverServesConcurrentSolves) {
  const kfb::GstModel model;
  const OpenLoopSolver solver(model, OpenLoopOptions());
  const Eigen::VectorXd a = model.startState(8, 4, 0, 0), b = model.startState(9, 0, 0, 0);
  const auto alone_a = solver.solve(a), alone_b = solver.solve(b);
  ASSERT_TRUE(alone_a.converged() && alone_b.converged());
  kfb::OpenLoopResult together_a, together_b;
  std::thread other([&] { together_b = solver.solve(b); });
  together_a = solver.solve(a);
  other.join();
  EXPECT_EQ(together_a.cost, alone_a.cost);
  EXPECT_EQ(together_b.cost, alone_b.cost);
  EXPECT_EQ(together_a.x, alone_a.x);
  EXPECT_EQ(together_b.p, alone_b.p);
  EXPECT_EQ(together_b.betas, alone_b.betas);
}

}  // namespace

namespace {

// ∫ xᵀQx + uᵀRu + Π_β(x) dt of a trajectory on its output grid (trapezoid), at the problem's β.
double penalisedCost(const kfb::PenalizedPmpProblem& problem, const kfb::OpenLoopResult& r) {
  double cost = 0;
  for (Eigen::Index k = 0; k + 1 < r.t.size(); ++k)
    cost += 0.5 * (r.t(k + 1) - r.t(k)) *
            (problem.runningCost(r.x.col(k), r.u.col(k)) +
             problem.runningCost(r.x.col(k + 1), r.u.col(k + 1)));
  return cost;
}

TEST(OpenLoop, StartMovingFastTowardsTheBallConvergesAroundItFromTheStartAtRest) {
  // One of the starts of the hard-start box (dx ∈ [7, 10.5], dy ∈ [−1.5, 1], vx ∈ [0, 9],
  // vy ∈ [−10, −7]) on which the β continuation alone stalls with the body through the ball.
  const kfb::GstModel model;
  const OpenLoopSolver solver(model);
  const Eigen::VectorXd x0 = model.startState(9.00, 0.34, 1.20, -8.30);
  const Eigen::VectorXd rest = model.startState(9.00, 0.34, 0, 0);
  const auto r = solver.solve(x0, {rest});
  ASSERT_TRUE(r.converged()) << r.message;
  ASSERT_EQ(r.attempts.size(), 2u);
  EXPECT_EQ(r.attempts[0].strategy, "beta continuation");
  EXPECT_EQ(r.strategy, r.attempts.back().strategy);
  EXPECT_DOUBLE_EQ(r.attempts.back().cost, r.cost);
  // Around the ball, not through it (C ≤ r² = 4 everywhere, 4 at the centre).
  EXPECT_LT(r.max_penetration, 1.0);
  // A truly better path than through the ball: the β continuation's last path (or, if it
  // converged, its solution) costs more at the target β.
  const kfb::OpenLoopResult through = solver.solve(x0);
  const kfb::PenalizedPmpProblem problem(model);
  if (!through.converged()) {
    EXPECT_GT(through.max_penetration, 2.0) << "the stalled path goes through the ball";
    EXPECT_LT(r.cost, penalisedCost(problem, through));
  } else {
    EXPECT_LE(r.cost, through.cost * (1 + 1e-9));
  }
  // And better than a feasible control law from the same start: the LQR law's closed loop.
  EXPECT_LT(r.cost, penalisedCost(problem, [&] {
              kfb::OpenLoopResult lqr_path;
              const kfb::ClosedLoopResult cl = kfb::ClosedLoopSimulator(model).simulate(
                  kfb::LqrFeedbackLaw(kfb::Lqr(model)), x0);
              lqr_path.t = cl.t;
              lqr_path.x = cl.x;
              lqr_path.u = cl.u;
              return lqr_path;
            }()));
}

TEST(OpenLoop, TryingAllStrategiesReportsEachLocalOptimumAndReturnsTheCheapest) {
  const kfb::GstModel model;
  OpenLoopOptions options;
  options.try_all_strategies = true;
  const OpenLoopSolver solver(model, options);
  const Eigen::VectorXd x0 = model.startState(8, 4, 0, -10);  // x0,3: both strategies converge
  const auto r = solver.solve(x0, {model.startState(8, 4, 0, 0)});
  ASSERT_TRUE(r.converged()) << r.message;
  ASSERT_EQ(r.attempts.size(), 2u);
  double cheapest = 1e300;
  for (const auto& a : r.attempts) {
    ASSERT_TRUE(a.converged()) << a.strategy << ": " << a.message;
    EXPECT_GT(a.factorizations, 0);
    cheapest = std::min(cheapest, a.cost);
  }
  EXPECT_EQ(r.cost, cheapest);
  // The same optimum from both (its homotopy class is unique here), to the collocation tolerance.
  EXPECT_NEAR(r.attempts[0].cost, r.attempts[1].cost, 1e-6 * r.cost);
  // Without try_all_strategies the first converged strategy is the answer: today's solve.
  const auto first = OpenLoopSolver(model).solve(x0, {model.startState(8, 4, 0, 0)});
  EXPECT_EQ(first.attempts.size(), 1u);
  EXPECT_EQ(first.cost, OpenLoopSolver(model).solve(x0).cost);
}

TEST(OpenLoop, AStartWithTwoHomotopyClassesReportsBothLocalOptimaAndReturnsTheCheaper) {
  // A hard start (it falls towards the ball): from the same configuration at rest the homotopy
  // finds the path over the ball, from an anchor at rest below the ball the path under it.
  const kfb::GstModel model;
  OpenLoopOptions options;
  options.try_all_strategies = true;
  const OpenLoopSolver solver(model, options);
  const Eigen::VectorXd x0 = model.startState(9.00, 0.34, 1.20, -8.30);
  const auto r = solver.solve(x0, {model.startState(9, 0.34, 0, 0), model.startState(9, -7, 0, 0)});
  ASSERT_TRUE(r.converged()) << r.message;
  ASSERT_EQ(r.attempts.size(), 3u);
  const auto& over = r.attempts[1];
  const auto& under = r.attempts[2];
  ASSERT_TRUE(over.converged()) << over.message;
  ASSERT_TRUE(under.converged()) << under.message;
  // Which side of the ball each path passes: the height of the body's bottom-left node (entries
  // 0, 1: its displacement; reference position (0, 0), the watched rows y = 0 and 1) while the
  // body is above or below the ball's middle (centre (5, −1.5), radius 2: dx ∈ (1, 6)).
  auto heights = [&](const Eigen::MatrixXd& x) {
    double low = 1e300, high = -1e300;
    for (Eigen::Index k = 0; k < x.cols(); ++k)
      if (x(0, k) > 1 && x(0, k) < 6) {
        low = std::min(low, x(1, k));
        high = std::max(high, x(1, k));
      }
    return std::make_pair(low, high);
  };
  ASSERT_EQ(over.x.cols(), r.t.size());
  ASSERT_EQ(under.x.cols(), r.t.size());
  EXPECT_GT(heights(over.x).first, -1.5) << "the whole body above the ball's centre";
  EXPECT_LT(heights(under.x).second + 1, -1.5) << "both watched rows below it";
  // Two local optima, not one found twice: costs apart by far more than the tolerance.
  EXPECT_GT(std::abs(over.cost - under.cost), 1e-3 * std::min(over.cost, under.cost));
  EXPECT_EQ(r.cost, std::min(over.cost, under.cost));
  EXPECT_EQ(r.strategy, over.cost < under.cost ? over.strategy : under.strategy);
  for (const auto* a : {&over, &under}) EXPECT_LT(a->max_penetration, 1.0) << a->strategy;
  // Each reported optimum is the solution it claims: its cost from its own trajectory.
  const kfb::PenalizedPmpProblem problem(model);
  kfb::OpenLoopResult path;
  path.t = r.t;
  path.x = under.x;
  path.u = under.u;
  EXPECT_NEAR(penalisedCost(problem, path), under.cost, 1e-3 * under.cost);
}

}  // namespace
