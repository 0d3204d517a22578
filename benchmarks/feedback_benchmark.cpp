// SPDX-License-Identifier: BSD-3-Clause
// Online cost of the surrogate feedback law at the paper's size: N = 36, 28 linear + 566
// linear×Gaussian centres. (1) One evaluation u = K(x; s): Google Benchmark's time plus the
// median and p99.9 of 10⁵ individually timed calls (counters p50_us, p999_us). (2) One closed
// loop over T = 22 from x0,1 with CVODE. (3) The power function of the last stage at one state
// (kfb coverage's diagnostic along a loop; not part of the feedback). (4) The law of a reduced
// model on the fine mesh's full state (24 × 16, N = 1604; Craig-Bampton with 20 modes, reduced
// N = 44): the projection z = W x, then a surrogate of the same shape on z.
//
// The surrogate is KFB_BENCH_SURROGATE (a .kfbs file, e.g. the one `kfb train` writes) if set;
// otherwise a stand-in of the same shape, fitted by VKOGA to ∇v = 2Px along LQR closed loops:
// 28 linear centres, then 566 linear×Gaussian centres (γ = 0.03) on the residual.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <memory>
#include <vector>

#include "kfb/feedback/closed-loop.hpp"
#include "kfb/feedback/lqr-feedback-law.hpp"
#include "kfb/feedback/projected-feedback-law.hpp"
#include "kfb/feedback/surrogate-feedback-law.hpp"
#include "kfb/fem/gst-model.hpp"
#include "kfb/kernels/multi-stage-trainer.hpp"
#include "kfb/kernels/power-function.hpp"
#include "kfb/kernels/surrogate-file.hpp"
#include "kfb/ocp/lqr.hpp"
#include "kfb/ocp/reduced-gst-ocp.hpp"

namespace {

struct Setup {
  kfb::GstModel model;
  std::unique_ptr<kfb::SurrogateFeedbackLaw> law;
  std::unique_ptr<kfb::PowerFunction> power;  // of the last stage
  Eigen::VectorXd x0;
};

kfb::MultiStageSurrogate standIn(const kfb::GstModel& model) {
  // Samples (x, 2Px) every 0.1 along LQR closed loops from 24 random starts.
  const int n = model.stateDim();
  const kfb::Lqr lqr(model);
  kfb::ClosedLoopOptions o;
  o.with_obstacle = false;
  const kfb::ClosedLoopSimulator sim(model, o);
  std::srand(7);
  Eigen::MatrixXd x(24 * 221, n);
  for (int i = 0; i < 24; ++i) {
    const Eigen::Vector4d s = Eigen::Vector4d::Random().cwiseProduct(Eigen::Vector4d(6, 4, 5, 5));
    const auto path =
        sim.simulate(kfb::LqrFeedbackLaw(lqr), model.startState(s(0), s(1), s(2), s(3)));
    for (int k = 0; k < 221; ++k) x.row(221 * i + k) = path.x.col(10 * k).transpose();
  }
  const Eigen::MatrixXd y = x * (2 * lqr.p());
  kfb::StageSpec linear;
  linear.vkoga.max_centers = 28;
  kfb::StageSpec residual;
  residual.kernel = kfb::KernelType::kLinearGaussian;
  residual.gamma = 0.03;
  residual.vkoga.max_centers = 566;
  residual.vkoga.residual_tol = 0;
  residual.vkoga.power_tol = 0;
  kfb::MultiStageTrainer trainer(n, n);
  trainer.addStage(linear, x, y);
  trainer.addStage(residual, x, y);
  return trainer.surrogate();
}

const Setup& setup() {
  static const Setup s = [] {
    Setup out;
    const char* file = std::getenv("KFB_BENCH_SURROGATE");
    const kfb::MultiStageSurrogate surrogate = file ? kfb::loadSurrogate(file) : standIn(out.model);
    out.law = std::make_unique<kfb::SurrogateFeedbackLaw>(surrogate, out.model);
    out.power = std::make_unique<kfb::PowerFunction>(surrogate.stages().back());
    out.x0 = out.model.startState(8, 4, 0, 0);
    return out;
  }();
  return s;
}

void feedbackEvaluation(benchmark::State& state) {
  const Setup& s = setup();
  auto workspace = s.law->makeWorkspace();
  Eigen::VectorXd u(2);
  const Eigen::VectorXd x = s.model.startState(6, 2, 1, -3);
  for (auto _ : state) {
    s.law->evaluate(x, u, workspace);
    benchmark::DoNotOptimize(u.data());
    benchmark::ClobberMemory();
  }
  // Tail latency: time 10⁵ single calls.
  std::vector<double> us(100000);
  for (double& t : us) {
    const auto a = std::chrono::steady_clock::now();
    s.law->evaluate(x, u, workspace);
    benchmark::DoNotOptimize(u.data());
    t = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - a).count();
  }
  std::sort(us.begin(), us.end());
  state.counters["p50_us"] = us[us.size() / 2];
  state.counters["p99_us"] = us[us.size() * 99 / 100];
  state.counters["p999_us"] = us[us.size() * 999 / 1000];
  state.counters["centers"] = double(s.law->foldedSurrogate().numCenters());
}

