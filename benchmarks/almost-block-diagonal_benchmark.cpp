// SPDX-License-Identifier: BSD-3-Clause
// Wall time of one factorisation of the almost-block-diagonal Newton matrix alone, of the size the
// default open-loop solve ends on (n = 72 = 2N, n_a = 36 boundary rows at each end) with M block
// rows, by row-pivoted block LU: the two sweeps one after the other on this thread (threads 1) or
// at once on two (threads 2), as the collocation formulas feed them. Random blocks with a
// dominant R_i, so every pivot is regular. Counter: Gflop/s of the windows' eliminations
// (2·Σ_j (n_a + n − j)(2n − j) per window).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <vector>

#include <Eigen/Core>

#include "kfb/bvp/almost-block-diagonal.hpp"
#include "kfb/parallel-for.hpp"

namespace {

void factorize(benchmark::State& state) {
  const int n = 72, na = 36, m = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  std::srand(1);
  const Eigen::MatrixXd left = Eigen::MatrixXd::Random(na, n);
  const Eigen::MatrixXd right = Eigen::MatrixXd::Random(n - na, n);
  std::vector<Eigen::MatrixXd> s, r;
  for (int i = 0; i < m; ++i) {
    s.push_back(Eigen::MatrixXd::Random(n, n) - 2 * Eigen::MatrixXd::Identity(n, n));
    r.push_back(Eigen::MatrixXd::Random(n, n) + 2 * Eigen::MatrixXd::Identity(n, n));
  }
  kfb::AlmostBlockDiagonalSolver abd;
  for (auto _ : state) {
    abd.begin(left, right, m);
    kfb::parallelFor(2, threads, [&](long half) {
      if (half == 0)
        for (int i = 0; i < abd.middle(); ++i) abd.addBlockRow(i, s[i], r[i]);
      else
        for (int i = m - 1; i >= abd.middle(); --i) abd.addBlockRow(i, s[i], r[i]);
    });
    abd.finish();
  }
  double flops = 0;
  for (int j = 0; j < n; ++j) flops += 2.0 * (na + n - j) * (2 * n - j);
  state.counters["Gflop/s"] =
      benchmark::Counter(flops * m * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
}

}  // namespace

BENCHMARK(factorize)
    ->ArgNames({"blocks", "threads"})
    ->ArgsProduct({{64, 276, 1000}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK_MAIN();
