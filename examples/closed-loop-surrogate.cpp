// SPDX-License-Identifier: BSD-3-Clause
// Teaches: closing the loop with a surrogate law and measuring it against a reference.
//
// Fits a two-stage surrogate of ∇v = 2Px (28 linear centres, then linear×Gaussian centres on the
// residual) from samples along LQR closed loops, simulates the GST model under the surrogate law
// with CVODE from x0,3 = [8 4 0 −10], and compares with the LQR law's trajectory: the spec's
// L2-error, the cost, and CVODE's work.
//   ./kfb-example-closed-loop-surrogate
#include <cstdio>

#include <kfb/feedback/closed-loop.hpp>
#include <kfb/feedback/lqr-feedback-law.hpp>
#include <kfb/feedback/surrogate-feedback-law.hpp>
#include <kfb/feedback/trajectory-error.hpp>
#include <kfb/fem/gst-model.hpp>
#include <kfb/kernels/multi-stage-trainer.hpp>
#include <kfb/ocp/lqr.hpp>

int main() {
  const kfb::GstModel model;
  const kfb::Lqr lqr(model);
  const kfb::LqrFeedbackLaw lqr_law(lqr);
  kfb::ClosedLoopOptions options;
  options.with_obstacle = false;
  const kfb::ClosedLoopSimulator simulator(model, options);

  // Training samples: states every 0.2 along 10 LQR closed loops, values 2Px.
  const int n = model.stateDim();
  Eigen::MatrixXd x(10 * 111, n);
  for (int i = 0; i < 10; ++i) {
    const auto path = simulator.simulate(lqr_law, model.startState(1 + i, 4 - i, 0, 2 * i - 9));
    for (int k = 0; k < 111; ++k) x.row(111 * i + k) = path.x.col(20 * k).transpose();
  }
  const Eigen::MatrixXd grad = x * (2 * lqr.p());

  // The paper's two stages: a linear kernel, then linear×Gaussian on what it leaves.
  kfb::StageSpec linear;
  linear.vkoga.max_centers = 28;
  kfb::StageSpec residual;
  residual.kernel = kfb::KernelType::kLinearGaussian;
  residual.gamma = 0.03;
  residual.vkoga.max_centers = 200;
  kfb::MultiStageTrainer trainer(n, n);
  trainer.addStage(linear, x, grad);
  trainer.addStage(residual, x, grad);
  const kfb::MultiStageSurrogate& surrogate = trainer.surrogate();
  const kfb::SurrogateFeedbackLaw law(surrogate, model);

  const Eigen::VectorXd x0 = model.startState(8, 4, 0, -10);
  const auto reference = simulator.simulate(lqr_law, x0);
  const auto controlled = simulator.simulate(law, x0);
  const double error = kfb::l2Error(reference.x, controlled.x);
  std::printf("surrogate: %ld centres; L2-error vs LQR %.3e; cost %.4f vs %.4f (x0'Px0 = %.4f)\n",
              long(surrogate.numCenters()), error, controlled.cost, reference.cost, lqr.value(x0));
  std::printf("CVODE: %ld steps, %ld rhs evaluations, %.2f ms\n", controlled.steps,
              controlled.rhs_evaluations, 1e3 * controlled.seconds);
  return error < 1e-2 ? 0 : 1;
}