// The evaluation's cost depends on the shapes only: random centres and coefficients.
void projectedFeedbackEvaluation(benchmark::State& state) {
  kfb::GstParameters p;
  p.mesh.nx = 24;
  p.mesh.ny = 16;
  const kfb::GstModel model(p);
  const auto reduction = kfb::reduceGstModel(model, 20);
  const kfb::DescriptorOcp reduced_ocp = kfb::makeReducedGstOcp(model, reduction);
  const int r = static_cast<int>(reduced_ocp.stateDim());
  kfb::MultiStageSurrogate s(r, r);
  s.addStage(kfb::KernelExpansion(kfb::Kernel::linear(), Eigen::MatrixXd::Random(28, r),
                                  Eigen::MatrixXd::Random(28, r)));
  s.addStage(kfb::KernelExpansion(kfb::Kernel::linearGaussian(0.03),
                                  Eigen::MatrixXd::Random(566, r),
                                  Eigen::MatrixXd::Random(566, r)));
  const kfb::SurrogateFeedbackLaw reduced(s, reduced_ocp);
  const kfb::ProjectedFeedbackLaw law(reduced, reduction.projector(), 2);
  auto workspace = law.makeWorkspace();
  Eigen::VectorXd u(2);
  const Eigen::VectorXd x = model.startState(6, 2, 1, -3);
  for (auto _ : state) {
    law.evaluate(x, u, workspace);
    benchmark::DoNotOptimize(u.data());
    benchmark::ClobberMemory();
  }
  state.counters["N"] = double(model.stateDim());
  state.counters["reduced_N"] = double(r);
}

void powerFunction(benchmark::State& state) {
  const Setup& s = setup();
  const Eigen::VectorXd x = s.model.startState(6, 2, 1, -3);
  for (auto _ : state) benchmark::DoNotOptimize(s.power->relative(x));
  state.counters["centers"] = double(s.power->numCenters());
}

void closedLoop(benchmark::State& state) {
  const Setup& s = setup();
  const kfb::ClosedLoopSimulator sim(s.model);
  kfb::ClosedLoopResult r;
  for (auto _ : state) {
    r = sim.simulate(*s.law, s.x0);
    benchmark::DoNotOptimize(r.cost);
  }
  state.counters["rhs_evaluations"] = double(r.rhs_evaluations);
  state.counters["steps"] = double(r.steps);
  state.counters["ode_ms"] = 1e3 * r.seconds;  // the ODE solve alone (ExTimeSR)
  state.counters["cost"] = r.cost;
}

BENCHMARK(feedbackEvaluation)->Unit(benchmark::kMicrosecond);
BENCHMARK(closedLoop)->Unit(benchmark::kMillisecond);
BENCHMARK(powerFunction)->Unit(benchmark::kMicrosecond);
BENCHMARK(projectedFeedbackEvaluation)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
