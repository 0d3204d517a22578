// SPDX-License-Identifier: BSD-3-Clause
// Central finite differences, the independent truth for every analytic derivative.
#ifndef KFB_TEST_FINITE_DIFFERENCE_HPP_
#define KFB_TEST_FINITE_DIFFERENCE_HPP_

#include <cmath>

#include <Eigen/Core>

namespace kfb_test {

/// Gradient of a scalar function f: R^n → R by central differences with step h.
template <typename F>
Eigen::VectorXd numericGradient(F&& f, const Eigen::VectorXd& x, double h = 1e-6) {
  Eigen::VectorXd g(x.size());
  Eigen::VectorXd xp = x, xm = x;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    xp(i) = x(i) + h;
    xm(i) = x(i) - h;
    g(i) = (f(xp) - f(xm)) / (2 * h);
    xp(i) = xm(i) = x(i);
  }
  return g;
}

/// Jacobian (m × n) of a vector function f: R^n → R^m by central differences with step h.
template <typename F>
Eigen::MatrixXd numericJacobian(F&& f, const Eigen::VectorXd& x, double h = 1e-6) {
  const Eigen::VectorXd f0 = f(x);
  Eigen::MatrixXd j(f0.size(), x.size());
  Eigen::VectorXd xp = x, xm = x;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    xp(i) = x(i) + h;
    xm(i) = x(i) - h;
    j.col(i) = (f(xp) - f(xm)) / (2 * h);
    xp(i) = xm(i) = x(i);
  }
  return j;
}

}  // namespace kfb_test

#endif  // KFB_TEST_FINITE_DIFFERENCE_HPP_
