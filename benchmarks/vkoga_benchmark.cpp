// SPDX-License-Identifier: BSD-3-Clause
// VKOGA training at the paper's scale: 10⁵ points R³⁶ → R³⁶, stage 1 with 28 linear centres,
// stage 2 with 566 linear×Gaussian centres (γ = 0.03) on the residual. The data are synthetic
// (uniform in [−1, 1]³⁶, y = Wx + 0.3 sin(x)), as in the reference timing of the Python package
// (about 2.6 s + 114 s). Counters: centres, working memory (MB), threads.
#include <benchmark/benchmark.h>

#include "kfb/kernels/multi-stage-trainer.hpp"
#include "kfb/kernels/vkoga.hpp"

namespace {

struct Data {
  Eigen::MatrixXd x, y, residual;
};

const Data& data() {
  static const Data d = [] {
    Data out;
    std::srand(1);
    out.x = Eigen::MatrixXd::Random(100000, 36);
    const Eigen::MatrixXd w = Eigen::MatrixXd::Random(36, 36);
    out.y = out.x * w.transpose() + 0.3 * out.x.array().sin().matrix();
    // The residual stage 2 fits: what stage 1 (timed below on its own) leaves.
    kfb::StageSpec linear;
    linear.vkoga.max_centers = 28;
    kfb::MultiStageTrainer trainer(36, 36);
    trainer.addStage(linear, out.x, out.y);
    out.residual = trainer.surrogate().residual(out.x, out.y);
    return out;
  }();
  return d;
}

void report(benchmark::State& state, const kfb::VkogaResult& fit) {
  state.counters["centers"] = double(fit.expansion.numCenters());
  state.counters["memory_MB"] = double(fit.memory_bytes) / 1e6;
  state.counters["threads"] = double(state.range(0));
}

void linearStage(benchmark::State& state) {
  const Data& d = data();
  kfb::VkogaOptions options;
  options.max_centers = 28;
  options.threads = int(state.range(0));
  kfb::VkogaResult fit(kfb::KernelExpansion(kfb::Kernel::linear(), 36, 36));
  for (auto _ : state) fit = kfb::Vkoga(options).fit(kfb::Kernel::linear(), d.x, d.y);
  report(state, fit);
}

void linearGaussianStage(benchmark::State& state) {
  const Data& d = data();
  kfb::VkogaOptions options;
  options.max_centers = 566;
  options.threads = int(state.range(0));
  const auto kernel = kfb::Kernel::linearGaussian(0.03);
  kfb::VkogaResult fit(kfb::KernelExpansion(kernel, 36, 36));
  for (auto _ : state) fit = kfb::Vkoga(options).fit(kernel, d.x, d.residual);
  report(state, fit);
}

BENCHMARK(linearStage)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(linearGaussianStage)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kSecond)
    ->Iterations(1);

}  // namespace
BENCHMARK_MAIN();
