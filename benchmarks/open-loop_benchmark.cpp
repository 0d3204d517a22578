// SPDX-License-Identifier: BSD-3-Clause
// Wall time of one open-loop (PMP BVP) solve at tol 1e-6 from the paper's test starts, with and
// without the obstacle, on the default GST model (N = 36), with the Newton matrix eliminated by
// row-pivoted block LU (elimination 0, the default) or block QR (1), by the 3-stage order-4
// formula (order 4, the default) or the 4-stage one (order 6), on one thread (threads 1, the
// library's default) or with the Newton matrix's two sweeps on two (threads 2, `kfb open-loop`'s
// default). Counters: mesh nodes, factorisations.
//
// replan: the solve a receding plan makes (docs/math/bvp-collocation.md §4.5). The plan from x0,3
// is solved once; at t1 = 0.2, 0.6 or 1.5 the state is moved off it by `deviation` per mille of
// its norm (a fixed direction), and the problem over the time that remains is solved from there
// warm-started by the plan's remainder (warm 1) or by the cold strategies (warm 0: β continuation,
// then the start homotopy from rest), to tol 1e-6, 1e-4 or 1e-3 (tol_exp 6, 4, 3).
//
// planHorizon: whether a plan over a shorter horizon H (horizon_tenths / 10) solves faster than
// one over the OCP's whole horizon T = 22, with the LQR value x(H)ᵀPx(H) as its terminal cost
// (terminal 1) or without (0), from the test starts and a start moving down onto the ball
// (start 3: [6 3 −5 −8]), at the online plans' tolerance 1e-4 (coverage.replanning.plan_tol).
// Counters beside the time: the plan's penetration and du0, how far its first control lies from
// the whole-horizon plan's, relative — what a receding-horizon controller applies
// (docs/coverage.md, "Shorter plans").
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <vector>

#include "kfb/fem/gst-model.hpp"
#include "kfb/ocp/gst-ocp.hpp"
#include "kfb/ocp/lqr.hpp"
#include "kfb/ocp/open-loop-solver.hpp"

namespace {

constexpr std::array<std::array<double, 4>, 3> kStarts = {
    {{8, 4, 0, 0}, {9, 0, 0, 0}, {8, 4, 0, -10}}};

void openLoop(benchmark::State& state) {
  const kfb::GstModel model;
  kfb::OpenLoopOptions options;
  options.with_obstacle = state.range(1) != 0;
  options.elimination =
      state.range(2) == 0 ? kfb::AbdElimination::kPivotedLu : kfb::AbdElimination::kHouseholderQr;
  options.formula =
      state.range(3) == 6 ? kfb::CollocationFormula::kOrder6 : kfb::CollocationFormula::kOrder4;
  options.threads = static_cast<int>(state.range(4));
  const kfb::OpenLoopSolver solver(model, options);
  const auto& s = kStarts[static_cast<std::size_t>(state.range(0))];
  const Eigen::VectorXd x0 = model.startState(s[0], s[1], s[2], s[3]);
  kfb::OpenLoopResult result;
  for (auto _ : state) {
    result = solver.solve(x0);
    benchmark::DoNotOptimize(result.cost);
  }
  if (!result.converged()) state.SkipWithError(result.message.c_str());
  state.counters["nodes"] = result.bvp.numNodes();
  state.counters["factorizations"] = result.factorizations;
  state.counters["factorizing_ms"] = 1e3 * result.times.factorizations;
}

BENCHMARK(openLoop)
    ->ArgNames({"start", "obstacle", "elimination", "order", "threads"})
    ->ArgsProduct({{0, 1, 2}, {0, 1}, {0, 1}, {4, 6}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

void replan(benchmark::State& state) {
  const kfb::GstModel model;
  kfb::OpenLoopOptions options;
  options.rel_tol = std::pow(10.0, -double(state.range(3)));
  options.allow_infeasible_start = true;
  const kfb::OpenLoopSolver whole(model, options);
  const auto plan = whole.solve(model.startState(8, 4, 0, -10));
  const double t1 = std::array<double, 3>{0.2, 0.6, 1.5}[static_cast<std::size_t>(state.range(0))];
  const kfb::OpenLoopSolver rest(whole.ocp().withHorizon(whole.ocp().horizon() - t1), options);
  kfb::OpenLoopResult remainder;
  remainder.status = plan.status;
  remainder.bvp = plan.bvp.tailFrom(t1);
  remainder.betas = plan.betas;
  const Eigen::VectorXd on_plan = plan.bvp.evaluate(t1).head(model.stateDim());
  const Eigen::VectorXd direction =
      Eigen::VectorXd::LinSpaced(on_plan.size(), -1, 1).array().sin().matrix().normalized();
  const Eigen::VectorXd x1 = on_plan + 1e-3 * double(state.range(1)) * on_plan.norm() * direction;
  const std::vector<Eigen::VectorXd> anchors = {model.startState(8, 4, 0, 0)};
  kfb::OpenLoopResult result;
  for (auto _ : state) {
    result = state.range(2) ? rest.solve(x1, remainder, anchors) : rest.solve(x1, anchors);
    benchmark::DoNotOptimize(result.cost);
  }
  if (!result.converged()) state.SkipWithError(result.message.c_str());
  state.counters["nodes"] = result.bvp.numNodes();
  state.counters["factorizations"] = result.factorizations;
  state.counters["from_remainder"] = result.strategy == kfb::OpenLoopSolver::kWarmStartStrategy;
}

BENCHMARK(replan)
    ->ArgNames({"t1", "deviation", "warm", "tol_exp"})
    ->ArgsProduct({{0, 1, 2}, {0, 20, 50, 100}, {0, 1}, {6, 4}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

void planHorizon(benchmark::State& state) {
  constexpr std::array<std::array<double, 4>, 4> kPlanStarts = {
      {{8, 4, 0, 0}, {9, 0, 0, 0}, {8, 4, 0, -10}, {6, 3, -5, -8}}};
  const kfb::GstModel model;
  const kfb::DescriptorOcp ocp = kfb::makeGstOcp(model);
  kfb::OpenLoopOptions options;
  options.rel_tol = 1e-4;
  const auto& s = kPlanStarts[static_cast<std::size_t>(state.range(0))];
  const Eigen::VectorXd x0 = model.startState(s[0], s[1], s[2], s[3]);
  const std::vector<Eigen::VectorXd> anchors = {model.startState(s[0], s[1], 0, 0)};
  const kfb::OpenLoopResult whole = kfb::OpenLoopSolver(ocp, options).solve(x0, anchors);
  kfb::DescriptorOcp shorter = ocp.withHorizon(0.1 * double(state.range(1)));
  if (state.range(2)) shorter = shorter.withTerminalCost(kfb::Lqr(ocp).p());
  const kfb::OpenLoopSolver solver(shorter, options);
  kfb::OpenLoopResult result;
  for (auto _ : state) {
    result = solver.solve(x0, anchors);
    benchmark::DoNotOptimize(result.cost);
  }
  if (!whole.converged() || !result.converged())
    state.SkipWithError((whole.message + result.message).c_str());
  state.counters["nodes"] = result.bvp.numNodes();
  state.counters["factorizations"] = result.factorizations;
  state.counters["penetration"] = result.max_penetration;
  state.counters["du0"] = (result.u.col(0) - whole.u.col(0)).norm() / whole.u.col(0).norm();
}

BENCHMARK(planHorizon)
    ->ArgNames({"start", "horizon_tenths", "terminal"})
    ->ArgsProduct({{0, 1, 2, 3}, {5, 10, 15, 20, 30, 220}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
