// SPDX-License-Identifier: BSD-3-Clause
// Wall time of one open-loop (PMP BVP) solve at tol 1e-6 from the paper's test starts, with and
// without the obstacle, on the default GST model (N = 36), with the Newton matrix eliminated by
// row-pivoted block LU (elimination 0, the default) or block QR (1), by the 3-stage order-4
// formula (order 4, the default) or the 4-stage one (order 6). Counters: mesh nodes,
// factorisations.
#include <benchmark/benchmark.h>

#include <array>

#include "kfb/fem/gst-model.hpp"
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
    ->ArgNames({"start", "obstacle", "elimination", "order"})
    ->ArgsProduct({{0, 1, 2}, {0, 1}, {0, 1}, {4, 6}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
