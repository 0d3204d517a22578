// SPDX-License-Identifier: BSD-3-Clause
// Teaches: the obstacle-free problem is an LQR; its value function is v(x) = xᵀPx.
//
// Solves the Riccati equation of the default GST model and prints v at the paper's three test
// starts, with the Riccati residual (≤ 1e-10) and the closed loop's spectral abscissa (< 0).
//   ./kfb-example-lqr-value-function
#include <cstdio>

#include <kfb/fem/gst-model.hpp>
#include <kfb/ocp/lqr.hpp>

int main() {
  const kfb::GstModel model;
  const kfb::Lqr lqr(model);
  const double starts[3][4] = {{8, 4, 0, 0}, {9, 0, 0, 0}, {8, 4, 0, -10}};
  for (const auto& s : starts)
    std::printf("v([%g %g %g %g]) = %.6f\n", s[0], s[1], s[2], s[3],
                lqr.value(model.startState(s[0], s[1], s[2], s[3])));
  std::printf("relative Riccati residual = %.3e, max Re eig(closed loop) = %.6f\n",
              lqr.solution().relative_residual, lqr.solution().spectral_abscissa);
  return lqr.solution().relative_residual <= 1e-10 && lqr.solution().spectral_abscissa < 0 ? 0 : 1;
}
