// SPDX-License-Identifier: BSD-3-Clause
// A custom control loop on top of KernelFeedback: assemble the GST model, compute the LQR gain
// once, then run the plant E ẋ = A x + D u with the controller u = −K x in a fixed-step loop
// (classical RK4 on ẋ = Ã x + B̃ u, Ã = E⁻¹A, B̃ = E⁻¹D) from x0,1 = [8 4 0 0].
//
// Expected: the state decays (the closed loop is Hurwitz with spectral abscissa ≈ −1.05), so
// after t = 10 the norm has shrunk by more than 10³; the program exits 1 otherwise.
#include <cstdio>

#include <kfb/fem/gst-model.hpp>
#include <kfb/ocp/lqr.hpp>

int main() {
  const kfb::GstModel model;
  const kfb::Lqr lqr(model);
  const Eigen::MatrixXd& a = lqr.aTilde();
  const Eigen::MatrixXd& b = lqr.bTilde();
  auto controller = [&](const Eigen::VectorXd& x) { return lqr.control(x); };
  auto rhs = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd { return a * x + b * controller(x); };

  Eigen::VectorXd x = model.startState(8, 4, 0, 0);
  const double x0_norm = x.norm();
  const double dt = 1e-3;
  for (int step = 0; step < 10000; ++step) {
    const Eigen::VectorXd k1 = rhs(x);
    const Eigen::VectorXd k2 = rhs(x + 0.5 * dt * k1);
    const Eigen::VectorXd k3 = rhs(x + 0.5 * dt * k2);
    const Eigen::VectorXd k4 = rhs(x + dt * k3);
    x += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  std::printf("N = %d, v(x0) = %.6f, |x(10)|/|x(0)| = %.3e\n", model.stateDim(),
              lqr.value(model.startState(8, 4, 0, 0)), x.norm() / x0_norm);
  return x.norm() < 1e-3 * x0_norm ? 0 : 1;
}
